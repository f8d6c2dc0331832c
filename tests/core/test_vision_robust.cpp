// SPDX-License-Identifier: Apache-2.0
// Vision on the lit cell, where the flat-coloured one hid the hard cases: a sphere lit low
// from one side, with its own long shadow, on a grey floor without a table, found by every
// pair of the rig's cameras and by all three within 1.5 cm; a white ball's dark side on a grey
// floor is part of its blob (the colour cue), a white ball lit from behind a side camera is
// the circle through its lit rim there, an exposure change is no object, one ball's lit
// and dark sides pair up by chromaticity; a crowded table of one colour is separated by the
// other views, and a grained table changes little; fusion chooses its cameras by consistency
// (a view whose centroid is off is left out, and the report says why; a partial view does not
// steer the centre); blobs next to the arm or at the border are marked partial; the arm's
// moving shadow makes no phantom obstacle; and a grid of lights, tables, colours and sizes
// keeps its detection rate (the numbers are in the README).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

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
                                      const std::vector<std::size_t>& cameras, const vision::PipelineOptions& po = {}) {
  const auto& o = scene.options();
  std::vector<vision::CameraBlobs> views;
  for (std::size_t c : cameras) {
    vision::ScenePipeline pipe(po);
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
    // Measured: 3.3 mm (cameras 0 and 1), 2.7 (0, 2), 3.0 (1, 2), 2.4 with all three. Before
    // the shadow took in its penumbra, the ring left round the long shadow pulled the view
    // from above 5 px along it: 11-23 mm.
    EXPECT_LT(nearest(objs, red.centre), 0.015) << "cameras " << cams[0] << "," << cams[1];
    EXPECT_NEAR(objs[0].radius, red.radius, 0.3 * red.radius);
    RecordProperty("error_mm_" + std::to_string(cams[0]) + std::to_string(cams[1]) + std::to_string(cams.size()), std::to_string(nearest(objs, red.centre) * 1e3));
  }
}

TEST(RobustVision, AWhiteBallsDarkSideOnAGreyFloorIsPartOfItsBlob) {
  // Lit from behind as camera 1 sees it: its dark side is barely darker than the floor, with
  // no strong outline for the edges; the colour and brightness cue finds it.
  Cell cell;
  vision::SyntheticScene scene(cell.m, lit(Eigen::Vector3d(0.5, 0.5, 0.7), false), 3);
  const Eigen::Vector3d X(0.45, -0.25, 0.04);
  const auto& cam = cell.rig[1];
  Eigen::Vector2d truth;
  ASSERT_TRUE(cam.project(X, truth));
  const double expected = cam.K(0, 0) * 0.04 / (cam.R * X + cam.t).z();
  auto blobs = [&](bool cue) {
    vision::PipelineOptions po;
    po.colourCue = cue;
    vision::ScenePipeline pipe(po);
    scene.spheres().clear();
    pipe.setBackground(scene.render(cam), scene.armMask(cam));
    const auto& o = scene.options();
    pipe.setWorkspace(vision::workspaceRegion(cam, o.tableCentre, o.tableHalfX, o.tableHalfY, 0.5));
    scene.spheres().push_back({X, 0.04, cv::Scalar(240, 240, 240)});
    return pipe.process(scene.render(cam), scene.armMask(cam));
  };
  const auto with = blobs(true);
  ASSERT_EQ(with.size(), 1u);
  EXPECT_LT((with[0].centroid - truth).norm(), 2.0);
  EXPECT_NEAR(with[0].radius, expected, 0.3 * expected) << "the blob's extent against the sphere's at that depth";
  const auto without = blobs(false);  // edges alone: the lit rim and the shadow's outline
  double off = 0;
  for (const auto& b : without) off = std::max(off, (b.centroid - truth).norm());
  EXPECT_TRUE(without.size() != 1 || off > 4.0) << without.size() << " blobs, " << off << " px off";
}

TEST(RobustVision, AWhiteBallLitFromBehindTheSideCamerasIsTheCircleThroughItsRim) {
  // Camera 1 sees the ball's unlit face, which darkens the floor by about the cast shadow's
  // share and is taken for shadow: only the lit rim is left, whose centroid lies 7 px high.
  // The face joins the rim in one blob, and the circle through the rim's outline is the ball.
  Cell cell;
  vision::SceneOptions o = lit(Eigen::Vector3d(0.5, 0.5, 0.7));
  o.tableColour = cv::Scalar(128, 128, 128);
  vision::SyntheticScene scene(cell.m, o, 3);
  const vision::SceneSphere white{Eigen::Vector3d(0.30, 0.30, 0.04), 0.04, cv::Scalar(240, 240, 240)};
  const auto behind = look(cell, scene, {white}, {1});
  ASSERT_FALSE(behind[0].blobs.empty());
  Eigen::Vector2d truth;
  ASSERT_TRUE(cell.rig[1].project(white.centre, truth));
  const auto& rim = behind[0].blobs[0];
  EXPECT_TRUE(rim.outlineCircle);
  RecordProperty("circle_px", std::to_string((rim.centroid - truth).norm()));
  EXPECT_LT((rim.centroid - truth).norm(), 3.5) << rim.centroid.transpose() << " against " << truth.transpose();
  for (const std::vector<std::size_t>& cams : {std::vector<std::size_t>{0, 1}, {0, 2}, {1, 2}, {0, 1, 2}}) {
    vision::Fusion fusion;
    const auto& objs = fusion.update(look(cell, scene, {white}, cams), 0.0);
    EXPECT_LT(nearest(objs, white.centre), 0.015) << cams.size() << " cameras from " << cams[0] << "," << cams[1];
    RecordProperty("error_mm_" + std::to_string(cams[0]) + std::to_string(cams[1]) + std::to_string(cams.size()),
                   std::to_string(nearest(objs, white.centre) * 1e3));
  }
  // Without the outline circle (and the face joining the rim) the rim's centroid is used.
  vision::PipelineOptions off;
  off.outlineCircle = false;
  off.ownShade = false;
  const auto rimOnly = look(cell, scene, {white}, {1}, off);
  ASSERT_FALSE(rimOnly[0].blobs.empty());
  RecordProperty("rim_centroid_px", std::to_string((rimOnly[0].blobs[0].centroid - truth).norm()));
  EXPECT_GT((rimOnly[0].blobs[0].centroid - truth).norm(), 5.0) << rimOnly[0].blobs[0].centroid.transpose();
  vision::Fusion fusion;
  const double without = nearest(fusion.update(look(cell, scene, {white}, {0, 1, 2}, off), 0.0), white.centre);
  RecordProperty("without_mm", std::to_string(without * 1e3));
  EXPECT_GT(without, 0.015);
}

TEST(RobustVision, AnExposureChangeIsNoObjectForTheColourCue) {
  Cell cell;
  vision::SyntheticScene scene(cell.m, lit(Eigen::Vector3d(-0.6, 0.3, 0.75)), 5);
  const auto& o = scene.options();
  for (const auto& cam : cell.rig) {
    vision::ScenePipeline pipe;
    scene.options().gain = 1.0;
    pipe.setBackground(scene.render(cam), scene.armMask(cam));
    pipe.setWorkspace(vision::workspaceRegion(cam, o.tableCentre, o.tableHalfX, o.tableHalfY, 0.5));
    scene.options().gain = 1.15;  // every grey level 15 % up: the cue compares after the exposure
    EXPECT_TRUE(pipe.process(scene.render(cam), scene.armMask(cam)).empty()) << cam.name;
  }
}

TEST(RobustVision, OneBallsLitAndDarkSidesAreOneColourForFusion) {
  // The views from the light's side and from behind see one red ball at different brightness;
  // fusion pairs them by chromaticity. A blue one and a black one are other objects.
  Cell cell;
  const Eigen::Vector3d X(0.5, 0.1, 0.05);
  auto viewsOf = [&](const cv::Vec3d& first, const cv::Vec3d& second) {
    std::vector<vision::CameraBlobs> views;
    for (std::size_t c = 0; c < 2; ++c) {
      vision::Blob b;
      EXPECT_TRUE(cell.rig[c].project(X, b.centroid));
      b.radius = cell.rig[c].K(0, 0) * 0.04 / (cell.rig[c].R * X + cell.rig[c].t).z();
      b.meanBgr = c == 0 ? first : second;
      views.push_back({&cell.rig[c], {b}, static_cast<int>(c)});
    }
    return vision::Fusion().update(views, 0.0).size();
  };
  EXPECT_EQ(viewsOf({66, 66, 153}, {40, 40, 90}), 1u) << "lit and dark red";
  EXPECT_EQ(viewsOf({66, 66, 153}, {150, 60, 40}), 0u) << "red and blue";
  EXPECT_EQ(viewsOf({240, 240, 240}, {25, 25, 25}), 0u) << "white and black";
  EXPECT_EQ(viewsOf({240, 240, 240}, {110, 110, 110}), 1u) << "a white ball's lit and shaded sides";
}

TEST(RobustVision, ACrowdedTableOfOneColourIsSeparatedByTheOtherViews) {
  // Eight 3 cm balls, all blue: the low side cameras see several of them merged into one
  // blob. Balls touching in a view are split into their circles there; an object whose whole
  // blob only the camera above has is found from the merged blobs' silhouettes, which hold it
  // too.
  Cell cell;
  vision::SyntheticScene scene(cell.m, vision::litCell(), 11);
  const double places[8][2] = {{0.45, -0.25}, {0.55, 0.25}, {0.3, 0.3},  {0.35, -0.1},
                               {0.62, 0.02},  {0.25, -0.32}, {0.7, -0.25}, {0.45, 0.1}};
  std::vector<vision::SceneSphere> balls;
  for (const auto& p : places) balls.push_back({Eigen::Vector3d(p[0], p[1], 0.03), 0.03, cv::Scalar(200, 60, 40)});
  const auto views = look(cell, scene, balls, {0, 1, 2});
  int split = 0;
  for (const auto& v : views)
    for (const auto& b : v.blobs) split += b.split ? 1 : 0;
  vision::Fusion fusion;
  const auto& objs = fusion.update(views, 0.0);
  int found = 0, merged = 0;
  for (const auto& b : balls) found += nearest(objs, b.centre) < 0.01 ? 1 : 0;
  for (const auto& o : objs) merged += o.merged ? 1 : 0;
  // Measured: 8 of 8 within 1 cm, with 4 blobs split in the side views and 1 object found
  // through merged blobs (2 before the split); 5 without either, 7 while a merged blob still
  // steered a centroid.
  RecordProperty("found", found);
  RecordProperty("merged", merged);
  RecordProperty("split", split);
  EXPECT_EQ(found, 8);
  EXPECT_GE(split, 2) << "balls touching in a side view";
  EXPECT_LE(objs.size(), balls.size()) << "no phantom";
}

TEST(RobustVision, TwoTouchingBallsAreSeparated) {
  // Two 4 cm balls touching, side by side along a diagonal: every view holds them in one
  // changed region. The circles through its outline are the two balls.
  Cell cell;
  vision::SyntheticScene scene(cell.m, vision::litCell(), 3);
  const Eigen::Vector3d mid(0.35, -0.3, 0.04), d = 0.04 * Eigen::Vector3d(std::sqrt(0.5), std::sqrt(0.5), 0);
  for (const cv::Scalar& second : {cv::Scalar(40, 40, 200), cv::Scalar(200, 60, 40)}) {
    const std::vector<vision::SceneSphere> balls = {{mid - d, 0.04, cv::Scalar(40, 40, 200)}, {mid + d, 0.04, second}};
    const auto views = look(cell, scene, balls, {0, 1, 2});
    int split = 0;
    for (const auto& b : views[0].blobs) split += b.split ? 1 : 0;
    EXPECT_EQ(split, 2) << "the camera above";
    vision::Fusion fusion;
    const auto& objs = fusion.update(views, 0.0);
    EXPECT_EQ(objs.size(), 2u);
    const std::string what = second[0] > 100 ? "red_and_blue" : "both_red";
    for (std::size_t i = 0; i < balls.size(); ++i) {
      EXPECT_LT(nearest(objs, balls[i].centre), 0.015) << what;
      RecordProperty(what + "_error_mm_" + std::to_string(i), std::to_string(nearest(objs, balls[i].centre) * 1e3));
    }
    // Without the circles: one object between them, or none when their colours differ.
    vision::PipelineOptions off;
    off.outlineCircle = false;
    vision::Fusion merged;
    const auto& one = merged.update(look(cell, scene, balls, {0, 1, 2}, off), 0.0);
    int found = 0;
    for (const auto& b : balls) found += nearest(one, b.centre) < 0.015 ? 1 : 0;
    EXPECT_EQ(found, 0);
  }
}

TEST(RobustVision, ASmallBallsShadowOnTheGreenTableIsShadow) {
  // Two 4 cm balls' shadows on the green table: in shadow, the table's blue and red are a few
  // grey levels, so their shares stray by noise, and the candidates' shares spread over
  // +-0.02. They are shadow when the most common share is taken over that spread, and a
  // channel may stray by what noise explains.
  Cell cell;
  auto shadowPixels = [&](std::size_t c, double peak, double noise) {
    vision::SyntheticScene scene(cell.m, vision::litCell(), 3);  // the same frames each time
    const auto& o = scene.options();
    vision::PipelineOptions po;
    po.shadowPeak = peak;
    po.shadowNoise = noise;
    vision::ScenePipeline pipe(po);
    scene.spheres().clear();
    pipe.setBackground(scene.render(cell.rig[c]), scene.armMask(cell.rig[c]));
    pipe.setWorkspace(vision::workspaceRegion(cell.rig[c], o.tableCentre, o.tableHalfX, o.tableHalfY, 0.5));
    scene.spheres() = {{Eigen::Vector3d(0.5, -0.16, 0.04), 0.04, cv::Scalar(40, 40, 200)},
                       {Eigen::Vector3d(0.5, -0.24, 0.04), 0.04, cv::Scalar(40, 40, 200)}};
    pipe.process(scene.render(cell.rig[c]), scene.armMask(cell.rig[c]));
    return cv::countNonZero(pipe.shadowMask());
  };
  const vision::PipelineOptions def;
  for (std::size_t c = 0; c < 3; ++c) {
    const std::string n = std::to_string(c);
    RecordProperty("camera" + n + "_shadow_px", shadowPixels(c, def.shadowPeak, def.shadowNoise));
    RecordProperty("camera" + n + "_without_the_spread", shadowPixels(c, 0.0, def.shadowNoise));
    RecordProperty("camera" + n + "_without_the_noise", shadowPixels(c, def.shadowPeak, 0.0));
  }
  // The camera above (measured: 102 px; 0 without either). The side cameras see little of
  // these shadows, behind the balls.
  EXPECT_GE(shadowPixels(0, def.shadowPeak, def.shadowNoise), 50);
  EXPECT_EQ(shadowPixels(0, 0.0, def.shadowNoise), 0);
  EXPECT_EQ(shadowPixels(0, def.shadowPeak, 0.0), 0);
}

TEST(RobustVision, ABallHiddenBehindAnotherInOneViewIsFoundByTheOtherTwo) {
  // Two red 4 cm balls touching along x: the camera behind sees one hiding the other, so its
  // one blob belongs with the near ball, and the far one's best group (all three cameras,
  // that blob too) is taken already. The far ball's own pairing above + right must stand.
  Cell cell;
  vision::SyntheticScene scene(cell.m, vision::litCell(), 3);
  const Eigen::Vector3d mid(0.5, -0.2, 0.04), d(0.04, 0, 0);
  const std::vector<vision::SceneSphere> balls = {{mid - d, 0.04, cv::Scalar(40, 40, 200)}, {mid + d, 0.04, cv::Scalar(40, 40, 200)}};
  const auto views = look(cell, scene, balls, {0, 1, 2});
  ASSERT_EQ(views[1].blobs.size(), 1u) << "the camera behind sees one ball";
  vision::Fusion fusion;
  const auto& objs = fusion.update(views, 0.0);
  EXPECT_EQ(objs.size(), 2u);
  for (std::size_t i = 0; i < balls.size(); ++i) {
    EXPECT_LT(nearest(objs, balls[i].centre), 0.015) << "ball " << i;
    RecordProperty("error_mm_" + std::to_string(i), std::to_string(nearest(objs, balls[i].centre) * 1e3));
  }
  // Without the pairs' own groups, the far ball is not found.
  vision::FusionOptions best;
  best.apart = 0;
  vision::Fusion only(best);
  const auto& one = only.update(views, 0.0);
  int found = 0;
  for (const auto& b : balls) found += nearest(one, b.centre) < 0.015 ? 1 : 0;
  EXPECT_EQ(found, 1);
}

TEST(RobustVision, TouchingBallsOfTwoColoursKeepTheirOwnColours) {
  // A red ball in front of a blue one in the right camera's view: the blue ball's circle
  // overlaps the red one's, and its colour is taken where no other circle covers it. A mean
  // over its whole circle is half red, and the colour gate then turns its pairings away.
  Cell cell;
  vision::SyntheticScene scene(cell.m, vision::litCell(), 3);
  const Eigen::Vector3d mid(0.5, -0.2, 0.04), d = 0.04 * Eigen::Vector3d(std::sqrt(0.5), std::sqrt(0.5), 0);
  const std::vector<vision::SceneSphere> balls = {{mid - d, 0.04, cv::Scalar(40, 40, 200)}, {mid + d, 0.04, cv::Scalar(200, 60, 40)}};
  const auto views = look(cell, scene, balls, {0, 1, 2});
  ASSERT_EQ(views[2].blobs.size(), 2u);
  int blue = 0;
  for (const auto& b : views[2].blobs) {
    ASSERT_TRUE(b.split);
    const double sum = b.meanBgr[0] + b.meanBgr[1] + b.meanBgr[2];
    if (b.meanBgr[0] > b.meanBgr[2]) {  // measured: B 0.55, R 0.18 of the sum (0.45 and 0.32 over the whole circle)
      ++blue;
      EXPECT_GT(b.meanBgr[0] / sum, 0.5);
      EXPECT_LT(b.meanBgr[2] / sum, 0.25);
    }
  }
  EXPECT_EQ(blue, 1);
  // So the pair behind + right finds both (it found only the red one).
  vision::Fusion fusion;
  const auto& objs = fusion.update({views[1], views[2]}, 0.0);
  for (std::size_t i = 0; i < balls.size(); ++i) {
    EXPECT_LT(nearest(objs, balls[i].centre), 0.015) << "ball " << i;
    RecordProperty("error_mm_" + std::to_string(i), std::to_string(nearest(objs, balls[i].centre) * 1e3));
  }
}

TEST(RobustVision, TouchingBallsOverPlacesDirectionsAndColours) {
  // Two 4 cm balls touching: 4 places x 4 directions x one colour (red) or two (red, blue).
  // Both found within 1.5 cm, by the three cameras and by each pair; and what the pairs' own
  // groups add.
  Cell cell;
  const double places[4][2] = {{0.5, -0.2}, {0.35, -0.3}, {0.6, 0.2}, {0.45, 0.1}};
  const std::vector<std::vector<int>> subsets = {{0, 1, 2}, {0, 1}, {0, 2}, {1, 2}};
  vision::FusionOptions noOwn;
  noOwn.apart = 0;
  const vision::FusionOptions all[2] = {vision::FusionOptions{}, noOwn};
  int both[2][4] = {};
  for (const auto& p : places)
    for (double deg : {0.0, 45.0, 90.0, 135.0})
      for (bool same : {true, false}) {
        vision::SyntheticScene scene(cell.m, vision::litCell(), 3);
        const double a = deg * M_PI / 180;
        const Eigen::Vector3d mid(p[0], p[1], 0.04), d(0.04 * std::cos(a), 0.04 * std::sin(a), 0);
        const std::vector<vision::SceneSphere> balls = {
            {mid - d, 0.04, cv::Scalar(40, 40, 200)}, {mid + d, 0.04, same ? cv::Scalar(40, 40, 200) : cv::Scalar(200, 60, 40)}};
        const auto views = look(cell, scene, balls, {0, 1, 2});
        for (int k = 0; k < 2; ++k)
          for (std::size_t s = 0; s < subsets.size(); ++s) {
            std::vector<vision::CameraBlobs> some;
            for (int c : subsets[s]) some.push_back(views[static_cast<std::size_t>(c)]);
            vision::Fusion fusion(all[k]);
            const auto& objs = fusion.update(some, 0.0);
            both[k][s] += nearest(objs, balls[0].centre) < 0.015 && nearest(objs, balls[1].centre) < 0.015 ? 1 : 0;
          }
      }
  const char* names[4] = {"all_three", "above_behind", "above_right", "behind_right"};
  for (std::size_t s = 0; s < 4; ++s) {
    RecordProperty(std::string(names[s]), both[0][s]);
    RecordProperty(std::string(names[s]) + "_without_own_groups", both[1][s]);
    std::printf("%s: %d of 32 (%d without the pairs' own groups)\n", names[s], both[0][s], both[1][s]);
  }
  // Measured: all three 24, above + behind 12, above + right 15, behind + right 12 (19, 12, 14
  // and 8 without the pairs' own groups; 0 in each before balls were split).
  EXPECT_GE(both[0][0], 23);
  EXPECT_GE(both[0][1] + both[0][2] + both[0][3], 37);
  EXPECT_GE(both[0][0] - both[1][0], 3);
  EXPECT_GE(both[0][3] - both[1][3], 2);
}

TEST(RobustVision, BallsOnAGrainedTableAreFoundAsOnAPlainOne) {
  // The grain is learnt with the background: 4 cm balls of every colour at the grid's places,
  // under each light, on a grey table with a 6-level grain.
  Cell cell;
  const std::vector<cv::Scalar> colours = {cv::Scalar(40, 40, 200), cv::Scalar(200, 60, 40), cv::Scalar(25, 25, 25),
                                           cv::Scalar(240, 240, 240)};
  const std::vector<Eigen::Vector3d> lights = {{-0.6, 0.3, 0.75}, {0.5, 0.5, 0.7}, {0.0, -0.7, 0.7}};
  int found = 0, cases = 0, phantoms = 0;
  for (const auto& light : lights)
    for (const auto& colour : colours)
      for (const Eigen::Vector2d& p : {Eigen::Vector2d(0.45, -0.25), Eigen::Vector2d(0.55, 0.25), Eigen::Vector2d(0.3, 0.3)}) {
        vision::SceneOptions o = lit(light);
        o.tableColour = cv::Scalar(128, 128, 128);
        o.tableTexture = 6;
        vision::SyntheticScene scene(cell.m, o, 3);
        const Eigen::Vector3d X(p.x(), p.y(), 0.04);
        vision::Fusion fusion;
        const auto& objs = fusion.update(look(cell, scene, {{X, 0.04, colour}}, {0, 1, 2}), 0.0);
        ++cases;
        found += nearest(objs, X) < 0.015 ? 1 : 0;
        phantoms += std::max(0, static_cast<int>(objs.size()) - 1);
      }
  RecordProperty("found", found);
  // Measured: 36 of 36 (34 before the outline circle).
  EXPECT_GE(found, cases - 1);
  EXPECT_EQ(phantoms, 0);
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

/// Cameras that see all of the sphere (X, r): in front, in the image, and not behind the arm.
int clearViews(const Cell& cell, const vision::SyntheticScene& scene, const Eigen::Vector3d& X, double r) {
  int clear = 0;
  for (const auto& c : cell.rig) {
    Eigen::Vector2d p;
    if (!c.project(X, p) || !c.inImage(p)) continue;
    cv::Mat disc = cv::Mat::zeros(c.height, c.width, CV_8UC1);
    cv::circle(disc, cv::Point(cvRound(p.x()), cvRound(p.y())), cvRound(c.K(0, 0) * r / (c.R * X + c.t).z() + 2),
               cv::Scalar(255), cv::FILLED);
    cv::bitwise_and(disc, scene.armMask(c, 0), disc);
    clear += cv::countNonZero(disc) == 0 ? 1 : 0;
  }
  return clear;
}

// Every fourth case of the grid (WB_FULL_GRID=1: all 576, 40 s here). Left out of the ASan
// leg. Prints the detection rate per table and object colour (the README's table).
TEST(VisionGrid, LightsTablesColoursAndSizesKeepTheirRate) {
  const int every = std::getenv("WB_FULL_GRID") ? 1 : 4;
  int index = 0;
  Cell cell;
  const std::vector<std::pair<const char*, cv::Scalar>> tables = {
      {"green", cv::Scalar(70, 150, 60)}, {"grey", cv::Scalar(128, 128, 128)}, {"white", cv::Scalar(235, 235, 235)}, {"none", {}}};
  const std::vector<std::pair<const char*, cv::Scalar>> colours = {{"red", cv::Scalar(40, 40, 200)},
                                                                   {"blue", cv::Scalar(200, 60, 40)},
                                                                   {"black", cv::Scalar(25, 25, 25)},
                                                                   {"white", cv::Scalar(240, 240, 240)}};
  const std::vector<Eigen::Vector3d> lights = {{-0.6, 0.3, 0.75}, {0.5, 0.5, 0.7}, {0.0, -0.7, 0.7}};
  const std::vector<Eigen::Vector2d> places = {{0.45, -0.25}, {0.55, 0.25}, {0.3, 0.3}, {0.62, -0.05}};
  int cases = 0, found = 0, phantoms = 0, cases4 = 0, found4 = 0;
  std::map<double, std::vector<double>> errors;  // by radius
  std::string misses, misses4, phantomCases, table = "table \\ object: found of cases\n";
  for (const auto& [tableName, tableColour] : tables) {
    table += std::string(tableName) + ":";
    for (const auto& [colourName, colour] : colours) {
      int n = 0, f = 0;
      for (std::size_t li = 0; li < lights.size(); ++li)
        for (double r : {0.02, 0.04, 0.08}) {
          vision::SceneOptions o = lit(lights[li], std::string(tableName) != "none");
          if (o.table) o.tableColour = tableColour;
          for (const auto& p : places) {
            if (index++ % every != 0) continue;
            vision::SyntheticScene scene(cell.m, o, 3);
            const Eigen::Vector3d X(p.x(), p.y(), r);
            vision::Fusion fusion;
            const auto& objs = fusion.update(look(cell, scene, {{X, r, colour}}, {0, 1, 2}), 0.0);
            const double error = nearest(objs, X);
            errors[r].push_back(error);
            const bool ok = error < 0.015 + 0.5 * std::max(0.0, r - 0.04);
            ++n, ++cases;
            f += ok ? 1 : 0;
            phantoms += std::max(0, static_cast<int>(objs.size()) - 1);
            if (!ok) {
              char line[160];
              std::snprintf(line, sizeof line, " %s on %s, light %zu, r %.2f at (%.2f, %.2f): %s;", colourName, tableName, li, r,
                            p.x(), p.y(), objs.empty() ? "none" : (std::to_string(cvRound(error * 1e3)) + " mm").c_str());
              misses += line;
            }
            if (objs.size() > 1) {
              char line[160];
              std::snprintf(line, sizeof line, " %s on %s, light %zu, r %.2f at (%.2f, %.2f);", colourName, tableName, li, r,
                            p.x(), p.y());
              phantomCases += line;
            }
            if (r == 0.04 && clearViews(cell, scene, X, r) >= 2) {
              ++cases4;
              found4 += ok ? 1 : 0;
              char line[160];
              std::snprintf(line, sizeof line, " %s on %s, light %zu at (%.2f, %.2f): %.0f mm;", colourName, tableName, li,
                            p.x(), p.y(), std::min(error, 9.999) * 1e3);
              if (!ok) misses4 += line;
            }
          }
        }
      found += f;
      table += " " + std::string(colourName) + " " + std::to_string(f) + "/" + std::to_string(n);
    }
    table += "\n";
  }
  std::printf("%smissed:%s\n4 cm spheres with two or more clear views: %d of %d within 1.5 cm;%s\n", table.c_str(),
              misses.c_str(), found4, cases4, misses4.c_str());
  for (auto& [r, e] : errors) {
    std::sort(e.begin(), e.end());
    std::printf("%.0f cm: centre error median %.1f mm, 90th percentile %.1f mm\n", r * 100, e[e.size() / 2] * 1e3,
                std::min(e[e.size() * 9 / 10], 9.999) * 1e3);
  }
  RecordProperty("found", found);
  RecordProperty("cases", cases);
  // Measured over all 576: 570 found (569 before the shadow test's allowance for noise, 564
  // before the outline circle, about 500 before the penumbra, the colour cue and fusion's
  // chromaticity; 461 before the shadow test), and every 4 cm sphere seen whole by two or more
  // cameras within 1.5 cm (189 of 192 before the outline circle: white balls lit from behind
  // the side cameras, whose dark side takes about the shadow's share). Of the 144 the suite
  // runs: 143, and 48 of 48.
  EXPECT_GE(found, every == 1 ? 569 : 142) << misses;
  EXPECT_EQ(found4, cases4) << misses4;
  EXPECT_EQ(phantoms, 0) << phantomCases;
}
