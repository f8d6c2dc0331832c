// SPDX-License-Identifier: Apache-2.0
// The replay camera as a Qt plugin module: the factory only.
#include <QObject>

#include "FileSource.hpp"
#include "qt/CameraSourceFactory.hpp"

namespace wb::plugins {

class FilePlugin : public QObject, public coreqt::CameraSourceFactory {
  Q_OBJECT
  Q_PLUGIN_METADATA(IID WB_CAMERA_SOURCE_IID FILE "camera_file.json")
  Q_INTERFACES(wb::coreqt::CameraSourceFactory)
 public:
  std::string kind() const override { return "file"; }
  std::string description() const override { return "replay of a video file or an image folder"; }
  std::vector<std::string> locations() const override { return {}; }
  std::unique_ptr<vision::CameraSource> create(const vision::SourceSpec& spec, std::string& error) const override {
    if (spec.location.empty()) {
      error = "file camera: no video file or image folder given";
      return nullptr;
    }
    return std::make_unique<FileSource>(spec);
  }
};

}  // namespace wb::plugins

#include "FilePlugin.moc"
