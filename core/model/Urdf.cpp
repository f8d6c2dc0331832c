// SPDX-License-Identifier: Apache-2.0
#include "model/Urdf.hpp"

#include <cmath>
#include <console_bridge/console.h>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <map>
#include <sstream>
#include <urdf_parser/urdf_parser.h>

#include "math/Rotation.hpp"
#include "model/ModelError.hpp"

namespace fs = std::filesystem;

namespace wb::model {

namespace {

/// urdfdom reports what is wrong through console_bridge: collect it for the error message.
class CollectMessages : public console_bridge::OutputHandler {
 public:
  CollectMessages() { console_bridge::useOutputHandler(this); }
  ~CollectMessages() override { console_bridge::restorePreviousOutputHandler(); }
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) messages += (messages.empty() ? "" : "; ") + text;
  }
  std::string messages;
};

math::Transform toTransform(const urdf::Pose& p) {
  math::Transform t;
  double x, y, z, w;
  p.rotation.getQuaternion(x, y, z, w);
  t.R = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  t.p = {p.position.x, p.position.y, p.position.z};
  return t;
}

bool movable(const urdf::Joint& j) {
  return j.type == urdf::Joint::REVOLUTE || j.type == urdf::Joint::CONTINUOUS || j.type == urdf::Joint::PRISMATIC;
}

/// Mass properties of `add` (in a frame T from `into`'s frame) added to `into`.
void lump(LinkInertia& into, const LinkInertia& add, const math::Transform& T) {
  if (add.mass <= 0 && add.inertia.isZero(0)) return;
  const Eigen::Vector3d c2 = T * add.com;
  const Eigen::Matrix3d I2 = T.R * add.inertia * T.R.transpose();
  const double m = into.mass + add.mass;
  const Eigen::Vector3d c = m > 0 ? ((into.mass * into.com + add.mass * c2) / m).eval() : into.com;
  auto shift = [](double mass, const Eigen::Vector3d& d) {
    return mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  };
  into.inertia = into.inertia + shift(into.mass, into.com - c) + I2 + shift(add.mass, c2 - c);
  into.mass = m;
  into.com = c;
}

LinkInertia inertiaOf(const urdf::Inertial& in) {
  LinkInertia l;
  l.mass = in.mass;
  const math::Transform o = toTransform(in.origin);
  Eigen::Matrix3d I;
  I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  l.com = o.p;
  l.inertia = o.R * I * o.R.transpose();
  return l;
}

/// A mesh's file: package://NAME/rest is looked up in $ROS_PACKAGE_PATH-like WB_PACKAGE_PATH
/// directories and in the URDF's own directory and its parents (a directory called NAME);
/// file:// and plain paths are taken relative to the URDF.
std::string resolveMesh(const std::string& uri, const fs::path& urdfDir, std::string& problem) {
  if (uri.rfind("package://", 0) == 0) {
    const std::string rest = uri.substr(10);
    const auto slash = rest.find('/');
    const std::string pkg = rest.substr(0, slash), sub = slash == std::string::npos ? "" : rest.substr(slash + 1);
    std::vector<fs::path> roots;
    if (const char* env = std::getenv("WB_PACKAGE_PATH")) {
      std::stringstream ss(env);
      std::string d;
      while (std::getline(ss, d, ':'))
        if (!d.empty()) roots.push_back(fs::path(d) / pkg);
    }
    for (fs::path d = urdfDir; !d.empty(); d = d.parent_path()) {
      if (d.filename() == pkg) roots.push_back(d);
      roots.push_back(d / pkg);
      if (d == d.parent_path()) break;
    }
    for (const auto& r : roots) {
      std::error_code ec;
      if (fs::exists(r / sub, ec)) return (r / sub).string();
    }
    problem = "package '" + pkg + "' not found (looked beside the file and in WB_PACKAGE_PATH)";
    return {};
  }
  fs::path p = uri.rfind("file://", 0) == 0 ? fs::path(uri.substr(7)) : fs::path(uri);
  if (p.is_relative()) p = urdfDir / p;
  std::error_code ec;
  if (!fs::exists(p, ec)) {
    problem = "file " + p.string() + " not found";
    return {};
  }
  return p.string();
}

struct Importer {
  Importer(const urdf::ModelInterface& model, std::string file)
      : u(model), origin(std::move(file)), dir(fs::path(origin).parent_path()) {}
  const urdf::ModelInterface& u;
  std::string origin;
  fs::path dir;
  RobotModel m;
  std::vector<LinkInertia> bodies{LinkInertia{}};
  std::vector<std::vector<LinkVisual>> visuals{{}};
  std::vector<std::string> lumped;
  bool anyVisual = false;
  // The tool: the deepest fixed leaf below the last moving joint.
  math::Transform toolT;
  int toolDepth = -1;
  std::string toolLink;

  [[noreturn]] void fail(const std::string& element, const std::string& why) const { throw ModelError(origin, element, why); }

  bool subtreeMoves(const urdf::Link& l) const {
    for (const auto& j : l.child_joints)
      if (movable(*j) || subtreeMoves(*u.getLink(j->child_link_name))) return true;
    return false;
  }

  void addVisuals(const urdf::Link& l, const math::Transform& T) {
    for (const auto& v : l.visual_array) {
      if (!v || !v->geometry) continue;
      LinkVisual lv;
      lv.origin = T * toTransform(v->origin);
      if (v->material) lv.rgba = {v->material->color.r, v->material->color.g, v->material->color.b, v->material->color.a};
      switch (v->geometry->type) {
        case urdf::Geometry::MESH: {
          const auto& g = static_cast<const urdf::Mesh&>(*v->geometry);
          lv.shape = LinkVisual::Shape::Mesh;
          lv.meshUri = g.filename;
          lv.scale = {g.scale.x, g.scale.y, g.scale.z};
          std::string problem;
          lv.mesh = resolveMesh(g.filename, dir, problem);
          if (lv.mesh.empty()) {
            m.importNotes.push_back("link '" + l.name + "': mesh " + g.filename + " not drawn: " + problem);
            continue;
          }
          const std::string ext = fs::path(lv.mesh).extension().string();
          if (ext != ".stl" && ext != ".STL" && ext != ".obj" && ext != ".OBJ") {
            m.importNotes.push_back("link '" + l.name + "': mesh " + g.filename + " not drawn (the 3D view reads STL and OBJ)");
            continue;
          }
          break;
        }
        case urdf::Geometry::BOX: {
          const auto& g = static_cast<const urdf::Box&>(*v->geometry);
          lv.shape = LinkVisual::Shape::Box;
          lv.size = {g.dim.x, g.dim.y, g.dim.z};
          break;
        }
        case urdf::Geometry::CYLINDER: {
          const auto& g = static_cast<const urdf::Cylinder&>(*v->geometry);
          lv.shape = LinkVisual::Shape::Cylinder;
          lv.size = {g.radius, g.length, 0};
          break;
        }
        case urdf::Geometry::SPHERE: {
          lv.shape = LinkVisual::Shape::Sphere;
          lv.size = {static_cast<const urdf::Sphere&>(*v->geometry).radius, 0, 0};
          break;
        }
      }
      visuals.back().push_back(lv);
      anyVisual = true;
    }
  }

  void checkJoint(const urdf::Joint& j) const {
    const std::string el = "joint '" + j.name + "'";
    if (j.type == urdf::Joint::FLOATING || j.type == urdf::Joint::PLANAR)
      fail(el, std::string(j.type == urdf::Joint::FLOATING ? "floating" : "planar") +
                   " joints are not supported (the workbench models fixed-base serial arms)");
    if (j.type == urdf::Joint::UNKNOWN) fail(el, "unknown joint type (revolute, continuous, prismatic or fixed)");
    if (j.mimic) fail(el, "<mimic> is not supported (every joint of the arm is driven on its own)");
    if (movable(j)) {
      const Eigen::Vector3d a(j.axis.x, j.axis.y, j.axis.z);
      if (!(a.norm() > 1e-9) || !a.allFinite()) fail(el + ": <axis>", "the axis has zero length");
    }
  }

  /// Link `l`, reached with transform T from the current body's frame; depth counts fixed
  /// joints below the last moving one (for choosing the tool).
  void visit(const urdf::Link& l, const math::Transform& T, int fixedDepth, bool afterLast) {
    if (l.inertial) lump(bodies.back(), inertiaOf(*l.inertial), T);
    else if (bodies.size() > 1 && fixedDepth == 0)
      fail("link '" + l.name + "'", "no <inertial> (the dynamics need the mass and inertia of every moving link)");
    addVisuals(l, T);
    if (fixedDepth > 0 && l.inertial) lumped.push_back(l.name);
    if (afterLast && fixedDepth > toolDepth && l.child_joints.empty()) {
      toolDepth = fixedDepth;
      toolT = T;
      toolLink = l.name;
    }
    const urdf::Joint* chainJoint = nullptr;
    for (const auto& j : l.child_joints) {
      checkJoint(*j);
      const auto child = u.getLink(j->child_link_name);
      if (movable(*j) || subtreeMoves(*child)) {
        if (chainJoint)
          fail("link '" + l.name + "'", "branches into joints '" + chainJoint->name + "' and '" + j->name +
                                            "' that both lead to moving joints (the workbench models serial chains)");
        chainJoint = j.get();
      }
    }
    for (const auto& j : l.child_joints) {
      if (j.get() == chainJoint) continue;
      visit(*u.getLink(j->child_link_name), T * toTransform(j->parent_to_joint_origin_transform), fixedDepth + 1, afterLast);
    }
    if (!chainJoint) return;
    const math::Transform next = T * toTransform(chainJoint->parent_to_joint_origin_transform);
    if (!movable(*chainJoint)) {
      visit(*u.getLink(chainJoint->child_link_name), next, fixedDepth + 1, false);
      return;
    }
    addJoint(*chainJoint, next);
    bodies.emplace_back();
    visuals.emplace_back();
    visit(*u.getLink(chainJoint->child_link_name), math::Transform{}, 0, !subtreeMoves(*u.getLink(chainJoint->child_link_name)));
  }

  void addJoint(const urdf::Joint& uj, const math::Transform& pre) {
    Joint j;
    j.name = uj.name;
    j.type = uj.type == urdf::Joint::PRISMATIC ? JointType::Prismatic : JointType::Revolute;
    j.pre = pre;
    j.axis = Eigen::Vector3d(uj.axis.x, uj.axis.y, uj.axis.z).normalized();
    if (uj.type == urdf::Joint::CONTINUOUS) {
      j.limits.min = -2 * M_PI;
      j.limits.max = 2 * M_PI;
      m.importNotes.push_back("joint '" + uj.name + "': continuous, given the range -360..360 deg");
    } else {
      if (!uj.limits) fail("joint '" + uj.name + "'", "no <limit> (a revolute or prismatic joint needs lower and upper)");
      j.limits.min = uj.limits->lower;
      j.limits.max = uj.limits->upper;
      if (!(j.limits.min <= j.limits.max)) fail("joint '" + uj.name + "': <limit>", "lower > upper");
    }
    if (uj.limits && uj.limits->velocity > 0) j.limits.velocity = uj.limits->velocity;
    if (uj.dynamics && (uj.dynamics->damping > 0 || uj.dynamics->friction > 0)) {
      Motor mo;
      mo.viscousFriction = uj.dynamics->damping;
      mo.coulombFriction = uj.dynamics->friction;
      j.motor = mo;
    }
    m.joints.push_back(j);
  }

  RobotModel run() {
    const auto root = u.getRoot();
    if (!root) fail("", "no root link");
    m.name = u.getName();
    m.displayName = u.getName();
    m.convention = Convention::AxisOffset;
    // A link that is the child of two joints closes a loop: URDF describes trees, and the
    // workbench serial chains (urdfdom does not refuse it).
    std::map<std::string, std::string> parentJoint;
    for (const auto& [name, j] : u.joints_) {
      if (!j) continue;
      const auto [it, fresh] = parentJoint.emplace(j->child_link_name, name);
      if (!fresh)
        fail("link '" + j->child_link_name + "'", "is the child of joints '" + it->second + "' and '" + name +
                                                      "': a closed chain (not supported; URDF describes trees)");
      if (j->child_link_name == u.getRoot()->name)
        fail("joint '" + name + "'", "ends at the root link '" + j->child_link_name + "': a closed chain (not supported)");
    }
    visit(*root, math::Transform{}, 0, false);
    if (m.joints.empty()) fail("robot '" + u.getName() + "'", "no revolute, continuous or prismatic joint");
    if (m.joints.size() > 8) fail("robot '" + u.getName() + "'", std::to_string(m.joints.size()) + " moving joints (at most 8)");
    m.links = bodies;
    if (anyVisual) m.visuals = visuals;
    if (toolDepth > 0) {
      m.tool = toolT;
      m.hasTool = true;
    }
    std::string src = "URDF " + origin + " (imported: " + std::to_string(m.joints.size()) + " moving joints";
    if (m.hasTool) src += ", tool frame at link '" + toolLink + "'";
    if (!lumped.empty()) {
      src += ", fixed links lumped into their moving parents:";
      for (const auto& l : lumped) src += " " + l;
    }
    m.source = src + "; gravity -z, as URDF tools assume)";
    m.filePath = origin;
    m.compile();
    return m;
  }
};

// ---- export ----

std::string num(double v) {
  if (std::abs(v) < 1e-300) v = 0;
  std::ostringstream s;
  s << std::setprecision(17) << v;
  return s.str();
}
std::string vec(const Eigen::Vector3d& v) { return num(v.x()) + " " + num(v.y()) + " " + num(v.z()); }
std::string xmlEscape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}
std::string originXml(const math::Transform& T) {
  return "<origin xyz=\"" + vec(T.p) + "\" rpy=\"" + vec(math::rotationToRpy(T.R)) + "\"/>";
}
math::Transform motion(const Joint& j, double v) {
  if (j.revolute()) return math::Transform::rotation(math::axisAngle(j.axis, v));
  return math::Transform::translation(j.axis * v);
}
void inertialXml(std::ostream& o, const LinkInertia& l, const math::Transform& T) {
  const Eigen::Vector3d c = T * l.com;
  const Eigen::Matrix3d I = T.R * l.inertia * T.R.transpose();
  o << "    <inertial>\n      <origin xyz=\"" << vec(c) << "\" rpy=\"0 0 0\"/>\n      <mass value=\"" << num(l.mass)
    << "\"/>\n      <inertia ixx=\"" << num(I(0, 0)) << "\" ixy=\"" << num(I(0, 1)) << "\" ixz=\"" << num(I(0, 2)) << "\" iyy=\""
    << num(I(1, 1)) << "\" iyz=\"" << num(I(1, 2)) << "\" izz=\"" << num(I(2, 2)) << "\"/>\n    </inertial>\n";
}

}  // namespace

RobotModel importUrdfString(const std::string& xml, const std::string& origin) {
  urdf::ModelInterfaceSharedPtr u;
  {
    CollectMessages log;
    u = urdf::parseURDF(xml);
    if (!u)
      throw ModelError(origin, "",
                       "not a valid URDF: " + (log.messages.empty() ? std::string("urdfdom refused it") : log.messages));
  }
  Importer imp(*u, origin);
  return imp.run();
}

RobotModel importUrdfFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ModelError(path, "", "cannot open file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return importUrdfString(ss.str(), path);
}

std::string exportUrdf(const RobotModel& m, std::vector<std::string>* notes) {
  auto note = [&](const std::string& s) {
    if (notes) notes->push_back(s);
  };
  std::ostringstream o;
  const std::string name = m.name.empty() ? "robot" : m.name;
  o << "<?xml version=\"1.0\"?>\n<!-- " << xmlEscape(name) << ", exported by Tracking Workbench."
    << " Link k's frame is joint k's motion frame; SI units. -->\n<robot name=\"" << xmlEscape(name) << "\">\n";
  o << "  <link name=\"world\"/>\n  <joint name=\"base\" type=\"fixed\">\n    <parent link=\"world\"/>\n    <child link=\"base_link\"/>\n    "
    << originXml(m.base) << "\n  </joint>\n  <link name=\"base_link\">\n";
  if (!m.links.empty() && m.links[0].mass > 0) inertialXml(o, m.links[0], math::Transform{});
  o << "  </link>\n";
  std::string parent = "base_link";
  math::Transform prevPost;  // base link frame = frame 0
  bool accel = false, motor = false;
  for (int i = 0; i < m.dof(); ++i) {
    const Joint& j = m.joints[static_cast<std::size_t>(i)];
    const std::string link = "link_" + std::to_string(i + 1);
    const math::Transform orig = prevPost * j.pre * motion(j, j.offset);
    o << "  <joint name=\"" << xmlEscape(j.name) << "\" type=\"" << (j.revolute() ? "revolute" : "prismatic")
      << "\">\n    <parent link=\"" << parent << "\"/>\n    <child link=\"" << link << "\"/>\n    " << originXml(orig)
      << "\n    <axis xyz=\"" << vec(j.axis) << "\"/>\n    <limit lower=\"" << num(j.limits.min) << "\" upper=\""
      << num(j.limits.max) << "\" effort=\"0\" velocity=\"" << num(j.limits.velocity) << "\"/>\n";
    if (j.motor && (j.motor->viscousFriction > 0 || j.motor->coulombFriction > 0))
      o << "    <dynamics damping=\"" << num(j.motor->viscousFriction) << "\" friction=\"" << num(j.motor->coulombFriction)
        << "\"/>\n";
    o << "  </joint>\n  <link name=\"" << link << "\">\n";
    const LinkInertia& L = m.links.size() > static_cast<std::size_t>(i + 1) ? m.links[static_cast<std::size_t>(i + 1)]
                                                                            : LinkInertia{};
    inertialXml(o, L, j.post);
    o << "  </link>\n";
    accel = accel || j.limits.acceleration > 0;
    motor = motor || (j.motor && (j.motor->rotorInertia > 0 || j.motor->gearRatio != 1 || j.motor->stiffness > 0 ||
                                  j.motor->torqueConstant > 0 || j.motor->damping > 0));
    prevPost = j.post;
    parent = link;
  }
  const math::Transform flangeToTool = prevPost * (m.hasTool ? m.tool : math::Transform{});
  if (m.hasTool || !flangeToTool.p.isZero(0) || !flangeToTool.R.isIdentity(0)) {
    o << "  <joint name=\"tool\" type=\"fixed\">\n    <parent link=\"" << parent << "\"/>\n    <child link=\"tool0\"/>\n    "
      << originXml(flangeToTool) << "\n  </joint>\n  <link name=\"tool0\"/>\n";
  }
  o << "</robot>\n";
  if (accel) note("acceleration limits are not part of URDF: not exported");
  if (motor)
    note("motor data other than friction (rotor inertia, gear ratio, electrical, elasticity) is not part of URDF: not exported");
  if (!m.gravity.isApprox(Eigen::Vector3d(0, 0, -9.81), 1e-9))
    note("gravity (" + vec(m.gravity) + ") m/s^2 is not part of URDF; other tools assume -z 9.81");
  note("effort limits are not known to the workbench: written as 0");
  return o.str();
}

}  // namespace wb::model
