#include "VisionCommands.hpp"

#include <filesystem>
#include <iomanip>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "model/RobotLoader.hpp"
#include "vision/CameraFile.hpp"
#include "vision/Fusion.hpp"
#include "vision/SyntheticScene.hpp"

namespace wb::cli {
namespace {

using nlohmann::json;

struct VisionArgs {
  std::vector<std::string> cameras;  ///< camera files; empty: the default rig
  std::vector<double> spheres;       ///< x y z r, repeated
  std::vector<double> joints;        ///< the arm's pose (rad); empty: ready
  double noise = 2.0;
  std::string images;
};

void runDetect(const Output& out, const VisionArgs& a) {
  const model::RobotModel m = loadRobotOrThrow("rv2f");
  std::vector<vision::Camera> rig;
  try {
    if (a.cameras.empty()) rig = vision::loadDefaultRig();
    for (const auto& f : a.cameras) rig.push_back(vision::loadCamera(f));
  } catch (const vision::CameraFileError& e) {
    throw UsageError(e.what());
  }
  if (rig.size() < 2) throw UsageError("--camera: fusion needs at least two cameras");
  if (a.spheres.size() % 4 != 0) throw UsageError("--sphere takes x,y,z,radius (m)");
  if (!a.joints.empty() && static_cast<int>(a.joints.size()) != m.dof())
    throw UsageError("--q: the rv2f has " + std::to_string(m.dof()) + " joints");
  vision::SyntheticScene scene(m);
  scene.options().noise = a.noise;
  const auto& o = scene.options();
  std::vector<vision::ScenePipeline> pipes(rig.size());
  for (std::size_t c = 0; c < rig.size(); ++c) {  // the empty cell, arm at ready, as background
    pipes[c].setBackground(scene.render(rig[c]), scene.armMask(rig[c]));
    pipes[c].setWorkspace(vision::workspaceRegion(rig[c], o.tableCentre, o.tableHalfX, o.tableHalfY, 0.5));
  }
  if (!a.joints.empty()) scene.setPose(Eigen::Map<const Eigen::VectorXd>(a.joints.data(), m.dof()));
  for (std::size_t i = 0; i < a.spheres.size(); i += 4) {
    if (!(a.spheres[i + 3] > 0)) throw UsageError("--sphere: the radius must be > 0 m");
    scene.spheres().push_back({Eigen::Vector3d(a.spheres[i], a.spheres[i + 1], a.spheres[i + 2]), a.spheres[i + 3]});
  }
  if (!a.images.empty()) std::filesystem::create_directories(a.images);
  std::vector<vision::CameraBlobs> views;
  json cams = json::array();
  std::ostringstream t;
  t << std::fixed << std::setprecision(3);
  for (std::size_t c = 0; c < rig.size(); ++c) {
    const cv::Mat img = scene.render(rig[c]);
    if (!a.images.empty() && !cv::imwrite(a.images + "/" + rig[c].name + ".png", img))
      throw UsageError("--images: cannot write into " + a.images);
    views.push_back({&rig[c], pipes[c].process(img, scene.armMask(rig[c]))});
    const auto& st = pipes[c].times();
    cams.push_back({{"name", rig[c].name}, {"blobs", views.back().blobs.size()},
                    {"stage_us", {{"table", st.table * 1e6}, {"mask", st.mask * 1e6}, {"edges", st.edges * 1e6},
                                  {"difference", st.difference * 1e6}, {"blobs", st.blobs * 1e6}}}});
    t << rig[c].name << ": " << views.back().blobs.size() << " blobs, pipeline " << st.total() * 1e3 << " ms\n";
  }
  vision::Fusion fusion;
  json objs = json::array();
  for (const auto& f : fusion.update(views, 0.0)) {
    objs.push_back({{"centre_m", {f.centre.x(), f.centre.y(), f.centre.z()}}, {"dlt_m", {f.dlt.x(), f.dlt.y(), f.dlt.z()}},
                    {"radius_m", f.radius}, {"cameras", f.cameras}, {"confidence", f.confidence},
                    {"ray_gap_m", f.gap}, {"reprojection_px", f.reprojection}, {"stale", f.stale}});
    t << "object at (" << f.centre.x() << ", " << f.centre.y() << ", " << f.centre.z() << ") m, radius " << f.radius
      << " m, " << f.cameras << " cameras, reprojection " << f.reprojection << " px\n";
  }
  json truth = json::array();
  for (const auto& s : scene.spheres()) truth.push_back({{"centre_m", {s.centre.x(), s.centre.y(), s.centre.z()}}, {"radius_m", s.radius}});
  emit(out, {{"command", "vision detect"}, {"cameras", cams}, {"objects", objs}, {"truth", truth}}, t.str());
}

}  // namespace

void addVisionCommands(CLI::App& app, const Output& out, std::function<void()>& action) {
  auto a = std::make_shared<VisionArgs>();
  CLI::App* v = app.add_subcommand("vision", "Camera rig, image pipeline and fusion");
  v->require_subcommand(1);
  CLI::App* d = v->add_subcommand(
      "detect",
      "Render the synthetic RV-2F cell through the camera rig, run the thesis's pipeline on every view\n"
      "(HSV table, arm masked by its pose, Scharr edge difference, blobs) and fuse the blobs into\n"
      "obstacles; prints each object with its triangulation residuals beside the truth.");
  d->add_option("--camera", a->cameras, "camera file (YAML/JSON), repeat for each; default: resources/cameras/rv2f-*.yaml");
  d->add_option("--sphere", a->spheres, "an obstacle x,y,z,radius [m], repeatable")->delimiter(',');
  d->add_option("--q", a->joints, "the arm's joints [rad] (default: ready pose)")->delimiter(',');
  d->add_option("--noise", a->noise, "pixel noise std dev [grey levels]")->capture_default_str()->check(CLI::Range(0.0, 50.0));
  d->add_option("--images", a->images, "write each camera's image (PNG) into this folder");
  d->callback([&out, &action, a] { action = [&out, a] { runDetect(out, *a); }; });
}

}  // namespace wb::cli
