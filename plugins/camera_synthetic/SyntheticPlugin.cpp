// SPDX-License-Identifier: Apache-2.0
// The synthetic camera as a Qt plugin module: the factory only.
#include <QObject>

#include "SyntheticSource.hpp"
#include "qt/CameraSourceFactory.hpp"

namespace wb::plugins {

class SyntheticPlugin : public QObject, public coreqt::CameraSourceFactory {
  Q_OBJECT
  Q_PLUGIN_METADATA(IID WB_CAMERA_SOURCE_IID FILE "camera_synthetic.json")
  Q_INTERFACES(wb::coreqt::CameraSourceFactory)
 public:
  std::string kind() const override { return "synthetic"; }
  std::string description() const override { return "synthetic cell rendered through the camera's calibration"; }
  std::vector<std::string> locations() const override { return {"cell"}; }
  std::unique_ptr<vision::CameraSource> create(const vision::SourceSpec& spec, std::string& error) const override {
    if (!spec.robot) {
      error = "synthetic camera: no robot model to render";
      return nullptr;
    }
    return std::make_unique<SyntheticSource>(spec);
  }
};

}  // namespace wb::plugins

#include "SyntheticPlugin.moc"
