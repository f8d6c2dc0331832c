// SPDX-License-Identifier: Apache-2.0
// Camera sources as the plugins make them, and the vision rig on top: replay of image
// folders (order, loop, end, bad paths), the V4L2 source's messages with no camera, the
// synthetic camera's modes and background; camera workers refusing frames that do not fit
// their calibration; the rig fusing three cameras into the NMPC's feed and carrying on when
// one camera stalls.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <thread>

#include "FileSource.hpp"
#include "SyntheticSource.hpp"
#include "V4l2Source.hpp"
#include "model/RobotLoader.hpp"
#include "vision/CameraFile.hpp"
#include "vision/VisionRig.hpp"

using namespace wb;
namespace fs = std::filesystem;

namespace {

#if defined(__SANITIZE_THREAD__)
// OpenCV's parallel loops run on TBB, which ThreadSanitizer cannot see synchronise: with
// OpenCV single-threaded, the threads left are ours (camera workers, fusion), all checked.
const int kOpenCvSequential = (cv::setNumThreads(0), 0);
#endif

struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() / ("wb_cams_" + std::to_string(::getpid()) + "_" + std::to_string(counter()++));
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  static int& counter() {
    static int n = 0;
    return n;
  }
};

/// A grey image whose pixel (0, 0) carries its number, for checking the replay's order.
cv::Mat numbered(int k) {
  cv::Mat m(240, 320, CV_8UC3, cv::Scalar(90, 90, 90));
  m.at<cv::Vec3b>(0, 0) = cv::Vec3b(static_cast<uchar>(k), 0, 0);
  return m;
}

vision::SourceSpec fileSpec(const std::string& location, bool loop) {
  vision::SourceSpec s;
  s.kind = "file";
  s.location = location;
  s.loop = loop;
  s.mode.fps = 500;  // fast replay for the test
  return s;
}

/// A source that delivers frames of another source until told to stall, then blocks in grab
/// (as an unplugged camera in a driver's read) until released.
class StallingSource : public vision::CameraSource {
 public:
  explicit StallingSource(std::unique_ptr<vision::CameraSource> inner) : inner_(std::move(inner)) {}
  std::string describe() const override { return "stalling " + inner_->describe(); }
  bool open(std::string& e) override { return inner_->open(e); }
  bool grab(cv::Mat& bgr, std::string& e) override {
    std::unique_lock<std::mutex> l(m_);
    cv_.wait(l, [this] { return !stalled_ || released_; });
    if (released_) {
      e = "released";
      return false;
    }
    l.unlock();
    return inner_->grab(bgr, e);
  }
  bool background(cv::Mat& bgr) override { return inner_->background(bgr); }
  void stall() {
    std::lock_guard<std::mutex> l(m_);
    stalled_ = true;
  }
  void release() {
    {
      std::lock_guard<std::mutex> l(m_);
      released_ = true;
    }
    cv_.notify_all();
  }

 private:
  std::unique_ptr<vision::CameraSource> inner_;
  std::mutex m_;
  std::condition_variable cv_;
  bool stalled_ = false, released_ = false;
};

}  // namespace

TEST(FileSource, ReplaysAFolderInNameOrderAndLoops) {
  TempDir d;
  for (int k : {2, 0, 1}) ASSERT_TRUE(cv::imwrite((d.path / ("frame-" + std::to_string(k) + ".png")).string(), numbered(k)));
  std::ofstream(d.path / "notes.txt") << "not an image";
  plugins::FileSource src(fileSpec(d.path.string(), true));
  std::string e;
  ASSERT_TRUE(src.open(e)) << e;
  EXPECT_NE(src.describe().find("3 images"), std::string::npos) << src.describe();
  cv::Mat f;
  for (int i = 0; i < 7; ++i) {
    ASSERT_TRUE(src.grab(f, e)) << e;
    EXPECT_EQ(f.at<cv::Vec3b>(0, 0)[0], i % 3) << "frame " << i;
    EXPECT_EQ(f.type(), CV_8UC3);
  }
}

TEST(FileSource, WithoutLoopEndsWithASentence) {
  TempDir d;
  for (int k = 0; k < 2; ++k) ASSERT_TRUE(cv::imwrite((d.path / ("f" + std::to_string(k) + ".png")).string(), numbered(k)));
  plugins::FileSource src(fileSpec(d.path.string(), false));
  std::string e;
  ASSERT_TRUE(src.open(e)) << e;
  cv::Mat f;
  ASSERT_TRUE(src.grab(f, e));
  ASSERT_TRUE(src.grab(f, e));
  EXPECT_FALSE(src.grab(f, e));
  EXPECT_NE(e.find("end of the 2 images"), std::string::npos) << e;
}

TEST(FileSource, BadLocationsAreNamed) {
  TempDir d;
  std::string e;
  plugins::FileSource missing(fileSpec((d.path / "nothing").string(), true));
  EXPECT_FALSE(missing.open(e));
  EXPECT_NE(e.find("does not exist"), std::string::npos) << e;
  plugins::FileSource empty(fileSpec(d.path.string(), true));
  EXPECT_FALSE(empty.open(e));
  EXPECT_NE(e.find("holds no images"), std::string::npos) << e;
  const fs::path junk = d.path / "junk.bin";
  std::ofstream(junk) << "garbage, not a video";
  plugins::FileSource bad(fileSpec(junk.string(), true));
  EXPECT_FALSE(bad.open(e));
  EXPECT_NE(e.find("neither an image folder, an image nor a video"), std::string::npos) << e;
}

TEST(V4l2Source, AMissingDeviceIsASentenceNotAHang) {
  vision::SourceSpec s;
  s.kind = "v4l2";
  s.location = "/dev/video97";
  plugins::V4l2Source src(s);
  std::string e;
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(src.open(e));
  EXPECT_NE(e.find("/dev/video97 does not exist"), std::string::npos) << e;
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(5));
  s.location = "camera";
  plugins::V4l2Source bad(s);
  EXPECT_FALSE(bad.open(e));
  EXPECT_NE(e.find("'camera' is not a capture device"), std::string::npos) << e;
  EXPECT_EQ(plugins::V4l2Source::deviceIndex("/dev/video12"), 12);
  EXPECT_EQ(plugins::V4l2Source::deviceIndex("3"), 3);
  EXPECT_EQ(plugins::V4l2Source::deviceIndex("/dev/videoX"), -1);
  for (const auto& dev : plugins::V4l2Source::devices()) EXPECT_GE(plugins::V4l2Source::deviceIndex(dev), 0) << dev;
}

TEST(SyntheticSource, RendersTheModeAndKnowsTheEmptyCell) {
  const model::RobotModel m = model::loadRobot("rv2f");
  const auto rig = vision::loadDefaultRig();
  auto scene = std::make_shared<vision::SharedScene>();
  scene->setPose(m.readyPose());
  scene->setObstacles({{Eigen::Vector3d(0.35, 0.25, 0.06), 0.05}});
  vision::SourceSpec s;
  s.robot = &m;
  s.scene = scene;
  s.camera = rig[0];
  s.mode = vision::SourceMode::qqvga100();
  plugins::SyntheticSource src(s);
  std::string e;
  ASSERT_TRUE(src.open(e)) << e;
  cv::Mat frame, bg;
  ASSERT_TRUE(src.grab(frame, e));
  EXPECT_EQ(frame.cols, 160);
  EXPECT_EQ(frame.rows, 120);
  ASSERT_TRUE(src.background(bg));
  vision::Camera small;
  ASSERT_TRUE(vision::scaleCamera(rig[0], 160, 120, small));
  Eigen::Vector2d px;
  ASSERT_TRUE(small.project(Eigen::Vector3d(0.35, 0.25, 0.06), px));
  const cv::Vec3b inFrame = frame.at<cv::Vec3b>(cvRound(px.y()), cvRound(px.x()));
  const cv::Vec3b inBg = bg.at<cv::Vec3b>(cvRound(px.y()), cvRound(px.x()));
  EXPECT_NEAR(inFrame[0], 200, 5) << "the sphere's blue";
  EXPECT_NEAR(inBg[1], 150, 5) << "the table's green where the sphere was";

  s.mode = {200, 100, 50};
  plugins::SyntheticSource wrongAspect(s);
  EXPECT_FALSE(wrongAspect.open(e));
  EXPECT_NE(e.find("aspect ratio"), std::string::npos) << e;
  s.robot = nullptr;
  plugins::SyntheticSource noRobot(s);
  EXPECT_FALSE(noRobot.open(e));
  EXPECT_NE(e.find("no robot model"), std::string::npos) << e;
}

TEST(SourceMode, ParsesAndRefuses) {
  vision::SourceMode m;
  EXPECT_TRUE(vision::SourceMode::parse("160x120@100", m));
  EXPECT_EQ(m.width, 160);
  EXPECT_EQ(m.fps, 100);
  EXPECT_EQ(m.text(), "160x120@100");
  const vision::SourceMode before = m;
  for (const char* bad : {"", "320x240", "320x240@", "320*240@50", "0x240@50", "320x240@0", "320x240@50fps"}) {
    EXPECT_FALSE(vision::SourceMode::parse(bad, m)) << bad;
    EXPECT_EQ(m.width, before.width) << bad;
  }
}

TEST(CameraWorker, RefusesFramesOfAnotherShapeAndScalesBinnedOnes) {
  const model::RobotModel m = model::loadRobot("rv2f");
  const auto rig = vision::loadDefaultRig();
  TempDir d;
  ASSERT_TRUE(cv::imwrite((d.path / "wide.png").string(), cv::Mat(100, 400, CV_8UC3, cv::Scalar(90, 90, 90))));
  vision::CameraWorker wrong(std::make_unique<plugins::FileSource>(fileSpec((d.path / "wide.png").string(), true)), rig[0], m,
                             nullptr);
  std::string e;
  ASSERT_TRUE(wrong.start(e)) << e;
  for (int i = 0; i < 200 && wrong.stats().error.empty(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  EXPECT_NE(wrong.stats().error.find("400x100 frame does not match its calibration's 320x240"), std::string::npos)
      << wrong.stats().error;
  vision::CameraResult r;
  EXPECT_FALSE(wrong.latest(r)) << "nothing published from a frame that does not fit";
  wrong.stop();

  auto scene = std::make_shared<vision::SharedScene>();
  vision::SourceSpec s;
  s.robot = &m;
  s.scene = scene;
  s.camera = rig[0];
  s.mode = vision::SourceMode::qqvga100();
  vision::CameraWorker binned(std::make_unique<plugins::SyntheticSource>(s), rig[0], m, scene);
  ASSERT_TRUE(binned.start(e)) << e;
  ASSERT_TRUE(binned.forFusion().waitTake(r, std::chrono::milliseconds(2000)));
  EXPECT_EQ(r.camera.width, 160) << "the frame was processed with the binned calibration";
  EXPECT_NEAR(r.camera.K(0, 0), rig[0].K(0, 0) / 2, 1e-9);
  EXPECT_EQ(binned.camera().width, 320) << "the configured one stays";
  EXPECT_TRUE(binned.stats().error.empty()) << binned.stats().error;
}

TEST(VisionRig, FusesThreeCamerasIntoTheFeedAndSurvivesAStalledOne) {
  const model::RobotModel m = model::loadRobot("rv2f");
  const auto cams = vision::loadDefaultRig();
  vision::RigOptions o;
  o.timeout = 0.08;
  vision::VisionRig rig(m, o);
  rig.scene()->setPose(m.readyPose());
  rig.scene()->setObstacles({{Eigen::Vector3d(0.55, -0.3, 0.05), 0.04}});
  StallingSource* staller = nullptr;
  for (std::size_t c = 0; c < cams.size(); ++c) {
    vision::SourceSpec s;
    s.robot = &m;
    s.scene = rig.scene();
    s.camera = cams[c];
    s.sceneOptions.noise = 2.0;
    s.seed = static_cast<unsigned>(c + 1);
    auto synth = std::make_unique<plugins::SyntheticSource>(s);
    if (c == 2) {
      auto st = std::make_unique<StallingSource>(std::move(synth));
      staller = st.get();
      rig.addCamera(std::move(st), cams[c]);
    } else {
      rig.addCamera(std::move(synth), cams[c]);
    }
  }
  std::string e;
  ASSERT_TRUE(rig.start(e)) << e;
  auto feed = rig.feed();
  auto waitFor = [&](auto pred) {
    for (int i = 0; i < 400; ++i) {
      if (pred()) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  };
  world::ObstacleSet set;
  ASSERT_TRUE(waitFor([&] { return feed->read(set) && set.count == 1; }));
  EXPECT_NEAR(set.spheres[0][0], 0.55, 0.01);
  EXPECT_NEAR(set.spheres[0][1], -0.3, 0.01);
  EXPECT_NEAR(set.spheres[0][2], 0.05, 0.01);
  EXPECT_GT(set.spheres[0][3], 0.04) << "radius with the margin";
  ASSERT_TRUE(waitFor([&] {
    const auto s = rig.snapshot();
    return !s.objects.empty() && s.objects[0].views.size() == 3;
  }));

  // Camera 3 stalls: the rounds go on after the timeout, with the two others.
  staller->stall();
  const auto before = rig.snapshot();
  ASSERT_TRUE(waitFor([&] {
    const auto s = rig.snapshot();
    return s.timeouts > before.timeouts + 3 && !s.objects.empty() && s.objects[0].views.size() == 2 && !s.objects[0].stale;
  }));
  ASSERT_TRUE(waitFor([&] { return feed->read(set) && set.count == 1; }));
  EXPECT_NEAR(set.spheres[0][0], 0.55, 0.01);
  staller->release();  // its worker ends (its source "fails"); stop() joins it
  rig.stop();
  EXPECT_FALSE(rig.running());
}
