// SPDX-License-Identifier: Apache-2.0
#pragma once
// Fixed-step explicit integrators for any state-space system dx/dt = f(t, x), allocation-free
// after construction. `f` is any callable f(t, x, dx) writing dx (no virtual call per stage).
#include <Eigen/Core>
#include <string>

namespace wb::sim {

enum class Method { Euler, Ode3, Ode4, Ode5 };
/// "euler", "ode3" (Bogacki-Shampine), "ode4" (classic Runge-Kutta), "ode5" (Dormand-Prince).
const char* methodName(Method m);
/// Parse a name as above; false if unknown.
[[nodiscard]] bool parseMethod(const std::string& name, Method& out);
/// Derivative evaluations per step: 1, 3, 4, 6.
int stagesOf(Method m);
/// Order of accuracy: 1, 3, 4, 5.
int orderOf(Method m);

class Integrator {
 public:
  Integrator(Method method, int stateSize)
      : method_(method), k1_(stateSize), k2_(stateSize), k3_(stateSize), k4_(stateSize), k5_(stateSize), k6_(stateSize),
        xs_(stateSize) {}
  Method method() const { return method_; }

  /// Advance x by one step h from time t.
  template <class F>
  void step(F&& f, double t, double h, Eigen::Ref<Eigen::VectorXd> x) noexcept {
    switch (method_) {
      case Method::Euler:
        f(t, x, k1_);
        x += h * k1_;
        break;
      case Method::Ode3:  // Bogacki-Shampine, third-order solution
        f(t, x, k1_);
        xs_ = x + (h / 2) * k1_;
        f(t + h / 2, xs_, k2_);
        xs_ = x + (3 * h / 4) * k2_;
        f(t + 3 * h / 4, xs_, k3_);
        x += h * ((2.0 / 9) * k1_ + (1.0 / 3) * k2_ + (4.0 / 9) * k3_);
        break;
      case Method::Ode4:
        f(t, x, k1_);
        xs_ = x + (h / 2) * k1_;
        f(t + h / 2, xs_, k2_);
        xs_ = x + (h / 2) * k2_;
        f(t + h / 2, xs_, k3_);
        xs_ = x + h * k3_;
        f(t + h, xs_, k4_);
        x += (h / 6) * (k1_ + 2 * k2_ + 2 * k3_ + k4_);
        break;
      case Method::Ode5:  // Dormand-Prince, fifth-order solution
        f(t, x, k1_);
        xs_ = x + h * (1.0 / 5) * k1_;
        f(t + h / 5, xs_, k2_);
        xs_ = x + h * ((3.0 / 40) * k1_ + (9.0 / 40) * k2_);
        f(t + 3 * h / 10, xs_, k3_);
        xs_ = x + h * ((44.0 / 45) * k1_ - (56.0 / 15) * k2_ + (32.0 / 9) * k3_);
        f(t + 4 * h / 5, xs_, k4_);
        xs_ = x + h * ((19372.0 / 6561) * k1_ - (25360.0 / 2187) * k2_ + (64448.0 / 6561) * k3_ - (212.0 / 729) * k4_);
        f(t + 8 * h / 9, xs_, k5_);
        xs_ = x + h * ((9017.0 / 3168) * k1_ - (355.0 / 33) * k2_ + (46732.0 / 5247) * k3_ + (49.0 / 176) * k4_ -
                       (5103.0 / 18656) * k5_);
        f(t + h, xs_, k6_);
        x += h * ((35.0 / 384) * k1_ + (500.0 / 1113) * k3_ + (125.0 / 192) * k4_ - (2187.0 / 6784) * k5_ + (11.0 / 84) * k6_);
        break;
    }
  }

 private:
  Method method_;
  Eigen::VectorXd k1_, k2_, k3_, k4_, k5_, k6_, xs_;
};

}  // namespace wb::sim
