// SPDX-License-Identifier: Apache-2.0
// Calibration and background removal against known truth: a chessboard rendered through a
// camera with distortion gives back its intrinsics; reference points on the table give
// back a camera's pose; every background method finds a sphere placed in the cell, and the
// thesis's edge difference survives a change of lighting that a plain difference does not.
#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "model/RobotLoader.hpp"
#include "vision/Calibration.hpp"
#include "vision/CameraFile.hpp"
#include "vision/ScenePipeline.hpp"
#include "vision/SyntheticScene.hpp"

using namespace wb;
namespace fs = std::filesystem;

namespace {
fs::path tempDir(const std::string& tag) {
  const fs::path p = fs::temp_directory_path() / ("wb_calib_" + tag + "_" + std::to_string(::getpid()));
  fs::create_directories(p);
  return p;
}

/// Views of the board from around it, as `vision board` renders them.
std::vector<std::string> boardViews(const vision::Camera& c, const vision::Chessboard& b, const fs::path& dir, int n) {
  std::vector<std::string> files;
  int k = 0;
  for (const auto& v : vision::boardViewCameras(c, b, n)) {
    files.push_back((dir / ("board-" + std::to_string(k++) + ".png")).string());
    EXPECT_TRUE(cv::imwrite(files.back(), vision::renderChessboard(v, b)));
  }
  return files;
}
}  // namespace

TEST(Calibration, ChessboardViewsGiveBackTheIntrinsics) {
  vision::Camera truth;
  truth.width = 640;
  truth.height = 480;
  truth.K << 520, 0, 322, 0, 518, 243, 0, 0, 1;
  truth.dist << -0.12, 0.05, 0.0, 0.0, 0.0;
  vision::Chessboard board;
  ASSERT_TRUE(vision::Chessboard::parse("9x6", board));
  board.square = 0.025;
  const fs::path dir = tempDir("intrinsics");
  const auto files = boardViews(truth, board, dir, 12);
  const vision::CalibrationResult r = vision::calibrateFromImages(files, board);
  EXPECT_EQ(r.used.size(), files.size());
  EXPECT_LT(r.rms, 0.3) << "px";
  EXPECT_NEAR(r.camera.K(0, 0), 520, 520 * 0.01);
  EXPECT_NEAR(r.camera.K(1, 1), 518, 518 * 0.01);
  EXPECT_NEAR(r.camera.K(0, 2), 322, 3.0);
  EXPECT_NEAR(r.camera.K(1, 2), 243, 3.0);
  EXPECT_NEAR(r.camera.dist(0), -0.12, 0.03);
  EXPECT_EQ(r.camera.width, 640);
  fs::remove_all(dir);
}

TEST(Calibration, TooFewBoardsOrBadImagesAreNamed) {
  vision::Chessboard board;
  for (const char* bad : {"9", "9x", "1x6", "9x6x2", "ax6"}) EXPECT_FALSE(vision::Chessboard::parse(bad, board)) << bad;
  const fs::path dir = tempDir("bad");
  const std::string blank = (dir / "blank.png").string();
  ASSERT_TRUE(cv::imwrite(blank, cv::Mat(240, 320, CV_8UC1, cv::Scalar(128))));
  try {
    vision::calibrateFromImages({blank, blank}, board);
    FAIL() << "no board in any image";
  } catch (const vision::CameraFileError& e) {
    EXPECT_NE(std::string(e.what()).find("found in 0 of 2 images; at least 3"), std::string::npos) << e.what();
  }
  try {
    vision::calibrateFromImages({(dir / "missing.png").string()}, board);
    FAIL() << "a missing image";
  } catch (const vision::CameraFileError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.png: cannot be read as an image"), std::string::npos) << e.what();
  }
  const std::string other = (dir / "other.png").string();
  ASSERT_TRUE(cv::imwrite(other, cv::Mat(120, 160, CV_8UC1, cv::Scalar(128))));
  try {
    vision::calibrateFromImages({blank, other}, board);
    FAIL() << "sizes differ";
  } catch (const vision::CameraFileError& e) {
    EXPECT_NE(std::string(e.what()).find("is 160x120, the first image 320x240"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

TEST(Calibration, ReferencePointsGiveBackEachRigCamerasPose) {
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 0.3);  // px, a careful click
  const auto world = vision::tableReferencePoints();
  ASSERT_EQ(world.size(), 8u);
  for (const auto& truth : vision::loadDefaultRig()) {
    std::vector<Eigen::Vector2d> px;
    for (const auto& X : world) {
      Eigen::Vector2d p;
      ASSERT_TRUE(truth.project(X, p));
      px.push_back(p + Eigen::Vector2d(noise(rng), noise(rng)));
    }
    vision::Camera guess = truth;
    guess.R.setIdentity();
    guess.t.setZero();
    double rms = 0;
    const vision::Camera got = vision::locateCamera(guess, world, px, &rms);
    EXPECT_LT((got.centre() - truth.centre()).norm(), 0.01) << truth.name << " centre within 1 cm";
    const double angle = Eigen::AngleAxisd(got.R * truth.R.transpose()).angle();
    EXPECT_LT(angle, 0.5 * M_PI / 180) << truth.name;
    EXPECT_LT(rms, 1.0) << truth.name;
  }
  const auto rig = vision::loadDefaultRig();
  EXPECT_THROW(vision::locateCamera(rig[0], {world[0], world[1], world[2]}, {{1, 1}, {2, 2}, {3, 3}}), vision::CameraFileError);
  EXPECT_THROW(vision::locateCamera(rig[0], world, {{1, 1}}), vision::CameraFileError);
}

namespace {
struct Cell {
  model::RobotModel m = model::loadRobot("rv2f");
  std::vector<vision::Camera> rig = vision::loadDefaultRig();
};

/// Blobs per camera for `method`, the frame under a lighting gain.
std::vector<std::size_t> detect(const Cell& cell, vision::BackgroundMethod method, double gain) {
  std::vector<std::size_t> counts;
  for (const auto& cam : cell.rig) {
    vision::SceneOptions so;
    so.noise = 2.0;
    vision::SyntheticScene scene(cell.m, so, 5);
    vision::PipelineOptions po;
    po.background.method = method;
    vision::ScenePipeline p(po);
    p.setBackground(scene.render(cam), scene.armMask(cam));
    p.setWorkspace(vision::workspaceRegion(cam, so.tableCentre, so.tableHalfX, so.tableHalfY, 0.5));
    scene.spheres().push_back({Eigen::Vector3d(0.35, 0.25, 0.06), 0.05});
    scene.options().gain = gain;
    counts.push_back(p.process(scene.render(cam), scene.armMask(cam)).size());
  }
  return counts;
}
}  // namespace

TEST(Background, EveryMethodFindsThePlacedSphere) {
  const Cell cell;
  for (auto m : {vision::BackgroundMethod::ScharrDiff, vision::BackgroundMethod::Diff, vision::BackgroundMethod::RunningAverage,
                 vision::BackgroundMethod::Mog2})
    EXPECT_EQ(detect(cell, m, 1.0), (std::vector<std::size_t>{1, 1, 1})) << vision::backgroundMethodName(m);
  vision::BackgroundMethod parsed;
  EXPECT_TRUE(vision::parseBackgroundMethod("mog2", parsed));
  EXPECT_EQ(parsed, vision::BackgroundMethod::Mog2);
  EXPECT_FALSE(vision::parseBackgroundMethod("optical-flow", parsed));
}

TEST(Background, EdgeDifferenceSurvivesALightingChangeThatPlainDifferenceDoesNot) {
  const Cell cell;
  // 15 % brighter: every grey level moves, edges barely.
  EXPECT_EQ(detect(cell, vision::BackgroundMethod::ScharrDiff, 1.15), (std::vector<std::size_t>{1, 1, 1}));
  const auto plain = detect(cell, vision::BackgroundMethod::Diff, 1.15);
  EXPECT_NE(plain, (std::vector<std::size_t>{1, 1, 1})) << "the whole table changed for a plain difference";
}
