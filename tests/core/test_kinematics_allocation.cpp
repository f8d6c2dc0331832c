// The hot kinematics calls (FK, Jacobians) must not touch the heap: counted here by
// replacing the global operator new.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "kinematics/ForwardKinematics.hpp"
#include "kinematics/Jacobian.hpp"
#include "model/RobotLoader.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

using namespace wb;

TEST(KinematicsAllocation, ForwardKinematicsAndJacobiansAllocateNothing) {
  for (const char* name : {"rv2f", "stanford", "puma560", "twolink"}) {
    const model::RobotModel m = model::loadRobot(name);
    kinematics::KinematicsWorkspace ws(m);
    Eigen::MatrixXd J(6, m.dof()), Ja(6, m.dof());
    Eigen::VectorXd q = Eigen::VectorXd::Constant(m.dof(), 0.4);
    const long before = g_allocations.load();
    double sink = 0;
    for (int k = 0; k < 1000; ++k) {
      q[0] = 0.001 * k;
      kinematics::forwardKinematics(m, q, ws);
      kinematics::geometricJacobian(m, ws, J);
      kinematics::analyticJacobian(m, ws, Ja);
      sink += J(0, 0) + Ja(5, 0) + ws.tool.p.x();
    }
    EXPECT_EQ(g_allocations.load() - before, 0) << name;
    EXPECT_TRUE(std::isfinite(sink));
  }
  // The counter itself works.
  const long before = g_allocations.load();
  static int* volatile keep = nullptr;  // volatile: the pair may not be elided
  keep = new int(3);
  delete keep;
  EXPECT_EQ(g_allocations.load() - before, 1);
}
