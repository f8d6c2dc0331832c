// SPDX-License-Identifier: Apache-2.0
// Vision on the lit cell, where the flat-coloured one hid the hard cases: a sphere lit low
// from one side, with its own long shadow, on a grey floor without a table, found by every
// pair of the rig's cameras and by all three within 1.5 cm; fusion chooses its cameras by consistency (a view
// whose centroid is off is left out, and the report says why; a partial view does not steer
// the centre); blobs next to the arm or at the border are marked partial; the arm's moving
// shadow makes no phantom obstacle; and a grid of lights, tables, colours and sizes keeps its
// detection rate (the numbers are in the README).
#include <gtest/gtest.h>

#include <cstdlib>

#include <opencv2/imgproc.hpp>

#include "model/RobotLoader.hpp"
#include "vision/CameraFile.hpp"
#include "vision/Fusion.hpp"
#include "vision/ScenePipeline.hpp"
#include "vision/SyntheticScene.hpp"

using namespace wb;

namespace {
struct Cell {
  model::RobotModel m = model::loadRobot("rv2f");
  std::vector<vision::Camera> rig = vision::defaultRig();
};

vision::SceneOptions lit(const Eigen::Vector3d& light, bool table = true) {
  vision::SceneOptions o;
  o.lighting.enabled = true;
  o.lighting.toLight = light;
  o.noise = 2;
  o.blur = 0.6;
  o.table = table;
  return o;
}

/// Learn the empty cell, place the spheres, and return each camera's blobs.
std::vector<vision::CameraBlobs> look(const Cell& cell, vision::SyntheticScene& scene,
                                      const std::vector<vision::SceneSphere>& spheres,
                                      const std::vector<std::size_t>& cameras) {
  const auto& o = scene.options();
  std::vector<vision::CameraBlobs> views;
  for (std::size_t c : cameras) {
    vision::ScenePipeline pipe;
    scene.spheres().clear();
    pipe.setBackground(scene.render(cell.rig[c]), scene.armMask(cell.rig[c]));
    pipe.setWorkspace(vision::workspaceRegion(cell.rig[c], o.tableCentre, o.tableHalfX, o.tableHalfY, 0.5));
    scene.spheres() = spheres;
    views.push_back({&cell.rig[c], pipe.process(scene.render(cell.rig[c]), scene.armMask(cell.rig[c])), static_cast<int>(c)});
  }
  return views;
}

double nearest(const std::vector<vision::FusedObject>& objs, const Eigen::Vector3d& x) {
  double d = 1e9;
  for (const auto& f : objs) d = std::min(d, (f.centre - x).norm());
  return d;
}
}  // namespace

TEST(RobustVision, ASphereLitFromOneSideOnABareFloorByEveryPairAndAllThree) {
  Cell cell;
  vision::SyntheticScene scene(cell.m, lit(Eigen::Vector3d(-0.8, 0.2, 0.55), false), 4);
  const vision::SceneSphere red{Eigen::Vector3d(0.45, -0.25, 0.04), 0.04, cv::Scalar(40, 40, 200)};
  for (const std::vector<std::size_t>& cams :
       {std::vector<std::size_t>{0, 1}, {0, 2}, {1, 2}, {0, 1, 2}}) {
    vision::Fusion fusion;
    const auto& objs = fusion.update(look(cell, scene, {red}, cams), 0.0);
    ASSERT_EQ(objs.size(), 1u) << cams.size() << " cameras from " << cams[0];
    // Measured: 2.8 mm (cameras 0 and 1), 3.7 (0, 2), 2.8 (1, 2), 2.6 with all three. Before
    // the shadow took in its penumbra, the ring left round the long shadow pulled the view
    // from above 5 px along it: 11-23 mm.
    EXPECT_LT(nearest(objs, red.centre), 0.015) << "cameras " << cams[0] << "," << cams[1];
    EXPECT_NEAR(objs[0].radius, red.radius, 0.3 * red.radius);
    RecordProperty("error_mm_" + std::to_string(cams[0]) + std::to_string(cams[1]) + std::to_string(cams.size()), std::to_string(nearest(objs, red.centre) * 1e3));
  }
}

TEST(RobustVision, FusionLeavesOutTheInconsistentViewAndSaysWhy) {
  Cell cell;
  const Eigen::Vector3d X(0.5, 0.1, 0.05);
  std::vector<vision::CameraBlobs> views;
  for (std::size_t c = 0; c < 3; ++c) {
    vision::Blob b;
    ASSERT_TRUE(cell.rig[c].project(X, b.centroid));
    b.radius = cell.rig[c].K(0, 0) * 0.04 / (cell.rig[c].R * X + cell.rig[c].t).z();
    b.meanBgr = cv::Vec3d(40, 40, 200);
    if (c == 1) b.centroid += Eigen::Vector2d(9, -6);  // half the object seen: its centroid is off
    views.push_back({&cell.rig[c], {b}, static_cast<int>(c)});
  }
  vision::Fusion fusion;
  const auto objs = fusion.update(views, 0.0);
  ASSERT_EQ(objs.size(), 1u);
  EXPECT_LT((objs[0].centre - X).norm(), 1e-6) << "from the two consistent views";
  EXPECT_EQ(objs[0].views, (std::vector<int>{0, 2}));
  ASSERT_EQ(objs[0].leftOut.size(), 1u);
  EXPECT_EQ(objs[0].leftOut[0].camera, 1);
  EXPECT_FALSE(objs[0].leftOut[0].why.empty());
  // Marked partial, the same view is kept for its extent but not for the centre.
  views[1].blobs[0].partial = true;
  vision::Fusion again;
  const auto kept = again.update(views, 0.0);
  ASSERT_EQ(kept.size(), 1u);
  EXPECT_LT((kept[0].centre - X).norm(), 1e-6) << "a partial view does not steer the centre";
  // The ray gate grows with the blob: the off view is 12 mm from the point; a 2 cm gate
  // alone would still take it, the reprojection bound leaves it out.
  EXPECT_GE(kept[0].cameras, 2);
}

TEST(RobustVision, BlobsNextToTheArmOrAtTheBorderArePartial) {
  Cell cell;
  vision::SyntheticScene scene(cell.m, lit(Eigen::Vector3d(-0.6, 0.3, 0.75)), 2);
  // A sphere right beside the arm's base, as the camera above sees it, and one far from it.
  const auto views = look(cell, scene,
                          {{Eigen::Vector3d(0.12, 0.09, 0.04), 0.04, cv::Scalar(40, 40, 200)},
                           {Eigen::Vector3d(0.6, -0.3, 0.04), 0.04, cv::Scalar(200, 60, 40)}},
                          {0});
  int partial = 0, whole = 0;
  for (const auto& b : views[0].blobs) (b.partial ? partial : whole) += 1;
  EXPECT_GE(partial, 1) << "the one by the arm";
  EXPECT_GE(whole, 1) << "the one in the open";
}

TEST(RobustVision, TheArmsMovingShadowIsNoObstacle) {
  Cell cell;
  vision::SyntheticScene scene(cell.m, lit(Eigen::Vector3d(-0.7, 0.4, 0.6)), 6);
  const auto& o = scene.options();
  std::vector<vision::ScenePipeline> pipes(cell.rig.size());
  for (std::size_t c = 0; c < cell.rig.size(); ++c) {
    pipes[c].setBackground(scene.render(cell.rig[c]), scene.armMask(cell.rig[c]));
    pipes[c].setWorkspace(vision::workspaceRegion(cell.rig[c], o.tableCentre, o.tableHalfX, o.tableHalfY, 0.5));
  }
  Eigen::VectorXd q = cell.m.readyPose();
  q[0] += 0.6;  // the arm turns: its shadow sweeps the table
  q[1] += 0.3;
  scene.setPose(q);
  std::vector<vision::CameraBlobs> views;
  for (std::size_t c = 0; c < cell.rig.size(); ++c)
    views.push_back({&cell.rig[c], pipes[c].process(scene.render(cell.rig[c]), scene.armMask(cell.rig[c])), static_cast<int>(c)});
  vision::Fusion fusion;
  EXPECT_TRUE(fusion.update(views, 0.0).empty()) << "no phantom from a shadow";
}

// Every fourth case of the grid (WB_FULL_GRID=1: all 576, 40 s here). Left out of the ASan leg.
TEST(VisionGrid, LightsTablesColoursAndSizesKeepTheirRate) {
  const int every = std::getenv("WB_FULL_GRID") ? 1 : 4;
  int index = 0;
  Cell cell;
  const std::vector<cv::Scalar> tables = {cv::Scalar(70, 150, 60), cv::Scalar(128, 128, 128), cv::Scalar(235, 235, 235)};
  const std::vector<cv::Scalar> colours = {cv::Scalar(40, 40, 200), cv::Scalar(200, 60, 40), cv::Scalar(25, 25, 25),
                                           cv::Scalar(240, 240, 240)};
  const std::vector<Eigen::Vector3d> lights = {{-0.6, 0.3, 0.75}, {0.5, 0.5, 0.7}, {0.0, -0.7, 0.7}};
  const std::vector<Eigen::Vector2d> places = {{0.45, -0.25}, {0.55, 0.25}, {0.3, 0.3}, {0.62, -0.05}};
  int cases = 0, found = 0, phantoms = 0;
  for (int t = 0; t <= static_cast<int>(tables.size()); ++t)  // the last: no table
    for (const auto& colour : colours)
      for (const auto& light : lights)
        for (double r : {0.02, 0.04, 0.08}) {
          vision::SceneOptions o = lit(light, t < static_cast<int>(tables.size()));
          if (o.table) o.tableColour = tables[static_cast<std::size_t>(t)];
          for (const auto& p : places) {
            if (index++ % every != 0) continue;
            vision::SyntheticScene scene(cell.m, o, 3);
            const Eigen::Vector3d X(p.x(), p.y(), r);
            vision::Fusion fusion;
            const auto& objs = fusion.update(look(cell, scene, {{X, r, colour}}, {0, 1, 2}), 0.0);
            ++cases;
            found += nearest(objs, X) < 0.015 + 0.5 * std::max(0.0, r - 0.04) ? 1 : 0;
            phantoms += std::max(0, static_cast<int>(objs.size()) - 1);
          }
        }
  RecordProperty("found", found);
  RecordProperty("cases", cases);
  // Measured 507 of 576 with the shadow test and fusion by consistency (461 before them);
  // and 133 of the 144 the suite runs.
  EXPECT_GE(found, every == 1 ? 500 : 130) << found << " of " << cases;
  EXPECT_EQ(phantoms, 0);
}
