// SPDX-License-Identifier: Apache-2.0
#include "sim/Integrator.hpp"

namespace wb::sim {

const char* methodName(Method m) {
  switch (m) {
    case Method::Euler: return "euler";
    case Method::Ode3: return "ode3";
    case Method::Ode4: return "ode4";
    case Method::Ode5: return "ode5";
  }
  return "?";
}

bool parseMethod(const std::string& name, Method& out) {
  for (Method m : {Method::Euler, Method::Ode3, Method::Ode4, Method::Ode5})
    if (name == methodName(m)) {
      out = m;
      return true;
    }
  return false;
}

int stagesOf(Method m) {
  switch (m) {
    case Method::Euler: return 1;
    case Method::Ode3: return 3;
    case Method::Ode4: return 4;
    case Method::Ode5: return 6;
  }
  return 0;
}

int orderOf(Method m) {
  switch (m) {
    case Method::Euler: return 1;
    case Method::Ode3: return 3;
    case Method::Ode4: return 4;
    case Method::Ode5: return 5;
  }
  return 0;
}

}  // namespace wb::sim
