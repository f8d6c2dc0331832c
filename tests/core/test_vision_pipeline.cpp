// The scene pipeline on the synthetic cell seen by the default rig: the table is found, the
// arm is masked out, and each sphere on the table becomes one blob at its projected centre.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "model/RobotLoader.hpp"
#include "vision/CameraFile.hpp"
#include "vision/ScenePipeline.hpp"
#include "vision/SyntheticScene.hpp"

using namespace wb;

namespace {
struct Cell {
  model::RobotModel m = model::loadRobot("rv2f");
  std::vector<vision::Camera> rig = vision::defaultRig();
};
}  // namespace

TEST(SyntheticScene, DrawsTheTableTheArmAndTheObjects) {
  Cell cell;
  vision::SyntheticScene scene(cell.m);
  const cv::Mat empty = scene.render(cell.rig[0]);
  ASSERT_EQ(empty.cols, 320);
  ASSERT_EQ(empty.rows, 240);
  scene.spheres().push_back({Eigen::Vector3d(0.45, 0.2, 0.04), 0.04});
  const cv::Mat with = scene.render(cell.rig[0]);
  Eigen::Vector2d px;
  ASSERT_TRUE(cell.rig[0].project(scene.spheres()[0].centre, px));
  const cv::Vec3b at = with.at<cv::Vec3b>(cvRound(px.y()), cvRound(px.x()));
  EXPECT_EQ(at, cv::Vec3b(200, 60, 40)) << "the sphere's colour at its projected centre";
  EXPECT_NE(empty.at<cv::Vec3b>(cvRound(px.y()), cvRound(px.x())), at);
  const cv::Mat mask = scene.armMask(cell.rig[0]);
  EXPECT_GT(cv::countNonZero(mask), 200) << "the arm covers part of the view from above";
  vision::SyntheticScene a(cell.m, {}, 7), b(cell.m, {}, 7);
  a.options().noise = b.options().noise = 5;
  EXPECT_EQ(cv::norm(a.render(cell.rig[1]), b.render(cell.rig[1]), cv::NORM_INF), 0) << "seeded noise";
}

TEST(ScenePipeline, FindsEachSphereOnTheTableAndIgnoresTheArm) {
  Cell cell;
  vision::SyntheticScene scene(cell.m);
  scene.options().noise = 2;
  std::vector<vision::ScenePipeline> pipes(cell.rig.size());
  const auto& o = scene.options();
  for (std::size_t c = 0; c < cell.rig.size(); ++c) {
    pipes[c].setBackground(scene.render(cell.rig[c]), scene.armMask(cell.rig[c]));
    pipes[c].setWorkspace(vision::workspaceRegion(cell.rig[c], o.tableCentre, o.tableHalfX, o.tableHalfY, 0.5));
  }
  // The arm moves, two objects appear.
  Eigen::VectorXd q = cell.m.readyPose();
  q[0] += 0.4;
  scene.setPose(q);
  scene.spheres().push_back({Eigen::Vector3d(0.35, -0.3, 0.04), 0.04});
  scene.spheres().push_back({Eigen::Vector3d(0.6, 0.3, 0.05), 0.05, cv::Scalar(40, 200, 220)});  // clear of the arm in every view
  const char* dir = std::getenv("WB_SCREENSHOT_DIR");
  for (std::size_t c = 0; c < cell.rig.size(); ++c) {
    const auto& cam = cell.rig[c];
    const cv::Mat img = scene.render(cam);
    const auto blobs = pipes[c].process(img, scene.armMask(cam));
    EXPECT_GE(pipes[c].tableLines().size(), 3u) << cam.name << ": the table's outline";
    if (dir) cv::imwrite(std::string(dir) + "/synthetic-" + cam.name + ".png", img);
    ASSERT_EQ(blobs.size(), 2u) << cam.name << ": one blob per sphere, none on the arm";
    for (const auto& s : scene.spheres()) {
      Eigen::Vector2d px;
      ASSERT_TRUE(cam.project(s.centre, px));
      double best = 1e9;
      for (const auto& b : blobs) best = std::min(best, (b.centroid - px).norm());
      EXPECT_LT(best, 1.5) << cam.name << ": blob centroid on the sphere's projected centre";
    }
    EXPECT_GT(pipes[c].times().total(), 0);
  }
}
