// SPDX-License-Identifier: Apache-2.0
// melfa-sim: a MELFA controller in real-time external control (Mxt) mode, emulated on a
// UDP port with the workbench's simulated arm, and faults injected on request.
#include <CLI/CLI.hpp>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <deque>
#include <iostream>
#include <nlohmann/json.hpp>
#include <thread>

#include <sched.h>
#include <sys/mman.h>

#include "FaultInjector.hpp"
#include "link/ControllerEmulator.hpp"
#include "link/MelfaPacket.hpp"
#include "link/UdpSocket.hpp"
#include "model/ModelError.hpp"
#include "model/RobotLoader.hpp"

using namespace wb;

namespace {
volatile std::sig_atomic_t gStop = 0;
void onSignal(int) { gStop = 1; }

double nowS() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

struct Pending {
  double at;
  std::vector<std::uint8_t> bytes;
};

struct Counters {
  std::uint64_t requests = 0, replies = 0, malformed = 0, foreign = 0, rejected = 0, sessions = 0, ends = 0, silences = 0;
};

const char* kHelp = R"(Emulates a Mitsubishi MELFA CR750/CR800 controller running real-time external
control (Mxt, joint mode) on a UDP port, so the workbench's MELFA link can be used and
tested without hardware. Protocol: 196-byte little-endian packets (docs/MELFA-PROTOCOL.md); the reply
to each packet carries the arm's joints (SendType JOINT), the request's CCount, and TCount =
exchanges the PC missed (gaps in its CCount).

Like the real controller it refuses a MOVE whose target is outside the joint limits, steps
further than speed limit x period from the previous target, or is not finite, and a packet
that does not decode; the previous target is kept and the reply's `reserve` field (offset 6,
0 on a real controller) says why: 1 outside limits, 2 step too large, 3 not finite,
4 malformed packet.

The servo monitor: each reply fills the three extra slots (RecvType1..3) with the types asked
for: JOINT / POSE / PULSE the target, FJOINT / FPOSE / FPULSE the target after the Mxt
filter (--filter-ms), FB_JOINT / FB_POSE / FB_PULSE the measured arm, CMDCUR / FBKCUR the
commanded and delivered torque in % of the axis's simulated rating. Pulses use the robot
file's encoder counts per turn and gear ratio (one 26-bit wrap per motor turn when absent).
The I/O fields answer from 256 input and 256 output bits: SendIOType OUTPUT writes IoData
under BitMask at BitTop; the reply's SendIOType and IoData carry the 16 bits at BitTop of
what RecvIOType asked for. Inputs 0 servo on, 1 operation enabled, 2 part present (toggles
every 2 s), 3 door closed; inputs 16..31 are outputs 0..15 looped back.

The first peer to send is the session's PC; packets from any other
address are ignored until that peer sends END or falls silent for --watchdog-ms: then, as a
controller's communication watchdog does, the arm holds where it is and the session closes,
so the next PC (a restarted workbench) can take over. Each request moves the arm on by one
period.

Faults (applied to replies, seeded by --seed): --loss, --burst-loss, --delay-ms,
--jitter-ms, --corrupt (wrong size, bad Command, bad type, NaN, or a joint jumping by >= 1
rad), --duplicate, --reorder, --stop-after. On SIGINT/SIGTERM it prints its counters (JSON
with --json) and exits 0. On start it prints "melfa-sim: listening on ADDRESS:PORT"; it runs
with real-time scheduling (SCHED_FIFO) and locked memory where permitted, as a controller
answers every period however busy the PC is, and says ", real-time" on that line then.)";
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{kHelp, "melfa-sim"};
  app.set_version_flag("--version", "melfa-sim " WB_VERSION);
  std::string bind = "127.0.0.1";
  int port = 10000;
  std::string robotName = "rv2f";
  double periodMs = 3.5;
  bool json = false;
  double filterMs = 10;
  melfasim::FaultConfig f;
  app.add_option("--bind", bind, "address to listen on")->capture_default_str();
  app.add_option("--port", port, "UDP port (0: any free port, printed at start)")
      ->capture_default_str()
      ->check(CLI::Range(0, 65535));
  app.add_option("--robot", robotName, "robot name or file (its joint limits and dynamics)")->capture_default_str();
  app.add_option("--period-ms", periodMs, "control period: 3.5 (CR800-R/D) or 7.11 (CR750, CR800-Q)")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 1000.0));
  app.add_option("--filter-ms", filterMs, "the Mxt command filter reported as FJOINT/FPULSE/FPOSE (0: none)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1000.0));
  app.add_option("--loss", f.loss, "probability a reply is dropped")->check(CLI::Range(0.0, 1.0));
  app.add_option("--burst-loss", f.burstLoss, "drop N consecutive replies once, from exchange --burst-at")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--burst-at", f.burstAt, "exchange where the burst starts")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--delay-ms", f.delayMs, "delay every reply by this many ms")->check(CLI::Range(0.0, 10000.0));
  app.add_option("--jitter-ms", f.jitterMs, "add a uniform random 0..J ms to each reply's delay")
      ->check(CLI::Range(0.0, 10000.0));
  app.add_option("--corrupt", f.corrupt, "probability a reply is corrupted")->check(CLI::Range(0.0, 1.0));
  app.add_option("--duplicate", f.duplicate, "probability a reply is sent twice")->check(CLI::Range(0.0, 1.0));
  app.add_option("--reorder", f.reorder, "probability a reply is held back and sent after the next")->check(CLI::Range(0.0, 1.0));
  app.add_option("--stop-after", f.stopAfter, "stop answering after N exchanges (the controller goes away)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--seed", f.seed, "random seed of the faults")->capture_default_str();
  app.add_flag("--json", json, "counters as JSON on exit");
  double watchdogMs = 100;
  app.add_option("--watchdog-ms", watchdogMs, "silence of the session's PC that holds the arm and ends the session")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 600000.0));
  bool verbose = false;
  app.add_flag("--verbose", verbose, "say on stderr why each refused or malformed request was refused");
  CLI11_PARSE(app, argc, argv);

  std::unique_ptr<model::RobotModel> robot;
  try {
    robot = std::make_unique<model::RobotModel>(model::loadRobot(robotName));
  } catch (const std::exception& e) {
    std::cerr << "melfa-sim: " << e.what() << "\n";
    return 2;
  }
  if (robot->dof() > 8) {
    std::cerr << "melfa-sim: " << robot->name << " has " << robot->dof() << " joints; the packet carries at most 8\n";
    return 2;
  }
  link::UdpAddress local;
  std::string err;
  if (!link::parseUdpAddress(bind + ":" + std::to_string(port), 10000, local, err)) {
    std::cerr << "melfa-sim: --bind: " << err << "\n";
    return 2;
  }
  link::UdpSocket sock;
  if (!sock.open(local, err)) {
    std::cerr << "melfa-sim: " << err << "\n";
    return 2;
  }
  const double period = periodMs * 1e-3;
  link::ControllerEmulator ctrl(*robot, period);
  ctrl.setCommandFilter(filterMs * 1e-3);
  melfasim::FaultInjector faults(f);
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  // A controller answers every period whatever else the PC runs: real-time scheduling and
  // locked memory when permitted (as root), so a busy desktop cannot hold the replies back
  // past the workbench's watchdog (as a normal process it once answered nothing for 100 ms).
  sched_param rt{};
  rt.sched_priority = 70;
  const bool realtime = sched_setscheduler(0, SCHED_FIFO, &rt) == 0;
  if (realtime) mlockall(MCL_CURRENT | MCL_FUTURE);
  std::cout << "melfa-sim: listening on " << sock.localAddress().toString() << " (robot " << robot->name << ", period "
            << periodMs << " ms" << (realtime ? ", real-time" : "") << ")" << std::endl;

  Counters c;
  std::deque<Pending> out;             // replies waiting for their send time
  std::vector<std::uint8_t> heldBack;  // a reordered reply, sent after the next one
  bool havePeer = false;
  link::UdpAddress peer;
  std::uint32_t lastCCount = 0;
  std::uint16_t tCount = 0;
  long exchanges = 0;
  double lastRequestAt = 0;
  std::uint8_t buf[2048];

  while (!gStop) {
    // Send what is due.
    const double now = nowS();
    while (!out.empty() && out.front().at <= now) {
      sock.sendTo(peer, out.front().bytes.data(), out.front().bytes.size());
      ++c.replies;
      out.pop_front();
    }
    double wait = 0.05;
    if (!out.empty()) wait = std::max(0.0, out.front().at - now);
    link::UdpAddress from;
    const long n = sock.receiveFrom(buf, sizeof buf, from, static_cast<std::int64_t>(std::min(wait, 0.01) * 1e9));
    // Silence is judged only when nothing arrived: a request that has just come in after a
    // long wait (this process kept off the CPU) is an answer, not silence.
    if (n <= 0 && havePeer && out.empty() && nowS() - lastRequestAt > watchdogMs * 1e-3) {
      // The PC went away without END (killed, unplugged): no new target, the arm holds.
      ++c.silences;
      std::cerr << "melfa-sim: watchdog: no request from " << peer.toString() << " for " << watchdogMs
                << " ms after " << exchanges << " exchanges; the arm holds, the session is closed" << std::endl;
      havePeer = false;
    }
    if (n == 0 || n == -1) continue;
    if (havePeer && from != peer) {
      ++c.foreign;
      continue;
    }
    if (!havePeer) {
      havePeer = true;
      peer = from;
      ++c.sessions;
      lastCCount = 0;
      std::cerr << "melfa-sim: session with " << peer.toString() << "\n";
    }
    ++c.requests;
    ++exchanges;
    lastRequestAt = nowS();
    link::MelfaPacket req, rep;
    const auto st = link::decode(buf, n < 0 ? 0 : static_cast<std::size_t>(n), req);
    std::uint16_t status = link::kTargetAccepted;
    if (st != link::DecodeStatus::Ok) {
      ++c.malformed;
      status = link::kPacketMalformed;
    } else {
      if (lastCCount != 0 && req.cCount - lastCCount > 1)
        tCount = static_cast<std::uint16_t>(tCount + (req.cCount - lastCCount - 1));
      lastCCount = req.cCount;
      if (req.command == link::melfa::kMove) {
        if (req.sendType != link::melfa::kJoint) {
          status = link::kPacketMalformed;  // this emulator runs Mxt in joint mode
        } else {
          link::Joints target{};
          for (int i = 0; i < robot->dof(); ++i) target[static_cast<std::size_t>(i)] = req.dat.joint(i);
          status = ctrl.setTarget(target);
        }
      } else if (req.command == link::melfa::kEnd) {
        ++c.ends;
      }
    }
    if (status != link::kTargetAccepted) {
      ++c.rejected;
      if (verbose)
        std::cerr << "melfa-sim: exchange " << exchanges << ": "
                  << (st != link::DecodeStatus::Ok ? std::string("malformed request: ") + link::decodeStatusText(st)
                                                   : std::string("target refused, status ") + std::to_string(status))
                  << "\n";
    }
    ctrl.advance();  // the controller's period passes with every exchange
    rep.command = st == link::DecodeStatus::Ok ? req.command : static_cast<std::uint16_t>(link::melfa::kNull);
    rep.sendType = link::melfa::kJoint;
    rep.recvType = link::melfa::kJoint;
    rep.reserve = status;
    const auto q = ctrl.q();
    for (int i = 0; i < robot->dof(); ++i) rep.dat.setJoint(i, static_cast<float>(q[i]));
    if (st == link::DecodeStatus::Ok) ctrl.answerMonitor(req, rep);
    rep.tCount = tCount;
    rep.cCount = st == link::DecodeStatus::Ok ? req.cCount : lastCCount;
    const bool endSession = st == link::DecodeStatus::Ok && req.command == link::melfa::kEnd;

    if (faults.stopped(exchanges)) {
      if (endSession) havePeer = false;
      continue;
    }
    if (faults.drop(exchanges)) continue;
    std::vector<std::uint8_t> bytes(link::melfa::kPacketSize);
    link::encode(rep, bytes.data());
    faults.corrupt(bytes);
    const double at = nowS() + faults.delay();
    if (faults.reorder() && heldBack.empty()) {
      heldBack = bytes;
    } else {
      out.push_back({at, bytes});
      if (faults.duplicate()) out.push_back({at, bytes});
      if (!heldBack.empty()) {
        out.push_back({at, heldBack});
        heldBack.clear();
      }
    }
    std::stable_sort(out.begin(), out.end(), [](const Pending& a, const Pending& b) { return a.at < b.at; });
    if (endSession) {
      std::cerr << "melfa-sim: END from " << peer.toString() << "\n";
      // Flush this session's replies before another PC may take over.
      for (auto& p : out) sock.sendTo(peer, p.bytes.data(), p.bytes.size()), ++c.replies;
      out.clear();
      havePeer = false;
    }
  }

  const auto& fc = faults.counters();
  if (json) {
    std::cout << nlohmann::json{{"requests", c.requests},    {"replies", c.replies},
                                {"malformed", c.malformed},  {"foreign", c.foreign},
                                {"rejected", c.rejected},    {"rejected_targets", ctrl.rejectedTargets()},
                                {"sessions", c.sessions},    {"ends", c.ends},
                                {"silences", c.silences},
                                {"dropped", fc.dropped},     {"burst_dropped", fc.burstDropped},
                                {"corrupted", fc.corrupted}, {"duplicated", fc.duplicated},
                                {"reordered", fc.reordered}, {"delayed", fc.delayed}}
                     .dump()
              << std::endl;
  } else {
    std::cout << "melfa-sim: " << c.requests << " requests, " << c.replies << " replies, " << c.rejected << " rejected, "
              << c.malformed << " malformed, " << c.foreign << " foreign, " << c.silences << " silences; faults: " << fc.dropped << " dropped, "
              << fc.burstDropped << " burst-dropped, " << fc.corrupted << " corrupted, " << fc.duplicated << " duplicated, "
              << fc.reordered << " reordered, " << fc.delayed << " delayed" << std::endl;
  }
  return 0;
}
