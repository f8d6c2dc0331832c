// The scene pipeline on the synthetic cell seen by the default rig: the table is found, the
// arm is masked out, each sphere on the table becomes one blob at its projected centre, and
// the three cameras fuse the blobs into the spheres (an unseen one held, stale, then dropped).
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <thread>

#include "model/RobotLoader.hpp"
#include "vision/CameraFile.hpp"
#include "vision/Frame.hpp"
#include "vision/Fusion.hpp"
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

namespace {
/// Render every camera, run each one's pipeline, return the blobs.
std::vector<vision::CameraBlobs> look(vision::SyntheticScene& scene, const std::vector<vision::Camera>& rig,
                                      std::vector<vision::ScenePipeline>& pipes) {
  std::vector<vision::CameraBlobs> views;
  for (std::size_t c = 0; c < rig.size(); ++c)
    views.push_back({&rig[c], pipes[c].process(scene.render(rig[c]), scene.armMask(rig[c]))});
  return views;
}
}  // namespace

TEST(Fusion, ThreeCamerasPlaceEachSphereAndAHiddenOneGoesStaleThenAway) {
  Cell cell;
  vision::SyntheticScene scene(cell.m);
  scene.options().noise = 2;
  const auto& o = scene.options();
  std::vector<vision::ScenePipeline> pipes(cell.rig.size());
  for (std::size_t c = 0; c < cell.rig.size(); ++c) {
    pipes[c].setBackground(scene.render(cell.rig[c]), scene.armMask(cell.rig[c]));
    pipes[c].setWorkspace(vision::workspaceRegion(cell.rig[c], o.tableCentre, o.tableHalfX, o.tableHalfY, 0.5));
  }
  scene.spheres().push_back({Eigen::Vector3d(0.35, -0.3, 0.04), 0.04});
  scene.spheres().push_back({Eigen::Vector3d(0.6, 0.3, 0.05), 0.05, cv::Scalar(40, 200, 220)});
  vision::Fusion fusion;
  const auto& objs = fusion.update(look(scene, cell.rig, pipes), 0.0);
  ASSERT_EQ(objs.size(), 2u);
  for (const auto& s : scene.spheres()) {
    const vision::FusedObject* best = nullptr;
    for (const auto& f : objs)
      if (!best || (f.centre - s.centre).norm() < (best->centre - s.centre).norm()) best = &f;
    EXPECT_LT((best->centre - s.centre).norm(), 0.01) << "within 1 cm of the sphere's centre";
    EXPECT_LT((best->dlt - s.centre).norm(), 0.01);
    EXPECT_NEAR(best->radius, s.radius, 0.25 * s.radius) << "radius from the blobs' extents";
    EXPECT_EQ(best->cameras, 3);
    EXPECT_FALSE(best->stale);
  }
  // The yellow sphere leaves two views (a wall of the cell's colour in front of it would do;
  // here it is simply removed from the scene): kept, stale, until the hold time has passed.
  const Eigen::Vector3d gone = scene.spheres()[1].centre;
  scene.spheres().pop_back();
  const auto& held = fusion.update(look(scene, cell.rig, pipes), 0.3);
  ASSERT_EQ(held.size(), 2u);
  int stale = 0;
  for (const auto& f : held)
    if (f.stale) {
      ++stale;
      EXPECT_LT((f.centre - gone).norm(), 0.01) << "at its last fused position";
      EXPECT_EQ(f.confidence, 0);
    }
  EXPECT_EQ(stale, 1);
  EXPECT_EQ(fusion.update(look(scene, cell.rig, pipes), 0.9).size(), 1u) << "dropped after 0.5 s unseen";
}

TEST(FrameMailbox, KeepsTheFreshestFrameAndCountsTheDropped) {
  vision::FrameMailbox box;
  constexpr int kFrames = 2000;
  std::thread writer([&] {
    for (int i = 1; i <= kFrames; ++i) box.publish({cv::Mat(2, 2, CV_8UC3, cv::Scalar(i % 256)), static_cast<std::uint64_t>(i), i * 1e-3});
  });
  std::uint64_t last = 0, taken = 0;
  vision::Frame f;
  while (last < kFrames) {
    if (box.waitTake(f, std::chrono::milliseconds(500))) {
      EXPECT_GT(f.seq, last) << "never an older frame than the one before";
      last = f.seq;
      ++taken;
    } else {
      break;
    }
  }
  writer.join();
  EXPECT_EQ(last, static_cast<std::uint64_t>(kFrames)) << "the last frame is always there to take";
  EXPECT_EQ(box.published(), static_cast<std::uint64_t>(kFrames));
  EXPECT_EQ(taken + box.dropped(), box.published()) << "every frame was either taken or counted as dropped";
  EXPECT_FALSE(box.take(f)) << "nothing fresh after the last take";
}
