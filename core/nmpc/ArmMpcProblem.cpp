// SPDX-License-Identifier: Apache-2.0
#include "nmpc/ArmMpcProblem.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "dynamics/ForwardDynamics.hpp"
#include "dynamics/MassMatrix.hpp"

namespace wb::nmpc {

ArmMpcProblem::ArmMpcProblem(const model::RobotModel& m, const ArmMpcOptions& opt, std::vector<JointBox> boxes,
                             std::vector<Sphere> spheres)
    : m_(m), opt_(opt), n_(m.dof()), N_(opt.steps), sub_(1), hs_(opt.step), boxes_(std::move(boxes)),
      spheres_(std::move(spheres)), arm_(m, opt.linkRadius), dws_(m) {
  if (opt.steps < 1) throw std::invalid_argument("MPC: the horizon needs at least 1 step");
  if (!(opt.step > 0) || !(opt.maxSubstep > 0)) throw std::invalid_argument("MPC: the step and substep must be > 0 s");
  const ArmMpcWeights& w = opt.weights;
  if (!(w.tracking >= 0 && w.velocity >= 0 && w.effort > 0 && w.torqueEffort > 0 && w.terminal >= 0 &&
        w.velocityLimit >= 0 && w.velocityLimitShare > 0 && w.box >= 0 && w.sphere >= 0))
    throw std::invalid_argument("MPC: the weights must be >= 0, the effort weights and the velocity-limit share > 0");
  if (opt.control == ArmControl::Torque && !(opt.pdBandwidth > 0))
    throw std::invalid_argument("MPC: the torque effort's bandwidth must be > 0 rad/s");
  const CostWeights& o = opt.obstacles;
  if (o.sphere < 0 || o.sphereMargin <= 0 || o.box < 0 || o.boxMargin <= 0)
    throw std::invalid_argument("MPC: the sphere and box weights must be >= 0 and the margins > 0");
  for (const auto& b : boxes_)
    if (b.centre.size() != n_ || b.halfSize.size() != n_ || (b.halfSize.array() < 0).any() || !b.centre.allFinite())
      throw std::invalid_argument("MPC: every joint-space box needs " + std::to_string(n_) + " centre values and " +
                                  std::to_string(n_) + " half-sizes >= 0 (rad)");
  for (const auto& s : spheres_)
    if (!s.centre.allFinite() || !(s.radius > 0))
      throw std::invalid_argument("MPC: every sphere needs a finite centre (m) and a radius > 0 (m)");
  activeSpheres_ = static_cast<int>(spheres_.size());
  if (opt.sphereCapacity > activeSpheres_) spheres_.resize(static_cast<std::size_t>(opt.sphereCapacity));
  sub_ = std::max(1, static_cast<int>(std::ceil(opt.step / opt.maxSubstep - 1e-9)));
  hs_ = opt.step / sub_;

  wn2_.resize(n_), damp_.resize(n_), effortScale_.resize(n_), vmax_.resize(n_);
  Eigen::MatrixXd M(n_, n_);
  if (opt.control == ArmControl::Torque) {
    dynamics::massMatrix(m, m.readyPose(), dws_.dyn, M);
    if (opt.dynamics.motors) dynamics::addReflectedInertia(m, M);
  }
  for (int i = 0; i < n_; ++i) {
    const model::Servo s = m.joints[static_cast<std::size_t>(i)].servoOrDefault();
    wn2_[i] = s.naturalFrequency * s.naturalFrequency;
    damp_[i] = 2 * s.damping * s.naturalFrequency;
    effortScale_[i] = opt.control == ArmControl::Torque ? 1.0 / (opt.pdBandwidth * opt.pdBandwidth * M(i, i)) : 1.0;
    const double v = m.joints[static_cast<std::size_t>(i)].limits.velocity;
    vmax_[i] = v > 0 ? w.velocityLimitShare * v : std::numeric_limits<double>::infinity();
  }
  q_ = qx_ = qd_ = qdd_ = rdd_ = grad_ = Eigen::VectorXd::Zero(n_);
  const int pairs = static_cast<int>(spheres_.size()) * arm_.count();
  clear_ = Eigen::VectorXd::Zero(pairs);
  A_ = As_ = tmpA_ = Eigen::MatrixXd::Zero(2 * n_, 2 * n_);
  B_ = Bs_ = tmpB_ = Eigen::MatrixXd::Zero(2 * n_, n_);
  Aq_ = Av_ = Au_ = Eigen::MatrixXd::Zero(n_, n_);
  r_.assign(static_cast<std::size_t>(N_ + 1), Eigen::VectorXd::Zero(n_));
  rd_ = ur_ = r_;
  sizeScratch(2 * n_, n_);
  if (opt.control == ArmControl::ServoTarget) {  // linear: one Jacobian for every step
    servoA_ = Eigen::MatrixXd::Identity(2 * n_, 2 * n_);
    servoB_ = Eigen::MatrixXd::Zero(2 * n_, n_);
    Aq_ = (-wn2_).asDiagonal();
    Av_ = (-damp_).asDiagonal();
    Au_ = wn2_.asDiagonal();
    for (int s = 0; s < sub_; ++s) chainSubstep(servoA_, servoB_);
  }
}

void ArmMpcProblem::chainSubstep(Eigen::MatrixXd& A, Eigen::MatrixXd& B) noexcept {
  // The substep's Jacobian from qdd's (Aq_, Av_, Au_): v' = v + hs a, q' = q + hs v'.
  As_.setIdentity();
  As_.block(n_, 0, n_, n_) = hs_ * Aq_;
  As_.block(n_, n_, n_, n_) += hs_ * Av_;
  As_.block(0, 0, n_, n_) += hs_ * As_.block(n_, 0, n_, n_);
  As_.block(0, n_, n_, n_) = hs_ * As_.block(n_, n_, n_, n_);
  Bs_.bottomRows(n_) = hs_ * Au_;
  Bs_.topRows(n_) = hs_ * Bs_.bottomRows(n_);
  tmpA_.noalias() = As_ * A;
  A = tmpA_;
  tmpB_.noalias() = As_ * B;
  B = tmpB_ + Bs_;
}

void ArmMpcProblem::setReference(const trajectory::JointTrajectory& ref, double t) noexcept {
  for (int k = 0; k <= N_; ++k) {
    const auto i = static_cast<std::size_t>(k);
    ref.evaluate(t + k * opt_.step, r_[i], rd_[i], rdd_);
    if (opt_.control == ArmControl::ServoTarget)
      ur_[i] = r_[i] + (damp_.cwiseProduct(rd_[i]) + rdd_).cwiseQuotient(wn2_);
    else
      dynamics::inverseDynamicsFull(m_, r_[i], rd_[i], rdd_, opt_.dynamics, dws_.dyn, ur_[i]);
  }
}

int ArmMpcProblem::setSpheres(const Sphere* spheres, int count) noexcept {
  activeSpheres_ = 0;
  for (int i = 0; i < count && activeSpheres_ < static_cast<int>(spheres_.size()); ++i)
    if (spheres[i].centre.allFinite() && spheres[i].radius > 0 && std::isfinite(spheres[i].radius))
      spheres_[static_cast<std::size_t>(activeSpheres_++)] = spheres[i];
  return activeSpheres_;
}

void ArmMpcProblem::acceleration(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& u,
                                 Eigen::VectorXd& qdd) noexcept {
  if (opt_.control == ArmControl::ServoTarget) {
    qdd = wn2_.cwiseProduct(u - q) - damp_.cwiseProduct(qd);
    return;
  }
  // A non-positive inertia (a model outside its range) coasts rather than fails.
  if (!dynamics::forwardDynamics(m_, q, qd, u, opt_.dynamics, dws_.dyn, qdd)) qdd.setZero();
}

void ArmMpcProblem::dynamics(int, const Eigen::VectorXd& x, const Eigen::VectorXd& u, Eigen::VectorXd& next) noexcept {
  q_ = x.head(n_);
  qd_ = x.tail(n_);
  for (int s = 0; s < sub_; ++s) {
    acceleration(q_, qd_, u, qdd_);
    qd_ += hs_ * qdd_;
    q_ += hs_ * qd_;
  }
  next.head(n_) = q_;
  next.tail(n_) = qd_;
}

void ArmMpcProblem::dynamicsDerivatives(int, const Eigen::VectorXd& x, const Eigen::VectorXd& u, Eigen::MatrixXd& fx,
                                        Eigen::MatrixXd& fu) noexcept {
  if (opt_.control == ArmControl::ServoTarget) {
    fx = servoA_;
    fu = servoB_;
    return;
  }
  q_ = x.head(n_);
  qd_ = x.tail(n_);
  A_.setIdentity();
  B_.setZero();
  for (int s = 0; s < sub_; ++s) {
    if (!dynamics::forwardDynamicsDerivatives(m_, q_, qd_, u, opt_.dynamics, dws_, qdd_, Aq_, Av_, Au_))
      qdd_.setZero(), Aq_.setZero(), Av_.setZero(), Au_.setZero();
    chainSubstep(A_, B_);
    qd_ += hs_ * qdd_;
    q_ += hs_ * qd_;
  }
  fx = A_;
  fu = B_;
}

void ArmMpcProblem::addResidual(double rho, const Eigen::VectorXd& grad, double scale, Eigen::VectorXd* lx,
                                Eigen::MatrixXd* lxx) noexcept {
  if (!lx) return;
  lx->head(n_) += (2 * scale * rho) * grad;
  lxx->topLeftCorner(n_, n_).noalias() += (2 * scale) * grad * grad.transpose();
}

double ArmMpcProblem::obstacleTerms(const Eigen::VectorXd& q, double scale, Eigen::VectorXd* lx, Eigen::MatrixXd* lxx) noexcept {
  const CostWeights& w = opt_.obstacles;
  const double boxScale = scale * opt_.weights.box, sphereScale = scale * opt_.weights.sphere;
  double cost = 0;
  for (const auto& b : boxes_) {
    double rho = 0;
    if (w.boxTerm == BoxTerm::Compact) {
      rho = std::sqrt(w.box * compactBoxBump(b, q, w.boxMargin));
      if (rho <= 0) continue;
      for (int j = 0; j < n_; ++j) {  // rho = sqrt(w) prod (1 - u_j^2)^(3/2), u_j = (q_j - c_j) / (r_j + m)
        const double s = b.halfSize[j] + w.boxMargin, u = (q[j] - b.centre[j]) / s;
        grad_[j] = rho * (-3 * u / (s * (1 - u * u)));
      }
    } else {
      const PenaltyWeights& pw = w.penalty;
      double prod = 1;
      for (int j = 0; j < n_; ++j)
        prod *= std::atan(pw.obstacleEdge * (q[j] - (b.centre[j] - b.halfSize[j]))) -
                std::atan(pw.obstacleEdge * (q[j] - (b.centre[j] + b.halfSize[j])));
      rho = std::sqrt(pw.obstacle * std::max(prod, 0.0));
      if (rho <= 0) continue;
      for (int j = 0; j < n_; ++j) {  // d rho / d q_j = rho / (2 phi_j) d phi_j
        const double lo = pw.obstacleEdge * (q[j] - (b.centre[j] - b.halfSize[j]));
        const double hi = pw.obstacleEdge * (q[j] - (b.centre[j] + b.halfSize[j]));
        const double phi = std::atan(lo) - std::atan(hi);
        const double dphi = pw.obstacleEdge * (1 / (1 + lo * lo) - 1 / (1 + hi * hi));
        grad_[j] = phi > 0 ? rho * dphi / (2 * phi) : 0.0;
      }
    }
    cost += boxScale * rho * rho;
    addResidual(rho, grad_, boxScale, lx, lxx);
  }
  if (activeSpheres_ == 0 || w.sphere <= 0) return cost;
  const int segs = arm_.count();
  arm_.update(q);
  bool near = false;
  for (int s = 0; s < activeSpheres_; ++s)
    for (int i = 0; i < segs; ++i) {
      const double c = arm_.clearance(spheres_[static_cast<std::size_t>(s)], i);
      clear_[s * segs + i] = c;
      near = near || c < w.sphereMargin;
    }
  if (!near) return cost;
  const double sw = std::sqrt(w.sphere);
  for (int p = 0; p < activeSpheres_ * segs; ++p) {
    const double v = 1.0 - clear_[p] / w.sphereMargin;
    if (v <= 0) continue;
    const double rho = sw * v * std::sqrt(v);  // squared: w_s v^3
    cost += sphereScale * rho * rho;
    if (lx) {
      arm_.clearanceGradient(spheres_[static_cast<std::size_t>(p / segs)], p % segs, grad_);
      grad_ *= -1.5 * sw * std::sqrt(v) / w.sphereMargin;
      addResidual(rho, grad_, sphereScale, lx, lxx);
    }
  }
  return cost;
}

double ArmMpcProblem::obstacleCost(const Eigen::VectorXd& q) noexcept { return obstacleTerms(q, 1.0, nullptr, nullptr); }

double ArmMpcProblem::stateCost(const Eigen::VectorXd& x, int k, double scale, Eigen::VectorXd* lx,
                                Eigen::MatrixXd* lxx) noexcept {
  const ArmMpcWeights& w = opt_.weights;
  const auto i = static_cast<std::size_t>(k);
  const double wt = scale * w.tracking, wv = scale * w.velocity;
  double cost = wt * (x.head(n_) - r_[i]).squaredNorm() + wv * (x.tail(n_) - rd_[i]).squaredNorm();
  if (lx) {
    lx->head(n_) = (2 * wt) * (x.head(n_) - r_[i]);
    lx->tail(n_) = (2 * wv) * (x.tail(n_) - rd_[i]);
    lxx->setZero();
    lxx->diagonal().head(n_).setConstant(2 * wt);
    lxx->diagonal().tail(n_).setConstant(2 * wv);
  }
  const double base = 1.0 / N_;  // obstacles and limits keep their weight in the last state
  for (int j = 0; j < n_; ++j) {
    const double excess = std::abs(x[n_ + j]) - vmax_[j];
    if (!(excess > 0)) continue;
    cost += base * w.velocityLimit * excess * excess;
    if (lx) {
      (*lx)[n_ + j] += 2 * base * w.velocityLimit * excess * (x[n_ + j] > 0 ? 1.0 : -1.0);
      (*lxx)(n_ + j, n_ + j) += 2 * base * w.velocityLimit;
    }
  }
  qx_ = x.head(n_);
  return cost + obstacleTerms(qx_, base, lx, lxx);
}

double ArmMpcProblem::runningCost(int k, const Eigen::VectorXd& x, const Eigen::VectorXd& u, Eigen::VectorXd* lx,
                                  Eigen::VectorXd* lu, Eigen::MatrixXd* lxx, Eigen::MatrixXd* luu,
                                  Eigen::MatrixXd* lux) noexcept {
  const double scale = 1.0 / N_;
  double cost = stateCost(x, k, scale, lx, lxx);
  const auto i = static_cast<std::size_t>(k);
  const double wu = scale * (opt_.control == ArmControl::Torque ? opt_.weights.torqueEffort : opt_.weights.effort);
  grad_ = effortScale_.cwiseProduct(u - ur_[i]);
  cost += wu * grad_.squaredNorm();
  if (lu) {
    *lu = (2 * wu) * effortScale_.cwiseProduct(grad_);
    luu->setZero();
    luu->diagonal() = (2 * wu) * effortScale_.cwiseAbs2();
    lux->setZero();
  }
  // A servo target is a configuration the arm is sent towards, ahead of where it is: the
  // obstacle terms weigh it too (as the NMPC weighs its held target), which sees an obstacle
  // a short horizon's states would reach too late.
  if (opt_.control == ArmControl::ServoTarget) cost += obstacleTerms(u, scale, lu, luu);
  return cost;
}

double ArmMpcProblem::terminalCost(const Eigen::VectorXd& x, Eigen::VectorXd* lx, Eigen::MatrixXd* lxx) noexcept {
  return stateCost(x, N_, opt_.weights.terminal / N_, lx, lxx);
}

}  // namespace wb::nmpc
