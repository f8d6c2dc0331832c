// SPDX-License-Identifier: Apache-2.0
#include "link/LinkFactory.hpp"

#include "link/MelfaLink.hpp"
#include "link/SimulatedLink.hpp"

namespace wb::link {

std::unique_ptr<RobotLink> makeLink(const std::string& spec, const model::RobotModel& m, const LinkOptions& o,
                                    std::string& error) {
  if (!(o.period > 0)) {
    error = "the period must be > 0";
    return nullptr;
  }
  if (spec == "sim" || spec == "simulated") {
    auto sim = std::make_unique<SimulatedLink>(m, o.period, o.simStart);
    for (const auto& r : o.simAxes)
      if (!sim->setAxisResponse(r, error)) return nullptr;
    return sim;
  }
  if (!o.simAxes.empty()) {
    error = "link '" + spec + "': identified axes drive only the simulated link";
    return nullptr;
  }
  const std::string prefix = "melfa://";
  if (spec.rfind(prefix, 0) == 0) {
    MelfaLinkConfig c;
    std::string why;
    if (!parseUdpAddress(spec.substr(prefix.size()), 10000, c.controller, why)) {
      error = "link '" + spec + "': " + why;
      return nullptr;
    }
    if (m.dof() > 8) {
      error = "link '" + spec + "': the MELFA packet carries at most 8 joints, " + m.name + " has " + std::to_string(m.dof());
      return nullptr;
    }
    c.dof = m.dof();
    c.period = o.period;
    c.lostAfter = o.lostAfter;
    c.openTimeout = o.openTimeout;
    return std::make_unique<MelfaLink>(c);
  }
  error = "unknown link '" + spec + "' (sim, or melfa://HOST[:PORT])";
  return nullptr;
}

}  // namespace wb::link
