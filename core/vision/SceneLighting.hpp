// SPDX-License-Identifier: Apache-2.0
#pragma once
// Light in the synthetic cell: one distant light and an ambient share. Spheres are ray-cast
// per pixel with Lambert shading and a Phong highlight (so a sphere lit from one side has a
// dark far half, as a real one does); box faces are shaded by their normals; spheres, boxes
// and the arm's links cast shadows on the table and the floor (the plane of the table's
// surface). Plain functions on a BGR image, used by SyntheticScene::render.
#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

#include "vision/Camera.hpp"

namespace wb::vision {

struct Lighting {
  bool enabled = false;  ///< off: flat colours, as the thesis's cell was drawn
  Eigen::Vector3d toLight = Eigen::Vector3d(-0.5, 0.35, 0.8);  ///< direction towards the light (normalised on use)
  double ambient = 0.3;     ///< share of light that reaches every surface, shadowed or not
  double specular = 0.35;   ///< highlight strength (0: none), of 255
  double shininess = 40;    ///< Phong exponent
  bool shadows = true;
};

/// A shadow caster: a sphere, an axis-aligned box or a capsule (segment with a radius).
struct Caster {
  enum Kind { Sphere, Box, Capsule } kind = Sphere;
  Eigen::Vector3d a = Eigen::Vector3d::Zero();  ///< centre (sphere, box) or one end (capsule) [m]
  Eigen::Vector3d b = Eigen::Vector3d::Zero();  ///< half sizes (box) or the other end (capsule) [m]
  double radius = 0;                            ///< sphere or capsule [m]
};

/// The brightness factor of a surface with normal n (ambient + diffuse share), in [ambient, 1].
double lambert(const Lighting& l, const Eigen::Vector3d& n);

/// Darken, to the ambient share, the pixels of `img` whose point on the plane z = planeZ lies
/// in a caster's shadow (each pixel once, however many casters cover it).
void castShadows(const Camera& c, const Lighting& l, double planeZ, const std::vector<Caster>& casters, cv::Mat& img);

/// Draw a lit sphere: per pixel, the camera ray's hit, Lambert and a highlight.
void drawLitSphere(const Camera& c, const Lighting& l, const Eigen::Vector3d& centre, double radius, const cv::Scalar& bgr,
                   cv::Mat& img);

/// Draw an axis-aligned box with each face facing the camera shaded by its normal.
void drawLitBox(const Camera& c, const Lighting& l, const Eigen::Vector3d& centre, const Eigen::Vector3d& half,
                const cv::Scalar& bgr, cv::Mat& img);

}  // namespace wb::vision
