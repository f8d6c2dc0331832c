// SPDX-License-Identifier: Apache-2.0
// The lit synthetic cell: a sphere lit from one side is bright towards the light and dark on
// its far side, with a highlight; the table under a sphere is darkened to the ambient share
// exactly where the sphere's shadow falls (checked against a ray cast written here); box faces
// are shaded by their normals; the table can be any colour or absent; blur softens edges;
// the exposure drifts from frame to frame; the table's grain is fixed to the table, the same in
// every camera and no object once learnt; all of it seeded and deterministic; and a scene
// file asks for it by name and refuses what it cannot use.
#include <gtest/gtest.h>

#include "model/RobotLoader.hpp"
#include "vision/CameraFile.hpp"
#include "vision/SceneFile.hpp"
#include "vision/ScenePipeline.hpp"
#include "vision/SyntheticScene.hpp"

using namespace wb;

namespace {
struct Cell {
  model::RobotModel m = model::loadRobot("rv2f");
  std::vector<vision::Camera> rig = vision::defaultRig();
};

vision::SceneOptions litOptions() {
  vision::SceneOptions o;
  o.lighting.enabled = true;
  o.lighting.toLight = Eigen::Vector3d(-0.6, 0.3, 0.75);
  return o;
}

double grey(const cv::Mat& img, const Eigen::Vector2d& px) {
  const cv::Vec3b v = img.at<cv::Vec3b>(cvRound(px.y()), cvRound(px.x()));
  return (v[0] + v[1] + v[2]) / 3.0;
}
}  // namespace

TEST(LitCell, ASphereIsBrightTowardsTheLightAndDarkBehind) {
  Cell cell;
  vision::SyntheticScene scene(cell.m, litOptions());
  const Eigen::Vector3d c(0.45, -0.25, 0.06);
  const double r = 0.06;
  scene.spheres().push_back({c, r, cv::Scalar(60, 60, 200)});
  const vision::Camera& cam = cell.rig[0];  // from above
  const cv::Mat img = scene.render(cam);
  const Eigen::Vector3d L = scene.options().lighting.toLight.normalized();
  // Surface points facing the light and facing away, both visible from above.
  // Surface points facing the light and facing away (normals below the light's horizon), on
  // the side the camera sees.
  const Eigen::Vector3d towards = Eigen::Vector3d(L.x(), L.y(), 0.6).normalized();
  const Eigen::Vector3d away = Eigen::Vector3d(-L.x(), -L.y(), 0.35).normalized();
  ASSERT_GT((cam.centre() - (c + r * away)).dot(away), 0) << "the far point faces the camera";
  Eigen::Vector2d pt, pa;
  ASSERT_TRUE(cam.project(c + r * towards, pt));
  ASSERT_TRUE(cam.project(c + 0.97 * r * away, pa));
  EXPECT_GT(grey(img, pt), 1.8 * grey(img, pa)) << "lit side against the far side";
  // The far side has only the ambient share of the colour (red 200 x 0.3), give or take the
  // pixel's spread.
  EXPECT_LT(img.at<cv::Vec3b>(cvRound(pa.y()), cvRound(pa.x()))[2], 200 * (scene.options().lighting.ambient + 0.15));
  // A highlight: the brightest pixel of the sphere is brighter than its diffuse colour allows.
  Eigen::Vector2d centre;
  ASSERT_TRUE(cam.project(c, centre));
  double brightest = 0;
  for (int dy = -15; dy <= 15; ++dy)
    for (int dx = -15; dx <= 15; ++dx) brightest = std::max(brightest, grey(img, centre + Eigen::Vector2d(dx, dy)));
  EXPECT_GT(brightest, (60 + 60 + 200) / 3.0 + 20);
}

TEST(LitCell, TheShadowFallsWhereTheLightIsBlocked) {
  Cell cell;
  vision::SceneOptions o = litOptions();
  vision::SyntheticScene scene(cell.m, o);
  const vision::Camera& cam = cell.rig[0];
  const cv::Mat before = scene.render(cam);
  const Eigen::Vector3d c(0.5, 0.25, 0.08);
  const double r = 0.04;
  scene.spheres().push_back({c, r});
  const cv::Mat after = scene.render(cam);
  const Eigen::Vector3d L = o.lighting.toLight.normalized();
  const Eigen::Vector3d shadowCentre = c - L * (c.z() / L.z());  // on the table (z = 0)
  Eigen::Vector2d inside, outside;
  ASSERT_TRUE(cam.project(shadowCentre, inside));
  ASSERT_TRUE(cam.project(shadowCentre + Eigen::Vector3d(0.0, -0.12, 0.0), outside));
  const double lit = vision::lambert(o.lighting, Eigen::Vector3d::UnitZ());
  EXPECT_NEAR(grey(after, inside) / grey(before, inside), o.lighting.ambient / lit, 0.03) << "the ambient share in the shadow";
  EXPECT_EQ(grey(after, outside), grey(before, outside)) << "the rest of the table is untouched";
  // Count the darkened table pixels against a ray cast of the same shadow written here.
  int expected = 0, found = 0, agree = 0;
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      const vision::Ray ray = cam.ray(Eigen::Vector2d(x + 0.5, y + 0.5));
      const double t = -ray.origin.z() / ray.dir.z();
      const Eigen::Vector3d X = ray.origin + t * ray.dir;
      const Eigen::Vector3d w = X - c;
      const bool shadowed = t > 0 && (w - w.dot(L) * L).norm() < r && w.dot(L) < 0;
      Eigen::Vector2d pc;
      const bool onSphere = cam.project(c, pc) && (Eigen::Vector2d(x, y) - pc).norm() < 1.3 * cam.K(0, 0) * r / (cam.R * c + cam.t).z();
      if (onSphere) continue;
      const bool dark = grey(after, Eigen::Vector2d(x, y)) < 0.8 * grey(before, Eigen::Vector2d(x, y));
      expected += shadowed, found += dark, agree += shadowed && dark;
    }
  ASSERT_GT(expected, 100);
  EXPECT_GT(agree, 0.97 * expected);
  EXPECT_LT(found, 1.03 * expected);
}

TEST(LitCell, BoxFacesAnyTableNoTableBlurDriftAndDeterminism) {
  Cell cell;
  const vision::Camera& cam = cell.rig[0];  // from above, away from the arm
  vision::SceneOptions o = litOptions();
  o.table = false;
  o.tableColour = cv::Scalar(250, 250, 250);
  vision::SyntheticScene none(cell.m, o);
  Eigen::Vector2d tablePx;
  ASSERT_TRUE(cam.project(Eigen::Vector3d(0.6, 0.3, 0.0), tablePx));
  const cv::Vec3b floor = none.render(cam).at<cv::Vec3b>(cvRound(tablePx.y()), cvRound(tablePx.x()));
  EXPECT_LT(std::abs(floor[0] - floor[1]) + std::abs(floor[1] - floor[2]), 3) << "no table: the grey floor";
  o.table = true;
  vision::SyntheticScene white(cell.m, o);
  const cv::Vec3b table = white.render(cam).at<cv::Vec3b>(cvRound(tablePx.y()), cvRound(tablePx.x()));
  EXPECT_GT(table[0], 150) << "a white table";
  // Shaded box faces: the top (normal +z) and the side facing the camera differ.
  vision::SyntheticScene boxes(cell.m, litOptions());
  // The right camera looks from the side: it sees the top and the face towards it.
  const vision::Camera& sideCam = cell.rig[2];
  const Eigen::Vector3d bc(0.55, 0.3, 0.05);
  boxes.boxes().push_back({bc, Eigen::Vector3d::Constant(0.05), cv::Scalar(180, 180, 180)});
  const cv::Mat b = boxes.render(sideCam);
  const Eigen::Vector3d eye = sideCam.centre();
  const int axis = std::abs(eye.x() - bc.x()) > std::abs(eye.y() - bc.y()) ? 0 : 1;
  Eigen::Vector3d sidePoint = bc, topPoint = bc + Eigen::Vector3d(0, 0, 0.05);
  sidePoint[axis] += (eye[axis] > bc[axis] ? 1 : -1) * 0.05;
  topPoint[axis] += (eye[axis] > bc[axis] ? -1 : 1) * 0.02;  // inside the top face, away from its edge
  sidePoint.z() -= 0.02;
  Eigen::Vector2d top, side;
  ASSERT_TRUE(sideCam.project(topPoint, top));
  ASSERT_TRUE(sideCam.project(sidePoint, side));
  const Eigen::Vector3d n(axis == 0 ? (eye.x() > bc.x() ? 1 : -1) : 0, axis == 1 ? (eye.y() > bc.y() ? 1 : -1) : 0, 0);
  const double want = 180 * std::abs(vision::lambert(litOptions().lighting, Eigen::Vector3d::UnitZ()) -
                                     vision::lambert(litOptions().lighting, n));
  EXPECT_NEAR(std::abs(grey(b, top) - grey(b, side)), want, 4) << "the faces differ as their normals do";
  EXPECT_GT(want, 10);
  // Blur softens an edge; drift changes the exposure between frames; both deterministic.
  vision::SceneOptions soft = litOptions();
  soft.blur = 1.5;
  soft.gainDrift = 0.2;
  soft.noise = 3;
  vision::SyntheticScene s1(cell.m, soft, 5), s2(cell.m, soft, 5);
  const cv::Mat f1 = s1.render(cam), f2 = s1.render(cam), g1 = s2.render(cam), g2 = s2.render(cam);
  EXPECT_EQ(cv::norm(f1, g1, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(f2, g2, cv::NORM_INF), 0);
  EXPECT_GT(std::abs(cv::mean(f1)[0] - cv::mean(f2)[0]), 5) << "the gain drifted";
}

TEST(LitCell, TheTablesGrainIsFixedToTheTableAndTheSameInEveryCamera) {
  Cell cell;
  vision::SceneOptions plain = litOptions();
  plain.lighting.shadows = false;  // the arm's shadow would scale the grain where it falls
  vision::SceneOptions grained = plain;
  grained.tableTexture = 8;
  vision::SyntheticScene a(cell.m, plain, 3), b(cell.m, grained, 3), c(cell.m, grained, 9);
  // Table points in the open (no arm in front) that the cameras see: the grain each camera
  // adds there is one pattern (correlated with the camera above's), not each its own. A
  // camera that sees the table at a grazing angle averages it over its longer footprint.
  std::vector<cv::Mat> without, with, otherSeed;
  for (const auto& cam : cell.rig) {
    without.push_back(a.render(cam));
    with.push_back(b.render(cam));
    otherSeed.push_back(c.render(cam));
  }
  auto grainAt = [&](std::size_t k, const Eigen::Vector3d& X, double& g) {
    Eigen::Vector2d px;
    if (!cell.rig[k].project(X, px) || !cell.rig[k].inImage(px) ||
        b.armMask(cell.rig[k]).at<unsigned char>(cvRound(px.y()), cvRound(px.x())))
      return false;
    g = grey(with[k], px) - grey(without[k], px);
    EXPECT_EQ(grey(with[k], px), grey(otherSeed[k], px)) << "one table for every seed";
    return true;
  };
  for (std::size_t k = 1; k < cell.rig.size(); ++k) {
    double sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0, shiftedXy = 0;
    int n = 0;
    for (double x = 0.3; x <= 0.7; x += 0.01)
      for (double y = -0.38; y <= -0.1; y += 0.01) {
        double g0, gk, gs;
        if (!grainAt(0, Eigen::Vector3d(x, y, 0), g0) || !grainAt(k, Eigen::Vector3d(x, y, 0), gk) ||
            !grainAt(k, Eigen::Vector3d(x, y + 0.05, 0), gs))
          continue;
        ++n, sx += g0, sy += gk, sxx += g0 * g0, syy += gk * gk, sxy += g0 * gk, shiftedXy += g0 * gs;
      }
    ASSERT_GT(n, 200) << cell.rig[k].name;
    const double vx = sxx / n - sx * sx / n / n, vy = syy / n - sy * sy / n / n;
    const double corr = (sxy / n - sx * sy / n / n) / std::sqrt(vx * vy);
    EXPECT_GT(std::sqrt(vx), 3.0) << "a grain, not a plain table";
    EXPECT_GT(corr, 0.7) << cell.rig[k].name << ": the same grain at the same point of the table";
    EXPECT_LT(std::abs((shiftedXy / n - sx * sy / n / n) / std::sqrt(vx * vy)), 0.4) << "and another 5 cm away";
  }
  // Learnt in the background, the grain is no object.
  const auto& o = b.options();
  for (const auto& cam : cell.rig) {
    vision::ScenePipeline pipe;
    pipe.setBackground(b.render(cam), b.armMask(cam));
    pipe.setWorkspace(vision::workspaceRegion(cam, o.tableCentre, o.tableHalfX, o.tableHalfY, 0.5));
    EXPECT_TRUE(pipe.process(b.render(cam), b.armMask(cam)).empty()) << cam.name;
  }
}

TEST(LitCell, ASceneFileAsksForItAndRefusesWhatItCannotUse) {
  const auto s = vision::parseSceneFile(
      R"({"light": [-1, 0, 1], "ambient": 0.4, "shadows": false, "table": false, "table_colour": [250, 250, 250],
          "blur": 0.8, "gain_drift": 0.1, "table_texture": 5})",
      "cell.json");
  const vision::SceneOptions o = s.options();
  EXPECT_TRUE(o.lighting.enabled);
  EXPECT_DOUBLE_EQ(o.lighting.ambient, 0.4);
  EXPECT_FALSE(o.lighting.shadows);
  EXPECT_FALSE(o.table);
  EXPECT_EQ(o.tableColour, cv::Scalar(250, 250, 250));
  EXPECT_DOUBLE_EQ(o.blur, 0.8);
  EXPECT_DOUBLE_EQ(o.gainDrift, 0.1);
  EXPECT_DOUBLE_EQ(o.tableTexture, 5);
  EXPECT_FALSE(vision::parseSceneFile("{}", "cell.json").options().lighting.enabled) << "flat unless asked";
  for (const char* bad : {R"({"light": [0, 0, -1]})", R"({"light": [1, 2]})", R"({"ambient": 2})", R"({"table": 1})",
                          R"({"blur": -1})", R"({"gain_drift": 0.9})", R"({"table_texture": -2})", R"({"table_colour": [0, 0, 300]})"}) {
    try {
      (void)vision::parseSceneFile(bad, "cell.json");
      ADD_FAILURE() << "accepted " << bad;
    } catch (const vision::SceneFileError& e) {
      EXPECT_NE(std::string(e.what()).find("cell.json"), std::string::npos) << e.what();
    }
  }
}
