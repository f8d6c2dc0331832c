// SPDX-License-Identifier: Apache-2.0
// The USB camera as a Qt plugin module: the factory only.
#include <QObject>

#include "V4l2Source.hpp"
#include "qt/CameraSourceFactory.hpp"

namespace wb::plugins {

class V4l2Plugin : public QObject, public coreqt::CameraSourceFactory {
  Q_OBJECT
  Q_PLUGIN_METADATA(IID WB_CAMERA_SOURCE_IID FILE "camera_v4l2.json")
  Q_INTERFACES(wb::coreqt::CameraSourceFactory)
 public:
  std::string kind() const override { return "v4l2"; }
  std::string description() const override { return "USB camera (V4L2)"; }
  std::vector<std::string> locations() const override { return V4l2Source::devices(); }
  std::unique_ptr<vision::CameraSource> create(const vision::SourceSpec& spec, std::string& error) const override {
    if (V4l2Source::deviceIndex(spec.location) < 0) {
      error = "v4l2 camera: '" + spec.location + "' is not a capture device (want /dev/videoN or N)";
      return nullptr;
    }
    return std::make_unique<V4l2Source>(spec);
  }
};

}  // namespace wb::plugins

#include "V4l2Plugin.moc"
