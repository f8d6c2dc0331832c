// SPDX-License-Identifier: Apache-2.0
#pragma once
// The camera plugins' interface (plugins/camera_<kind>/): a QObject factory found by
// QPluginLoader that creates plain core camera sources. Versioned IID: a plugin built
// against another version of the interface is refused by Qt, not crashed into.
#include <QtPlugin>
#include <memory>
#include <string>
#include <vector>

namespace wb::vision {
class CameraSource;
struct SourceSpec;
struct SourceMode;
}  // namespace wb::vision

namespace wb::coreqt {

class CameraSourceFactory {
 public:
  virtual ~CameraSourceFactory() = default;
  /// The SourceSpec::kind it serves: "synthetic", "v4l2", "file".
  virtual std::string kind() const = 0;
  /// One line for menus and tooltips.
  virtual std::string description() const = 0;
  /// Where it can read from now (devices present, ...); may be empty.
  virtual std::vector<std::string> locations() const = 0;
  /// A source (not yet opened), or null and a sentence in `error` when the spec is unusable.
  virtual std::unique_ptr<vision::CameraSource> create(const vision::SourceSpec& spec, std::string& error) const = 0;
};

}  // namespace wb::coreqt

#define WB_CAMERA_SOURCE_IID "org.trackingworkbench.CameraSourceFactory/1.0"
Q_DECLARE_INTERFACE(wb::coreqt::CameraSourceFactory, WB_CAMERA_SOURCE_IID)
