// SPDX-License-Identifier: Apache-2.0
#include "record/CsvRecorder.hpp"
#include "util/NumberText.hpp"

#include <cerrno>
#include <charconv>
#include <cstring>
#include <ctime>
#include <fstream>
#include <nlohmann/json.hpp>

#include "kinematics/ForwardKinematics.hpp"
#include "math/Rotation.hpp"
#include "model/RobotLoader.hpp"

namespace wb::record {

namespace {
std::string utcNow() {
  char stamp[32];
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return stamp;
}
using util::appendInt;
using util::appendNumber;
}  // namespace

CsvRecorder::CsvRecorder() = default;
CsvRecorder::~CsvRecorder() {
  // A destructor must not throw: the sidecar is best effort (its JSON refuses a path or name
  // that is not UTF-8), and the CSV is flushed and closed before it is written.
  try {
    close("the recorder was destroyed");
  } catch (...) {
  }
}

std::string CsvRecorder::header(int dof, bool pose) {
  std::string h = "t_s,engine_t_s";
  const char* groups[][2] = {{"q", "rad"}, {"q_ref", "rad"}, {"q_cmd", "rad"}, {"qd", "rad_per_s"}};
  for (const auto& g : groups)
    for (int i = 1; i <= dof; ++i) h += std::string(",") + g[0] + std::to_string(i) + "_" + g[1];
  static const char* poseColumns[][2] = {{"x", "m"}, {"y", "m"}, {"z", "m"}, {"roll", "rad"}, {"pitch", "rad"}, {"yaw", "rad"}};
  if (pose)
    for (const char* which : {"_cmd", ""})
      for (const auto& c : poseColumns) h += std::string(",") + c[0] + which + "_" + c[1];
  h += ",stop_code,flags,wake_latency_us,compute_us,cycle";
  return h;
}

bool CsvRecorder::open(const std::string& path, const RunInfo& info, std::string& error) {
  close("switched to another recording");
  model_ = info.model;
  poseNote_.clear();
  if (!model_) {
    try {
      model_ = std::make_shared<const model::RobotModel>(model::loadRobot(info.robot));
    } catch (const std::exception& e) {
      poseNote_ = std::string("no tool pose: ") + e.what();
    }
  }
  if (model_ && model_->dof() != info.dof) {
    poseNote_ = "no tool pose: the robot '" + model_->name + "' has " + std::to_string(model_->dof()) +
                " joints, the recording " + std::to_string(info.dof);
    model_.reset();
  }
  ws_ = model_ ? std::make_unique<kinematics::KinematicsWorkspace>(*model_) : nullptr;
  joints_ = Eigen::VectorXd::Zero(info.dof);

  f_ = std::fopen(path.c_str(), "w");
  if (!f_) {
    error = path + ": cannot create the recording: " + std::strerror(errno);
    return false;
  }
  path_ = path;
  info_ = info;
  dof_ = info.dof;
  rows_ = 0;
  lastStop_ = engine::StopReason::None;
  startStamp_ = utcNow();
  buffer_ = header(dof_, model_ != nullptr) + "\n";
  flush();
  if (!writeSidecar(nullptr)) {
    error = path + ".json: cannot create the sidecar";
    std::fclose(f_);
    f_ = nullptr;
    return false;
  }
  return true;
}

bool CsvRecorder::writeSidecar(const std::string* endReason) const {
  nlohmann::json stops = nlohmann::json::object();
  for (int r = 0; r <= static_cast<int>(engine::kLastStopReason); ++r)
    stops[std::to_string(r)] = engine::stopReasonName(static_cast<engine::StopReason>(r));
  nlohmann::json side = {{"format", "wb-recording/2"},
                         {"csv", path_},
                         {"robot", info_.robot},
                         {"link", info_.link},
                         {"controller", info_.controller},
                         {"period_s", info_.period},
                         {"dof", info_.dof},
                         {"start_time_utc", startStamp_},
                         {"version", "Tracking Workbench " WB_VERSION},
                         {"columns", header(dof_, model_ != nullptr)},
                         {"units",
                          {{"t", "s since the recording started"},
                           {"engine_t", "s on the engine's clock (since its run started)"},
                           {"q, q_ref, q_cmd", "rad (m for prismatic joints)"},
                           {"qd", "rad/s"},
                           {"x, y, z", "m, the tool in the base frame"},
                           {"roll, pitch, yaw", "rad, R = Rz(yaw) Ry(pitch) Rx(roll); _cmd from q_cmd, the others from q"},
                           {"wake_latency, compute", "us"}}},
                         {"tool_pose", model_ != nullptr},
                         {"stop_codes", stops},
                         {"flags",
                          "bits: 1 feedback ok, 2 position clamped, 4 velocity clamped, 8 acceleration clamped, 16 braking, "
                          "32 non-finite controller output held, 64 stopped, 128 overrun, 256 task finished, "
                          "512 target rejected by the robot controller"},
                         {"finished", endReason != nullptr}};
  if (!poseNote_.empty()) side["tool_pose_note"] = poseNote_;
  if (endReason) {
    // Cycle numbers are consecutive on the engine: a gap is a sample its ring could not take.
    const std::uint64_t cycles = rows_ ? lastCycle_ - firstCycle_ + 1 : 0;
    side["end_time_utc"] = utcNow();
    side["ended_by"] = *endReason;
    side["samples"] = rows_;
    side["cycles"] = cycles;
    side["samples_dropped"] = cycles >= rows_ ? cycles - rows_ : 0;
    side["duration_s"] = rows_ ? tLast_ - t0_ : 0.0;
    side["first_cycle"] = firstCycle_;
    side["stop_code"] = static_cast<int>(lastStop_);
    side["stop_reason"] = engine::stopReasonName(lastStop_);
  }
  // Through a temporary file: a crash while rewriting keeps the previous sidecar whole.
  const std::string tmp = path_ + ".json.tmp";
  {
    std::ofstream js(tmp);
    if (!(js << side.dump(2) << "\n")) return false;
  }
  return std::rename(tmp.c_str(), (path_ + ".json").c_str()) == 0;
}

void CsvRecorder::write(const engine::CycleSample& s) {
  if (!f_) return;
  if (rows_ == 0) {
    t0_ = s.t;
    firstCycle_ = s.cycle;
  }
  tLast_ = s.t;
  lastCycle_ = s.cycle;
  lastStop_ = s.stop;
  appendNumber(buffer_, s.t - t0_);
  buffer_ += ',';
  appendNumber(buffer_, s.t);
  const model::Joints* groups[] = {&s.q, &s.qRef, &s.qCmd, &s.qd};
  for (const auto* g : groups)
    for (int i = 0; i < dof_; ++i) {
      buffer_ += ',';
      appendNumber(buffer_, (*g)[static_cast<std::size_t>(i)]);
    }
  if (model_) {
    for (const auto* g : {&s.qCmd, &s.q}) {
      for (int i = 0; i < dof_; ++i) joints_[i] = (*g)[static_cast<std::size_t>(i)];
      kinematics::forwardKinematics(*model_, joints_, *ws_, false);  // the preallocated workspace
      const Eigen::Vector3d rpy = math::rotationToRpy(ws_->tool.R);
      for (double v : {ws_->tool.p.x(), ws_->tool.p.y(), ws_->tool.p.z(), rpy.x(), rpy.y(), rpy.z()}) {
        buffer_ += ',';
        appendNumber(buffer_, v);
      }
    }
  }
  buffer_ += ',';
  appendInt(buffer_, static_cast<int>(s.stop));
  buffer_ += ',';
  appendInt(buffer_, s.flags);
  buffer_ += ',';
  appendNumber(buffer_, static_cast<double>(s.wakeLatencyNs) * 1e-3);
  buffer_ += ',';
  appendNumber(buffer_, static_cast<double>(s.computeNs) * 1e-3);
  buffer_ += ',';
  appendInt(buffer_, static_cast<long long>(s.cycle));
  buffer_ += '\n';
  ++rows_;
}

void CsvRecorder::flush() {
  if (!f_ || buffer_.empty()) return;
  std::fwrite(buffer_.data(), 1, buffer_.size(), f_);
  std::fflush(f_);  // into the kernel: survives kill -9 of this process
  buffer_.clear();
}

void CsvRecorder::close(const std::string& reason) {
  if (!f_) return;
  flush();
  std::fclose(f_);
  f_ = nullptr;
  writeSidecar(&reason);  // best effort: the CSV is complete either way
}

}  // namespace wb::record
