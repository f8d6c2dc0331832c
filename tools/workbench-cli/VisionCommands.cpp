// SPDX-License-Identifier: Apache-2.0
#include "VisionCommands.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <thread>

#include "model/RobotLoader.hpp"
#include "vision/Calibration.hpp"
#include "vision/Operators.hpp"
#include "vision/Surf.hpp"
#include "vision/CameraFile.hpp"
#include "vision/CameraWorker.hpp"
#include "vision/Fusion.hpp"
#include "util/Statistics.hpp"
#include "vision/SceneFile.hpp"
#include "vision/SyntheticScene.hpp"

namespace wb::cli {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

std::vector<std::string> splitCommas(const std::string& s) {
  std::vector<std::string> out;
  std::string item;
  std::istringstream in(s);
  while (std::getline(in, item, ',')) out.push_back(item);
  return out;
}

/// --calibration A,B,C, or the shipped rig when empty.
std::vector<vision::Camera> loadRig(const std::string& list) {
  try {
    if (list.empty()) return vision::loadDefaultRig();
    std::vector<vision::Camera> rig;
    for (const auto& f : splitCommas(list)) rig.push_back(vision::loadCamera(f));
    return rig;
  } catch (const vision::CameraFileError& e) {
    throw UsageError(std::string("--calibration: ") + e.what());
  }
}

json vec3(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

Eigen::Vector3d readVec3(const json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 3 || !j[0].is_number() || !j[1].is_number() || !j[2].is_number())
    throw UsageError(where + ": want [x, y, z] in m");
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

vision::SceneFile loadScene(const std::string& path) {
  try {
    return vision::loadSceneFile(path);
  } catch (const vision::SceneFileError& e) {
    throw UsageError(std::string("--scene: ") + e.what());
  }
}

// ---------------------------------------------------------------- synth
struct SynthArgs {
  std::string calibration, scene, out;
};

void runSynth(const Output& out, const SynthArgs& a) {
  const vision::SceneFile sf = loadScene(a.scene);
  const model::RobotModel m = loadRobotOrThrow(sf.robot);
  if (!sf.q.empty() && static_cast<int>(sf.q.size()) != m.dof())
    throw UsageError("--scene: " + a.scene + ": /q: the " + m.name + " has " + std::to_string(m.dof()) + " joints, got " +
                     std::to_string(sf.q.size()));
  const auto rig = loadRig(a.calibration);
  std::error_code ec;
  fs::create_directories(a.out, ec);
  if (!fs::is_directory(a.out)) throw UsageError("--out: " + a.out + ": cannot create the folder");
  vision::SyntheticScene scene(m, sf.options(), sf.seed);
  if (!sf.q.empty()) scene.setPose(Eigen::Map<const Eigen::VectorXd>(sf.q.data(), m.dof()));
  json cams = json::array();
  std::ostringstream t;
  for (const auto& c : rig) {
    scene.spheres().clear();
    scene.boxes().clear();
    const cv::Mat bg = scene.render(c);
    scene.spheres() = sf.spheres;
    scene.boxes() = sf.boxes;
    const cv::Mat frame = scene.render(c);
    const std::string bgFile = a.out + "/" + c.name + "-background.png", frameFile = a.out + "/" + c.name + "-frame.png";
    if (!cv::imwrite(bgFile, bg) || !cv::imwrite(frameFile, frame)) throw UsageError("--out: cannot write images into " + a.out);
    cams.push_back({{"name", c.name}, {"background", bgFile}, {"frame", frameFile}});
    t << c.name << ": " << bgFile << ", " << frameFile << "\n";
  }
  json truth = json::array();
  for (const auto& s : sf.spheres) truth.push_back({{"position", vec3(s.centre)}, {"radius", s.radius}});
  for (const auto& b : sf.boxes) truth.push_back({{"position", vec3(b.centre)}, {"half_size", vec3(b.halfSize)}});
  emit(out, {{"command", "vision synth"}, {"cameras", cams}, {"truth", truth}}, t.str());
}

// ---------------------------------------------------------------- detect
struct DetectArgs {
  std::string calibration, background, frames, method = "scharr-diff", robot = "rv2f", q;
  bool noArmMask = false;
};

cv::Mat readImage(const std::string& file, const vision::Camera& c, const std::string& option) {
  std::error_code ec;
  if (!fs::exists(file, ec)) throw UsageError(option + ": " + file + ": no such file");
  const cv::Mat img = cv::imread(file, cv::IMREAD_COLOR);
  if (img.empty()) throw UsageError(option + ": " + file + ": not an image OpenCV can read");
  if (img.cols != c.width || img.rows != c.height)
    throw UsageError(option + ": " + file + " is " + std::to_string(img.cols) + "x" + std::to_string(img.rows) + " but camera " +
                     c.name + " is calibrated at " + std::to_string(c.width) + "x" + std::to_string(c.height));
  return img;
}

void runDetect(const Output& out, const DetectArgs& a) {
  const auto rig = loadRig(a.calibration);
  if (rig.size() < 2) throw UsageError("--calibration: fusion needs at least two cameras, got " + std::to_string(rig.size()));
  const auto bgs = splitCommas(a.background), frames = splitCommas(a.frames);
  if (bgs.size() != rig.size())
    throw UsageError("--background: " + std::to_string(rig.size()) + " cameras but " + std::to_string(bgs.size()) +
                     " background images");
  if (frames.size() != rig.size())
    throw UsageError("--frames: " + std::to_string(rig.size()) + " cameras but " + std::to_string(frames.size()) + " frames");
  vision::PipelineOptions po;
  if (!vision::parseBackgroundMethod(a.method, po.background.method))
    throw UsageError("--method: '" + a.method + "' is not scharr-diff, diff, running-average or mog2");
  const model::RobotModel m = loadRobotOrThrow(a.robot);
  Eigen::VectorXd q = m.readyPose();
  if (!a.q.empty()) q = parseJoints(m, a.q, "--q");
  vision::SyntheticScene silhouette(m);  // only its arm mask: where the model puts the links
  silhouette.setPose(q);
  std::vector<vision::ScenePipeline> pipes;
  for (std::size_t c = 0; c < rig.size(); ++c) pipes.emplace_back(po);
  std::vector<vision::CameraBlobs> views;
  json cams = json::array();
  std::ostringstream t;
  t << std::fixed << std::setprecision(3);
  const vision::SceneOptions cell;
  for (std::size_t c = 0; c < rig.size(); ++c) {
    const cv::Mat bg = readImage(bgs[c], rig[c], "--background");
    const cv::Mat frame = readImage(frames[c], rig[c], "--frames");
    const cv::Mat mask = a.noArmMask ? cv::Mat() : silhouette.armMask(rig[c]);
    pipes[c].setBackground(bg, mask);
    pipes[c].setWorkspace(vision::workspaceRegion(rig[c], cell.tableCentre, cell.tableHalfX, cell.tableHalfY, 0.5));
    views.push_back({&rig[c], pipes[c].process(frame, mask), static_cast<int>(c)});
    const auto& st = pipes[c].times();
    json blobs = json::array();
    for (const auto& b : views.back().blobs)
      blobs.push_back({{"u", b.centroid.x()},
                       {"v", b.centroid.y()},
                       {"area", b.area},
                       {"box", {b.box.x, b.box.y, b.box.width, b.box.height}},
                       {"partial", b.partial},
                       {"outline_circle", b.outlineCircle},
                       {"split", b.split}});
    cams.push_back({{"name", rig[c].name},
                    {"blobs", blobs},
                    {"ms", st.total() * 1e3},
                    {"stage_ms",
                     {{"table", st.table * 1e3},
                      {"mask", st.mask * 1e3},
                      {"background", st.edges * 1e3},
                      {"change", st.difference * 1e3},
                      {"shadows", st.shadows * 1e3},
                      {"blobs", st.blobs * 1e3}}}});
    t << rig[c].name << ": " << views.back().blobs.size() << " blobs, " << st.total() * 1e3 << " ms\n";
  }
  vision::Fusion fusion;
  json obstacles = json::array();
  for (const auto& f : fusion.update(views, 0.0)) {
    json leftOut = json::array();
    for (const auto& l : f.leftOut) leftOut.push_back({{"camera", l.camera}, {"why", l.why}});
    obstacles.push_back({{"position", vec3(f.centre)},
                         {"radius", f.radius},
                         {"radius_from_silhouettes", f.silhouetteRadius},
                         {"cameras", f.views},
                         {"left_out", leftOut},
                         {"merged", f.merged},
                         {"residual", f.gap},
                         {"reprojection_px", f.reprojection},
                         {"dlt_position", vec3(f.dlt)},
                         {"dlt_reprojection_px", f.dltReprojection}});
    t << "obstacle at (" << f.centre.x() << ", " << f.centre.y() << ", " << f.centre.z() << ") m, radius " << f.radius
      << " m, cameras " << f.views.size() << ", ray gap " << f.gap * 1e3 << " mm, reprojection " << f.reprojection << " px; DLT ("
      << f.dlt.x() << ", " << f.dlt.y() << ", " << f.dlt.z() << ") m, " << f.dltReprojection << " px"
      << (f.merged ? "; merged with another object in the other views" : "") << "\n";
    for (const auto& l : f.leftOut)
      t << "  camera " << (l.camera >= 0 && l.camera < static_cast<int>(rig.size()) ? rig[static_cast<std::size_t>(l.camera)].name
                                                                                       : std::to_string(l.camera))
        << " left out: " << l.why << "\n";
  }
  emit(out, {{"command", "vision detect"}, {"method", a.method}, {"obstacles", obstacles}, {"cameras", cams}}, t.str());
}

// ---------------------------------------------------------------- bench
struct BenchArgs {
  int frames = 1000;
  double seconds = 5;
  std::string method = "scharr-diff";
  bool lit = false;
};

json toJson(const util::Percentiles& s) { return {{"median", s.p50}, {"p99", s.p99}, {"mean", s.mean}, {"max", s.max}}; }

/// A camera of pre-rendered frames at a fixed rate: the pipeline's load without the renderer's.
class ReplayFrames : public vision::CameraSource {
 public:
  ReplayFrames(std::vector<cv::Mat> frames, cv::Mat background, double fps)
      : frames_(std::move(frames)), background_(std::move(background)), period_(1.0 / fps) {}
  std::string describe() const override { return "pre-rendered frames"; }
  bool open(std::string&) override {
    next_ = std::chrono::steady_clock::now();
    return true;
  }
  bool grab(cv::Mat& bgr, std::string&) override {
    next_ += std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(period_));
    std::this_thread::sleep_until(next_);
    bgr = frames_[i_++ % frames_.size()];
    return true;
  }
  bool background(cv::Mat& bgr) override {
    bgr = background_;
    return true;
  }

 private:
  std::vector<cv::Mat> frames_;
  cv::Mat background_;
  double period_;
  std::size_t i_ = 0;
  std::chrono::steady_clock::time_point next_;
};

void runBench(const Output& out, const BenchArgs& a) {
  vision::PipelineOptions po;
  if (!vision::parseBackgroundMethod(a.method, po.background.method))
    throw UsageError("--method: '" + a.method + "' is not scharr-diff, diff, running-average or mog2");
  const model::RobotModel m = loadRobotOrThrow("rv2f");
  const auto rig = vision::loadDefaultRig();
  const vision::SceneOptions cell;
  json modes = json::array();
  std::ostringstream t;
  t << std::fixed << std::setprecision(3);
  for (const auto& size : {cv::Size(320, 240), cv::Size(160, 120)}) {
    vision::Camera cam;
    vision::scaleCamera(rig[0], size.width, size.height, cam);
    vision::SceneOptions so;
    so.noise = 2.0;
    if (a.lit) so = vision::litCell();  // the harder cell: shading, highlights, shadows, a soft lens
    vision::SyntheticScene scene(m, so, 7);
    const cv::Mat bg = scene.render(cam), mask = scene.armMask(cam);
    // A sphere moving over the table: 50 distinct frames, processed in turn.
    std::vector<cv::Mat> frames;
    for (int k = 0; k < 50; ++k) {
      scene.spheres() = {{Eigen::Vector3d(0.2 + 0.3 * k / 50.0, 0.25 - 0.5 * k / 50.0, 0.06), 0.05}};
      frames.push_back(scene.render(cam));
    }
    vision::ScenePipeline p(po);
    p.setBackground(bg, mask);
    p.setWorkspace(vision::workspaceRegion(cam, cell.tableCentre, cell.tableHalfX, cell.tableHalfY, 0.5));
    std::vector<double> table, msk, back, change, shadows, blobs, total;
    std::size_t found = 0;
    for (int i = 0; i < a.frames; ++i) {
      found += p.process(frames[static_cast<std::size_t>(i) % frames.size()], mask).size();
      const auto& s = p.times();
      table.push_back(s.table * 1e3);
      msk.push_back(s.mask * 1e3);
      back.push_back(s.edges * 1e3);
      change.push_back(s.difference * 1e3);
      shadows.push_back(s.shadows * 1e3);
      blobs.push_back(s.blobs * 1e3);
      total.push_back(s.total() * 1e3);
    }
    const util::Percentiles tot = util::percentiles(total);
    modes.push_back({{"width", size.width},
                     {"height", size.height},
                     {"frames", a.frames},
                     {"objects_per_frame", static_cast<double>(found) / a.frames},
                     {"stage_ms",
                      {{"table", toJson(util::percentiles(table))},
                       {"mask", toJson(util::percentiles(msk))},
                       {"background", toJson(util::percentiles(back))},
                       {"change", toJson(util::percentiles(change))},
                       {"shadows", toJson(util::percentiles(shadows))},
                       {"blobs", toJson(util::percentiles(blobs))}}},
                     {"total_ms", toJson(tot)}});
    t << size.width << "x" << size.height << ": pipeline median " << tot.p50 << " ms, p99 " << tot.p99 << " ms over " << a.frames
      << " frames (" << static_cast<double>(found) / a.frames << " objects per frame)\n";
  }

  // Fusion over the rig's three cameras, with more and more spheres of one colour on the
  // table: the hypotheses grow with the blobs, and each keeps its silhouettes' sphere.
  json fusionRows = json::array();
  for (int objects : {1, 4, 8}) {
    vision::SceneOptions so;
    so.noise = 2.0;
    if (a.lit) so = vision::litCell();
    vision::SyntheticScene scene(m, so, 11);
    std::vector<vision::ScenePipeline> pipes;
    for (std::size_t c = 0; c < rig.size(); ++c) {
      pipes.emplace_back(po);
      pipes[c].setBackground(scene.render(rig[c]), scene.armMask(rig[c]));
      pipes[c].setWorkspace(vision::workspaceRegion(rig[c], cell.tableCentre, cell.tableHalfX, cell.tableHalfY, 0.5));
    }
    // 3 cm balls over the table; the side cameras see several of the eight merged.
    const double places[8][2] = {{0.45, -0.25}, {0.55, 0.25}, {0.3, 0.3},  {0.35, -0.1},
                                 {0.62, 0.02},  {0.25, -0.32}, {0.7, -0.25}, {0.45, 0.1}};
    for (int k = 0; k < objects; ++k) scene.spheres().push_back({Eigen::Vector3d(places[k][0], places[k][1], 0.03), 0.03});
    std::vector<vision::CameraBlobs> views;
    std::size_t blobs = 0;
    for (std::size_t c = 0; c < rig.size(); ++c) {
      views.push_back({&rig[c], pipes[c].process(scene.render(rig[c]), scene.armMask(rig[c])), static_cast<int>(c)});
      blobs += views.back().blobs.size();
    }
    std::vector<double> ms;
    std::size_t fused = 0;
    const int rounds = std::max(20, a.frames / 10);
    for (int i = 0; i < rounds; ++i) {
      vision::Fusion fusion;
      const auto t0 = std::chrono::steady_clock::now();
      fused = fusion.update(views, 0.0).size();
      ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    const util::Percentiles f = util::percentiles(ms);
    fusionRows.push_back({{"spheres", objects}, {"blobs", blobs}, {"fused", fused}, {"rounds", rounds}, {"fusion_ms", toJson(f)}});
    t << "fusion of " << objects << " spheres (" << blobs << " blobs in 3 cameras, " << fused << " fused): median " << f.p50
      << " ms, p99 " << f.p99 << " ms\n";
  }

  // Two cameras at 50 fps in parallel threads: how regular is each camera's task?
  json jitter = json::array();
  if (a.seconds > 0) {
    std::vector<std::unique_ptr<vision::CameraWorker>> workers;
    auto scene = std::make_shared<vision::SharedScene>();
    scene->setPose(m.readyPose());
    for (int c = 0; c < 2; ++c) {
      vision::SceneOptions so;
      so.noise = 2.0;
      if (a.lit) so = vision::litCell();
      vision::SyntheticScene s(m, so, static_cast<unsigned>(c + 3));
      const cv::Mat bg = s.render(rig[static_cast<std::size_t>(c)]);
      std::vector<cv::Mat> frames;
      for (int k = 0; k < 25; ++k) {
        s.spheres() = {{Eigen::Vector3d(0.2 + 0.3 * k / 25.0, 0.25, 0.06), 0.05}};
        frames.push_back(s.render(rig[static_cast<std::size_t>(c)]));
      }
      workers.push_back(std::make_unique<vision::CameraWorker>(std::make_unique<ReplayFrames>(frames, bg, 50.0),
                                                               rig[static_cast<std::size_t>(c)], m, scene, po));
    }
    for (auto& w : workers) {
      std::string e;
      if (!w->start(e)) throw UsageError("vision bench: " + e);
    }
    // Each camera's results as they come: capture-to-capture interval and processing time.
    std::vector<std::vector<double>> intervals(2), process(2), pipeline(2);
    std::vector<double> last(2, -1);
    const auto end = std::chrono::steady_clock::now() +
                     std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(a.seconds));
    while (std::chrono::steady_clock::now() < end)
      for (int c = 0; c < 2; ++c) {
        vision::CameraResult r;
        if (!workers[static_cast<std::size_t>(c)]->forFusion().waitTake(r, std::chrono::milliseconds(5))) continue;
        const double done = r.frame.stamp + r.processSeconds;
        if (last[static_cast<std::size_t>(c)] >= 0)
          intervals[static_cast<std::size_t>(c)].push_back((done - last[static_cast<std::size_t>(c)]) * 1e3);
        last[static_cast<std::size_t>(c)] = done;
        process[static_cast<std::size_t>(c)].push_back(r.processSeconds * 1e3);
        pipeline[static_cast<std::size_t>(c)].push_back(r.times.total() * 1e3);
      }
    for (int c = 0; c < 2; ++c) {
      auto& w = *workers[static_cast<std::size_t>(c)];
      const auto& iv = intervals[static_cast<std::size_t>(c)];
      double sd = 0, mean = 0, worst = 0;
      for (double x : iv) mean += x;
      mean /= std::max<std::size_t>(1, iv.size());
      for (double x : iv) {
        sd += (x - mean) * (x - mean);
        worst = std::max(worst, std::abs(x - 20.0));
      }
      sd = std::sqrt(sd / std::max<std::size_t>(1, iv.size()));
      const util::Percentiles pr = util::percentiles(process[static_cast<std::size_t>(c)]),
                              pl = util::percentiles(pipeline[static_cast<std::size_t>(c)]);
      const auto st = w.stats();
      jitter.push_back({{"camera", w.camera().name},
                        {"frames", st.frames},
                        {"dropped", st.dropped},
                        {"period_ms", 20.0},
                        {"interval_mean_ms", mean},
                        {"interval_std_ms", sd},
                        {"interval_worst_deviation_ms", worst},
                        {"process_ms", toJson(pr)},
                        {"pipeline_ms", toJson(pl)}});
      t << w.camera().name << " at 50 fps beside another camera: interval " << mean << " ms +- " << sd << " (worst deviation "
        << worst << " ms), processing median " << pr.p50 << " ms, p99 " << pr.p99 << " ms (pipeline " << pl.p50 << " / " << pl.p99
        << "), " << st.frames << " frames\n";
    }
    for (auto& w : workers) w->stop();
  }
  emit(out, {{"command", "vision bench"}, {"method", a.method}, {"modes", modes}, {"fusion", fusionRows}, {"two_cameras", jitter}},
       t.str());
}

// ---------------------------------------------------------------- operators
struct OperatorArgs {
  int runs = 50;
};

void runOperators(const Output& out, const OperatorArgs& a) {
  const model::RobotModel m = loadRobotOrThrow("rv2f");
  const auto rig = vision::loadDefaultRig();
  vision::SceneOptions so;
  so.noise = 2.0;
  vision::SyntheticScene scene(m, so, 3);
  scene.spheres() = {{Eigen::Vector3d(0.35, 0.25, 0.06), 0.05}, {Eigen::Vector3d(0.55, -0.3, 0.05), 0.04}};
  cv::Mat grey;
  cv::cvtColor(scene.render(rig[0]), grey, cv::COLOR_BGR2GRAY);
  const cv::Mat tex = vision::texturedImage(cv::Size(320, 240), 7);
  json ops = json::array();
  std::ostringstream t;
  t << std::fixed << std::setprecision(3) << "operator        ms (median, 320x240)   found\n";
  auto time = [&](const char* name, const cv::Mat& img, auto&& f) {
    std::vector<double> ms;
    std::size_t n = 0;
    for (int i = 0; i < a.runs; ++i) {
      const auto t0 = std::chrono::steady_clock::now();
      n = f(img);
      ms.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() * 1e3);
    }
    const util::Percentiles s = util::percentiles(ms);
    ops.push_back({{"operator", name}, {"ms", toJson(s)}, {"found", n}});
    t << std::left << std::setw(16) << name << std::right << std::setw(8) << s.p50 << std::setw(22) << n << "\n";
  };
  time("harris", grey, [](const cv::Mat& g) { return vision::harrisCorners(g).size(); });
  time("fast", grey, [](const cv::Mat& g) { return vision::fastCorners(g).size(); });
  time("susan", grey, [](const cv::Mat& g) { return vision::susanCorners(g).size(); });
  time("sobel", grey, [](const cv::Mat& g) { return static_cast<std::size_t>(cv::countNonZero(vision::sobelEdges(g) > 20)); });
  time("scharr", grey,
       [](const cv::Mat& g) { return static_cast<std::size_t>(cv::countNonZero(vision::scharrEdgesGrey(g) > 20)); });
  time("canny", grey, [](const cv::Mat& g) { return static_cast<std::size_t>(cv::countNonZero(vision::cannyEdges(g))); });
  time("log-1.4", grey, [](const cv::Mat& g) { return vision::logBlobs(g, 1.4).size(); });
  time("mser", grey, [](const cv::Mat& g) { return vision::mserRegions(g).size(); });
  time("sift", tex, [](const cv::Mat& g) { return vision::siftFeatures(g).size(); });
  time("surf", tex, [](const cv::Mat& g) { return vision::Surf().detectAndCompute(g).keypoints.size(); });
  time("hog", grey, [](const cv::Mat& g) { return vision::hogDescriptor(g).size(); });
  t << "(corners, edges, blobs, HOG on the synthetic cell; SIFT and SURF on a textured image)\n";

  // SURF beside SIFT: keypoints that reappear after a rotation and a scaling.
  json rep = json::array();
  const vision::Surf surf;
  const auto sa = surf.detectAndCompute(tex);
  const auto fa = vision::siftFeatures(tex);
  t << "\nrepeatability    SURF    SIFT\n";
  for (const auto& [deg, scale] :
       std::vector<std::pair<double, double>>{{15, 1.0}, {30, 1.0}, {45, 1.0}, {90, 1.0}, {0, 1.2}, {0, 1.5}, {30, 1.2}}) {
    const cv::Mat A = cv::getRotationMatrix2D(cv::Point2f(160, 120), deg, scale);
    cv::Mat w;
    cv::warpAffine(tex, w, A, tex.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);
    const auto rs = vision::repeatability(sa.keypoints, surf.detectAndCompute(w).keypoints, A, tex.size(), w.size());
    const auto rf = vision::repeatability(fa, vision::siftFeatures(w), A, tex.size(), w.size());
    rep.push_back({{"rotation_deg", deg}, {"scale", scale}, {"surf", rs.ratio}, {"sift", rf.ratio}});
    t << std::setw(4) << static_cast<int>(deg) << " deg x" << std::setprecision(1) << scale << std::setprecision(3)
      << std::setw(10) << rs.ratio << std::setw(8) << rf.ratio << "\n";
  }
  emit(out, {{"command", "vision operators"}, {"operators", ops}, {"repeatability", rep}}, t.str());
}

// ---------------------------------------------------------------- calibration
struct CalibArgs {
  std::string images, board = "9x6", out, camera, points;
  double square = 0.025;
  int views = 12;
};

void runCalibrate(const Output& out, const CalibArgs& a) {
  vision::Chessboard board;
  if (!vision::Chessboard::parse(a.board, board))
    throw UsageError("--board: '" + a.board + "' is not COLSxROWS of inner corners (e.g. 9x6)");
  board.square = a.square;
  std::error_code ec;
  if (!fs::is_directory(a.images, ec)) throw UsageError("--images: " + a.images + ": not a folder");
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(a.images, ec)) {
    const std::string ext = e.path().extension().string();
    if (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp" || ext == ".ppm" || ext == ".pgm")
      files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) throw UsageError("--images: " + a.images + " holds no images (png, jpg, bmp, ppm, pgm)");
  vision::CalibrationResult r;
  try {
    r = vision::calibrateFromImages(files, board);
  } catch (const vision::CameraFileError& e) {
    throw UsageError(e.what());
  }
  r.camera.name = a.out.empty() ? "calibrated" : fs::path(a.out).stem().string();
  if (!a.out.empty()) {
    try {
      vision::saveCamera(r.camera, a.out);
    } catch (const vision::CameraFileError& e) {
      throw UsageError(std::string("--out: ") + e.what());
    }
  }
  const auto& K = r.camera.K;
  std::ostringstream t;
  t << std::fixed << std::setprecision(3) << "board found in " << r.used.size() << " of " << files.size() << " images; RMS "
    << r.rms << " px\nfx " << K(0, 0) << " fy " << K(1, 1) << " cx " << K(0, 2) << " cy " << K(1, 2) << " px; k1 "
    << r.camera.dist(0) << " k2 " << r.camera.dist(1) << " p1 " << r.camera.dist(2) << " p2 " << r.camera.dist(3) << "\n";
  if (!a.out.empty()) t << "written to " << a.out << " (extrinsics: R = I, t = 0 until `vision locate`)\n";
  json dist = json::array();
  for (int i = 0; i < 5; ++i) dist.push_back(r.camera.dist(i));
  emit(out,
       {{"command", "vision calibrate"},
        {"rms_px", r.rms},
        {"fx", K(0, 0)},
        {"fy", K(1, 1)},
        {"cx", K(0, 2)},
        {"cy", K(1, 2)},
        {"distortion", dist},
        {"width", r.camera.width},
        {"height", r.camera.height},
        {"used", r.used},
        {"rejected", r.rejected},
        {"file", a.out}},
       t.str());
}

void runBoard(const Output& out, const CalibArgs& a) {
  vision::Chessboard board;
  if (!vision::Chessboard::parse(a.board, board))
    throw UsageError("--board: '" + a.board + "' is not COLSxROWS of inner corners (e.g. 9x6)");
  board.square = a.square;
  vision::Camera c;
  try {
    c = a.camera.empty() ? vision::loadDefaultRig()[0] : vision::loadCamera(a.camera);
  } catch (const vision::CameraFileError& e) {
    throw UsageError(std::string("--camera: ") + e.what());
  }
  std::error_code ec;
  fs::create_directories(a.out, ec);
  if (!fs::is_directory(a.out)) throw UsageError("--out: " + a.out + ": cannot create the folder");
  json files = json::array();
  int k = 0;
  for (const auto& v : vision::boardViewCameras(c, board, a.views)) {
    const std::string f = a.out + "/board-" + std::to_string(100 + k++).substr(1) + ".png";
    if (!cv::imwrite(f, vision::renderChessboard(v, board))) throw UsageError("--out: cannot write " + f);
    files.push_back(f);
  }
  emit(out, {{"command", "vision board"}, {"files", files}},
       std::to_string(files.size()) + " chessboard views in " + a.out + "\n");
}

void runLocate(const Output& out, const CalibArgs& a) {
  vision::Camera c;
  try {
    c = vision::loadCamera(a.camera);
  } catch (const vision::CameraFileError& e) {
    throw UsageError(std::string("--camera: ") + e.what());
  }
  std::ifstream in(a.points);
  if (!in) throw UsageError("--points: " + a.points + ": cannot be read");
  json j;
  try {
    in >> j;
  } catch (const json::exception& e) {
    throw UsageError("--points: " + a.points + ": not JSON (" + e.what() + ")");
  }
  if (!j.is_array()) throw UsageError("--points: " + a.points + ": want [{\"world\": [x, y, z], \"pixel\": [u, v]}, ...]");
  std::vector<Eigen::Vector3d> world;
  std::vector<Eigen::Vector2d> px;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const std::string w = "--points: " + a.points + ": /" + std::to_string(i);
    if (!j[i].is_object() || !j[i].contains("world") || !j[i].contains("pixel"))
      throw UsageError(w + ": want {\"world\": [x, y, z], \"pixel\": [u, v]}");
    world.push_back(readVec3(j[i]["world"], w + "/world"));
    const json& p = j[i]["pixel"];
    if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number())
      throw UsageError(w + "/pixel: want [u, v] in px");
    px.emplace_back(p[0].get<double>(), p[1].get<double>());
  }
  double rms = 0;
  vision::Camera located;
  try {
    located = vision::locateCamera(c, world, px, &rms);
  } catch (const vision::CameraFileError& e) {
    throw UsageError(std::string("--points: ") + e.what());
  }
  const std::string target = a.out.empty() ? a.camera : a.out;
  try {
    vision::saveCamera(located, target);
  } catch (const vision::CameraFileError& e) {
    throw UsageError(std::string("--out: ") + e.what());
  }
  json R = json::array();
  for (int r = 0; r < 3; ++r) R.push_back({located.R(r, 0), located.R(r, 1), located.R(r, 2)});
  std::ostringstream t;
  t << std::fixed << std::setprecision(4) << "camera centre (" << located.centre().x() << ", " << located.centre().y() << ", "
    << located.centre().z() << ") m, reprojection RMS " << rms << " px over " << world.size() << " points; written to " << target
    << "\n";
  emit(out,
       {{"command", "vision locate"},
        {"rotation_matrix", R},
        {"translation_vector", vec3(located.t)},
        {"centre", vec3(located.centre())},
        {"rms_px", rms},
        {"file", target}},
       t.str());
}

}  // namespace

void addVisionCommands(CLI::App& app, const Output& out, std::function<void()>& action) {
  CLI::App* v = app.add_subcommand("vision", "Camera rig: synthetic views, detection and fusion, calibration, benchmark");
  v->require_subcommand(1);

  auto sa = std::make_shared<SynthArgs>();
  CLI::App* s = v->add_subcommand("synth",
                                  "Render a scene file through the cameras: <camera>-background.png (the empty\n"
                                  "cell) and <camera>-frame.png (with the scene's obstacles) per camera.");
  s->add_option("--calibration", sa->calibration, "camera files A,B[,C] (default: resources/cameras/rv2f-*.yaml)");
  s->add_option("--scene", sa->scene,
                "scene JSON: {\"robot\", \"q\", \"spheres\": [{\"centre\", \"radius\", \"colour\"}], \"boxes\": [{\"centre\",\n"
                "\"half_size\"}], \"noise\", \"gain\", \"seed\"} (m, rad, BGR)")
      ->required();
  s->add_option("--out", sa->out, "folder for the images")->required();
  s->callback([&out, &action, sa] { action = [&out, sa] { runSynth(out, *sa); }; });

  auto da = std::make_shared<DetectArgs>();
  CLI::App* d = v->add_subcommand(
      "detect",
      "Find obstacles in one frame per camera against its background image: the thesis's pipeline\n"
      "(HSV table, the arm masked at its pose, background method, blobs) per camera, then fusion\n"
      "(ray gap and colour correspondence, pairwise midpoints and DLT). Positions in m, world frame.");
  d->add_option("--calibration", da->calibration, "camera files A,B[,C] (default: resources/cameras/rv2f-*.yaml)");
  d->add_option("--background", da->background, "background images, one per camera, in the same order")->required();
  d->add_option("--frames", da->frames, "frames, one per camera, in the same order")->required();
  d->add_option("--method", da->method, "background method: scharr-diff (the thesis's), diff, running-average or mog2")
      ->capture_default_str();
  d->add_option("--robot", da->robot, "the arm in the cell (for its mask)")->capture_default_str();
  d->add_option("--q", da->q, "the arm's joints q1,...,qn [rad] in the frames (default: ready pose)");
  d->add_flag("--no-arm-mask", da->noArmMask, "do not mask the arm (frames without it)");
  d->callback([&out, &action, da] { action = [&out, da] { runDetect(out, *da); }; });

  auto ba = std::make_shared<BenchArgs>();
  CLI::App* b = v->add_subcommand("bench",
                                  "Per-stage time per frame at 320x240 and 160x120 (median, p99), fusion's time over\n"
                                  "three cameras with 1, 4 and 8 spheres, and the jitter of two cameras' tasks at 50 fps\n"
                                  "in parallel threads.");
  b->add_option("--frames", ba->frames, "frames per mode")->capture_default_str()->check(CLI::Range(10, 1000000));
  b->add_option("--seconds", ba->seconds, "how long the two-camera run lasts [s] (0: skip it)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 600.0));
  b->add_option("--method", ba->method, "background method: scharr-diff, diff, running-average or mog2")->capture_default_str();
  b->add_flag("--lit", ba->lit, "time the lit cell (shading, highlights, shadows, blur) instead of the flat one");
  b->callback([&out, &action, ba] { action = [&out, ba] { runBench(out, *ba); }; });

  auto oa = std::make_shared<OperatorArgs>();
  CLI::App* op = v->add_subcommand("operators",
                                   "Time the operator catalogue (Harris, FAST, SUSAN, Sobel, Scharr, Canny, LoG, MSER,\n"
                                   "SIFT, SURF, HOG) at 320x240, and SURF's repeatability beside SIFT's under rotation\n"
                                   "and scale.");
  op->add_option("--runs", oa->runs, "runs per operator (the median is reported)")
      ->capture_default_str()
      ->check(CLI::Range(1, 10000));
  op->callback([&out, &action, oa] { action = [&out, oa] { runOperators(out, *oa); }; });

  auto ca = std::make_shared<CalibArgs>();
  CLI::App* c = v->add_subcommand("calibrate", "Intrinsics from chessboard images (OpenCV corners, sub-pixel, calibrateCamera).");
  c->add_option("--images", ca->images, "folder of chessboard views")->required();
  c->add_option("--board", ca->board, "inner corners COLSxROWS")->capture_default_str();
  c->add_option("--square", ca->square, "square size [m]")->capture_default_str()->check(CLI::Range(1e-4, 1.0));
  c->add_option("--out", ca->out, "write the camera file (YAML or JSON by extension)");
  c->callback([&out, &action, ca] { action = [&out, ca] { runCalibrate(out, *ca); }; });

  auto ga = std::make_shared<CalibArgs>();
  CLI::App* g = v->add_subcommand("board",
                                  "Render synthetic chessboard views through a camera (for calibration tests and demos).");
  g->add_option("--camera", ga->camera, "camera file whose K and distortion are used (default: the rig's first)");
  g->add_option("--board", ga->board, "inner corners COLSxROWS")->capture_default_str();
  g->add_option("--square", ga->square, "square size [m]")->capture_default_str()->check(CLI::Range(1e-4, 1.0));
  g->add_option("--views", ga->views, "how many views")->capture_default_str()->check(CLI::Range(3, 100));
  g->add_option("--out", ga->out, "folder for the images")->required();
  g->callback([&out, &action, ga] { action = [&out, ga] { runBoard(out, *ga); }; });

  auto la = std::make_shared<CalibArgs>();
  CLI::App* l = v->add_subcommand("locate",
                                  "A camera's pose (extrinsics) from reference points with known world coordinates and\n"
                                  "their pixels (solvePnP); K and distortion are kept.");
  l->add_option("--camera", la->camera, "camera file (its intrinsics)")->required();
  l->add_option("--points", la->points, "JSON [{\"world\": [x, y, z], \"pixel\": [u, v]}, ...], at least 4")->required();
  l->add_option("--out", la->out, "write the located camera here (default: update --camera)");
  l->callback([&out, &action, la] { action = [&out, la] { runLocate(out, *la); }; });
}

}  // namespace wb::cli
