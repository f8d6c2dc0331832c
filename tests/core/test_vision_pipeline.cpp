// SPDX-License-Identifier: Apache-2.0
// The scene pipeline on the synthetic cell seen by the default rig: the table is found, the
// arm is masked out, each sphere on the table becomes one blob at its projected centre, and
// the three cameras fuse the blobs into the spheres (an unseen one held, stale, then dropped);
// spheres the cameras fuse reach the engine's NMPC on line and are avoided.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <thread>

#include "engine/Engine.hpp"
#include "link/SimulatedLink.hpp"
#include "kinematics/ForwardKinematics.hpp"
#include "model/RobotLoader.hpp"
#include "nmpc/NmpcMotion.hpp"
#include "nmpc/ObstacleExperiment.hpp"
#include "trajectory/Knots.hpp"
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
    for (int i = 1; i <= kFrames; ++i)
      box.publish({cv::Mat(2, 2, CV_8UC3, cv::Scalar(i % 256)), static_cast<std::uint64_t>(i), i * 1e-3});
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

TEST(VisionToNmpc, SpheresTheCamerasSeeAreAvoidedOnLine) {
  auto m = std::make_shared<const model::RobotModel>(model::loadRobot("rv2f"));
  const Eigen::VectorXd start = m->readyPose();
  // One sphere of 3 cm on the tool's path, halfway through the move.
  Eigen::VectorXd mid = start;
  mid[0] += 0.8;
  mid[1] += (M_PI / 15) * (0.8 / (M_PI / 2));
  const std::vector<nmpc::Sphere> truth{{kinematics::toolPose(*m, mid).p, 0.03}};
  // The cameras see the cell, then the two spheres in it, while the arm is turned away.
  const auto rig = vision::defaultRig();
  vision::SyntheticScene scene(*m);
  Eigen::VectorXd away = start;
  away[0] -= 1.2;
  scene.setPose(away);
  scene.options().noise = 2;
  const auto& so = scene.options();
  std::vector<vision::ScenePipeline> pipes(rig.size());
  for (std::size_t c = 0; c < rig.size(); ++c) {
    pipes[c].setBackground(scene.render(rig[c]), scene.armMask(rig[c]));
    pipes[c].setWorkspace(vision::workspaceRegion(rig[c], so.tableCentre, so.tableHalfX, so.tableHalfY, 0.5));
  }
  for (const auto& s : truth) scene.spheres().push_back({s.centre, s.radius});
  vision::Fusion fusion;
  const world::ObstacleSet seen = vision::toObstacleSet(fusion.update(look(scene, rig, pipes), 0.0), 0.0);
  ASSERT_EQ(seen.count, 1) << "the sphere fused";
  EXPECT_LT((Eigen::Vector3d(seen.spheres[0][0], seen.spheres[0][1], seen.spheres[0][2]) - truth[0].centre).norm(), 0.01);

  // The thesis's move, joint 1 by pi/2 and joint 2 by pi/15 in 1.5 s, NMPC (LM) on the engine.
  Eigen::VectorXd goal = start;
  goal[0] += M_PI / 2;
  goal[1] += M_PI / 15;
  trajectory::Knots k;
  k.t = {0.0, 1.5};
  k.q = {start, goal};
  k.qd = k.qdd = {Eigen::VectorXd::Zero(6), Eigen::VectorXd::Zero(6)};
  std::shared_ptr<const trajectory::JointTrajectory> ref = trajectory::approximate(trajectory::Method::Ptp5, k);
  auto leastClearance = [&](bool cameras) {
    engine::EngineConfig cfg;
    cfg.virtualTime = true;
    cfg.followingError = 1.0;
    engine::Engine e(m, std::make_unique<link::SimulatedLink>(*m, 3.5e-3, start), cfg);
    std::string err;
    EXPECT_TRUE(e.open(err)) << err;
    nmpc::NmpcMotionOptions o;
    o.nmpc.solver = nmpc::Solver::LevenbergMarquardt;
    o.budgetShare = 0;
    if (cameras) {
      o.feed = std::make_shared<world::ObstacleFeed>();
      o.feed->publish(seen);  // the fusion thread's latest set
    }
    auto c = std::make_shared<nmpc::NmpcMotion>(m, ref, std::vector<nmpc::JointBox>{}, std::vector<nmpc::Sphere>{}, o);
    e.post(engine::EngineCommand::run(c));
    nmpc::ArmSegments arm(*m);
    double least = 1e9;
    for (int cycle = 0; cycle < 1000 && e.summary().motionsFinished == 0; ++cycle) {
      e.runCycles(1);
      engine::CycleSample s;
      while (e.samples().tryPop(s)) {
        arm.update(Eigen::Map<const Eigen::VectorXd>(s.q.data(), 6));
        for (const auto& t : truth) least = std::min(least, arm.clearance(t));
      }
    }
    EXPECT_EQ(e.summary().stop, engine::StopReason::None);
    if (cameras) {
      EXPECT_EQ(c->nmpc().cost().sphereCount(), 1) << "the cameras' sphere in the cost";
    }
    return least;
  };
  EXPECT_LT(leastClearance(false), 0) << "blind, the arm runs through the sphere";
  EXPECT_GT(leastClearance(true), 0) << "with the cameras' sphere it goes round it";
}
