// SPDX-License-Identifier: Apache-2.0
// Camera model, camera files and triangulation, against OpenCV's own projection, undistortion
// and triangulation (independent implementations) on seeded random points.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/calib3d.hpp>
#include <random>

#include "vision/CameraFile.hpp"
#include "vision/Triangulation.hpp"

using namespace wb;

namespace {
vision::Camera distortedCamera() {
  vision::Camera c = vision::Camera::lookAt("test", {0.3, -1.0, 0.8}, {0.3, 0, 0.15}, Eigen::Vector3d::UnitZ(), 60, 320, 240);
  c.K(1, 2) += 7.5;  // an off-centre principal point (OpenCV ignores skew, so none here)
  c.dist << -0.21, 0.05, 0.001, -0.0015, -0.004;
  return c;
}
cv::Mat toCv(const Eigen::Matrix3d& m) {
  cv::Mat o(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) o.at<double>(r, c) = m(r, c);
  return o;
}
std::string tempFile(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / ("wb_vision_" + name);
  std::ofstream(p) << text;
  return p.string();
}
}  // namespace

TEST(Camera, ProjectsAsOpenCvDoes) {
  const auto c = distortedCamera();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  std::vector<cv::Point3d> world;
  std::vector<Eigen::Vector2d> ours;
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d X(0.3 + u(rng), u(rng), 0.15 + u(rng));
    Eigen::Vector2d px;
    ASSERT_TRUE(c.project(X, px));
    world.emplace_back(X.x(), X.y(), X.z());
    ours.push_back(px);
  }
  cv::Mat rvec, tvec = (cv::Mat_<double>(3, 1) << c.t.x(), c.t.y(), c.t.z()), dist(1, 5, CV_64F);
  cv::Rodrigues(toCv(c.R), rvec);
  for (int i = 0; i < 5; ++i) dist.at<double>(i) = c.dist[i];
  std::vector<cv::Point2d> theirs;
  cv::projectPoints(world, rvec, tvec, toCv(c.K), dist, theirs);
  for (std::size_t i = 0; i < theirs.size(); ++i) {
    EXPECT_NEAR(ours[i].x(), theirs[i].x, 1e-7);
    EXPECT_NEAR(ours[i].y(), theirs[i].y, 1e-7);
  }
  Eigen::Vector2d px;
  EXPECT_FALSE(c.project(c.centre() - (c.R.row(2).transpose()), px)) << "behind the camera";
}

TEST(Camera, RayThroughAProjectedPointPassesThroughIt) {
  const auto c = distortedCamera();
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d X(0.3 + u(rng), u(rng), 0.15 + u(rng));
    Eigen::Vector2d px;
    ASSERT_TRUE(c.project(X, px));
    const vision::Ray r = c.ray(px);
    const Eigen::Vector3d w = X - r.origin;
    EXPECT_LT((w - w.dot(r.dir) * r.dir).norm(), 1e-8) << "the ray misses the point it came from";
  }
  // And the undistortion agrees with OpenCV's.
  std::vector<cv::Point2d> in{{12.5, 30.0}, {160, 120}, {300.2, 222.7}}, out;
  cv::Mat dist(1, 5, CV_64F);
  for (int i = 0; i < 5; ++i) dist.at<double>(i) = c.dist[i];
  cv::undistortPoints(in, out, toCv(c.K), dist, cv::noArray(), cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-14));
  for (std::size_t i = 0; i < in.size(); ++i) {
    const Eigen::Vector2d n = c.normalised({in[i].x, in[i].y});
    EXPECT_NEAR(n.x(), out[i].x, 1e-9);
    EXPECT_NEAR(n.y(), out[i].y, 1e-9);
  }
}

TEST(Triangulation, MidpointOfTwoKnownRays) {
  vision::Ray a{{0, 0, 0}, {1, 0, 0}}, b{{0, 1, 1}, {0, 0, -1}};  // skew: x axis and a line down through (0, 1, z)
  const auto m = vision::midpoint(a, b);
  ASSERT_TRUE(m);
  EXPECT_NEAR((m->point - Eigen::Vector3d(0, 0.5, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR(m->gap, 1.0, 1e-12);
  EXPECT_FALSE(vision::midpoint(a, vision::Ray{{0, 1, 0}, {1, 0, 0}})) << "parallel rays meet nowhere";
}

TEST(Triangulation, RigRecoversPointsAndAgreesWithOpenCv) {
  const auto rig = vision::defaultRig();
  ASSERT_EQ(rig.size(), 3u);
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  std::normal_distribution<double> noise(0.0, 0.3);  // px
  double worstClean = 0, worstNoisy = 0;
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d X(0.3 + u(rng), u(rng), 0.15 + u(rng));
    std::vector<vision::Observation> clean, noisy;
    for (const auto& c : rig) {
      Eigen::Vector2d px;
      ASSERT_TRUE(c.project(X, px));
      ASSERT_TRUE(c.inImage(px)) << c.name << " sees the workspace";
      clean.push_back({&c, px});
      noisy.push_back({&c, px + Eigen::Vector2d(noise(rng), noise(rng))});
    }
    const auto t = vision::triangulate(clean);
    ASSERT_TRUE(t);
    EXPECT_EQ(t->pairs, 3) << "C(3, 2) pairs";
    worstClean = std::max({worstClean, (t->midpoint - X).norm(), (t->dlt - X).norm()});
    EXPECT_LT(t->midpointReprojection, 1e-6);
    const auto n = vision::triangulate(noisy);
    ASSERT_TRUE(n);
    worstNoisy = std::max(worstNoisy, (n->midpoint - X).norm());
    EXPECT_LT(n->dltReprojection, 1.5) << "0.3 px noise leaves about that much";
    // Two cameras: OpenCV's linear triangulation on the same pixels.
    cv::Mat P0(3, 4, CV_64F), P1(3, 4, CV_64F);
    for (int r = 0; r < 3; ++r) {
      for (int k = 0; k < 3; ++k) {
        P0.at<double>(r, k) = rig[0].R(r, k);
        P1.at<double>(r, k) = rig[1].R(r, k);
      }
      P0.at<double>(r, 3) = rig[0].t[r];
      P1.at<double>(r, 3) = rig[1].t[r];
    }
    const Eigen::Vector2d a = rig[0].normalised(clean[0].pixel), b = rig[1].normalised(clean[1].pixel);
    cv::Mat h;
    cv::triangulatePoints(P0, P1, cv::Mat(cv::Point2d(a.x(), a.y())), cv::Mat(cv::Point2d(b.x(), b.y())), h);
    const Eigen::Vector3d cvX(h.at<double>(0) / h.at<double>(3), h.at<double>(1) / h.at<double>(3),
                              h.at<double>(2) / h.at<double>(3));
    const auto two = vision::triangulate({clean[0], clean[1]});
    ASSERT_TRUE(two);
    EXPECT_LT((two->midpoint - cvX).norm(), 1e-8);
  }
  EXPECT_LT(worstClean, 1e-8);
  EXPECT_LT(worstNoisy, 5e-3) << "3 cameras, 0.3 px noise: millimetres at 1.2 m";
  EXPECT_FALSE(vision::triangulate({{&rig[0], {10, 10}}})) << "one camera is not enough";
}

TEST(CameraFile, RoundTripsAndTheShippedRigMatchesTheDefinition) {
  const auto c = distortedCamera();
  const std::string yaml = (std::filesystem::temp_directory_path() / "wb_vision_cam.yaml").string();
  const std::string json = (std::filesystem::temp_directory_path() / "wb_vision_cam.json").string();
  for (const auto& path : {yaml, json}) {
    vision::saveCamera(c, path);
    const auto back = vision::loadCamera(path);
    EXPECT_LT((back.K - c.K).cwiseAbs().maxCoeff(), 1e-12) << path;
    EXPECT_LT((back.dist - c.dist).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((back.R - c.R).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((back.t - c.t).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_EQ(back.width, 320);
    EXPECT_EQ(back.height, 240);
  }
  const auto shipped = vision::loadDefaultRig();
  const auto defined = vision::defaultRig();
  ASSERT_EQ(shipped.size(), defined.size());
  for (std::size_t i = 0; i < shipped.size(); ++i) {
    EXPECT_LT((shipped[i].K - defined[i].K).cwiseAbs().maxCoeff(), 1e-9) << defined[i].name;
    EXPECT_LT((shipped[i].R - defined[i].R).cwiseAbs().maxCoeff(), 1e-9) << defined[i].name;
    EXPECT_LT((shipped[i].t - defined[i].t).cwiseAbs().maxCoeff(), 1e-9) << defined[i].name;
  }
  // The three optical axes are perpendicular.
  EXPECT_NEAR(defined[0].R.row(2).dot(defined[1].R.row(2)), 0, 1e-12);
  EXPECT_NEAR(defined[0].R.row(2).dot(defined[2].R.row(2)), 0, 1e-12);
  EXPECT_NEAR(defined[1].R.row(2).dot(defined[2].R.row(2)), 0, 1e-12);
}

TEST(CameraFile, BadFilesNameTheFieldAndTheReason) {
  auto expectError = [](const std::string& path, const std::string& part) {
    try {
      vision::loadCamera(path);
      ADD_FAILURE() << path << " was accepted";
    } catch (const vision::CameraFileError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(path), std::string::npos) << what;
      EXPECT_NE(what.find(part), std::string::npos) << what;
    }
  };
  expectError("/nonexistent/cam.yaml", "does not exist");
  const std::string head = "%YAML:1.0\n---\n";
  const std::string K =
      "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ 300., 0., 160., 0., 300., 120., 0., 0., 1. ]\n";
  const std::string d =
      "distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n   data: [ 0., 0., 0., 0., 0. ]\n";
  const std::string R =
      "rotation_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ 1., 0., 0., 0., 1., 0., 0., 0., 1. ]\n";
  const std::string t = "translation_vector: !!opencv-matrix\n   rows: 3\n   cols: 1\n   dt: d\n   data: [ 0., 0., 1. ]\n";
  const std::string size = "image_width: 320\nimage_height: 240\n";
  EXPECT_NO_THROW(vision::loadCamera(tempFile("ok.yaml", head + K + d + R + t + size)));
  expectError(tempFile("noK.yaml", head + d + R + t + size), "field 'camera_matrix' is missing");
  const std::string R23 =
      "rotation_matrix: !!opencv-matrix\n   rows: 2\n   cols: 3\n   dt: d\n   data: [ 1., 0., 0., 0., 1., 0. ]\n";
  expectError(tempFile("R23.yaml", head + K + d + R23 + t + size), "field 'rotation_matrix' must be 3x3 (is 2x3)");
  const std::string Rbad =
      "rotation_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ 2., 0., 0., 0., 1., 0., 0., 0., 1. ]\n";
  expectError(tempFile("Rbad.yaml", head + K + d + Rbad + t + size), "is not a rotation");
  expectError(tempFile("w.yaml", head + K + d + R + t + "image_width: -4\nimage_height: 240\n"),
              "field 'image_width' must be between");
  expectError(tempFile("junk.yaml", "%YAML:1.0\n---\ncamera_matrix: [ unclosed\n"), "not valid YAML");
}
