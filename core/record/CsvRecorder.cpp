#include "record/CsvRecorder.hpp"

#include <cerrno>
#include <charconv>
#include <cstring>
#include <ctime>
#include <fstream>
#include <nlohmann/json.hpp>

namespace wb::record {

std::string CsvRecorder::header(int dof) {
  std::string h = "t_s";
  const char* groups[][2] = {{"q", "rad"}, {"q_ref", "rad"}, {"q_cmd", "rad"}, {"qd", "rad_per_s"}};
  for (const auto& g : groups)
    for (int i = 1; i <= dof; ++i) h += std::string(",") + g[0] + std::to_string(i) + "_" + g[1];
  h += ",stop_code,flags,wake_latency_us,compute_us,cycle";
  return h;
}

bool CsvRecorder::open(const std::string& path, const RunInfo& info, std::string& error) {
  close();
  f_ = std::fopen(path.c_str(), "w");
  if (!f_) {
    error = path + ": cannot create the recording: " + std::strerror(errno);
    return false;
  }
  path_ = path;
  dof_ = info.dof;
  rows_ = 0;
  buffer_ = header(dof_) + "\n";
  flush();

  char stamp[32];
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", &tm);
  nlohmann::json stops = nlohmann::json::object();
  for (int r = 0; r <= static_cast<int>(engine::StopReason::ControllerFault); ++r)
    stops[std::to_string(r)] = engine::stopReasonName(static_cast<engine::StopReason>(r));
  const nlohmann::json side = {
      {"format", "wb-recording/1"},
      {"csv", path},
      {"robot", info.robot},
      {"link", info.link},
      {"controller", info.controller},
      {"period_s", info.period},
      {"dof", info.dof},
      {"start_time_utc", stamp},
      {"version", "Tracking Workbench 0.1.0"},
      {"columns", header(dof_)},
      {"units", {{"t", "s"}, {"q, q_ref, q_cmd", "rad (m for prismatic joints)"}, {"qd", "rad/s"},
                 {"wake_latency, compute", "us"}}},
      {"stop_codes", stops},
      {"flags", "bits: 1 feedback ok, 2 position clamped, 4 velocity clamped, 8 acceleration clamped, 16 braking, "
                "32 non-finite controller output held, 64 stopped, 128 overrun, 256 task finished, "
                "512 target rejected by the robot controller"}};
  std::ofstream js(path + ".json");
  if (!js) {
    error = path + ".json: cannot create the sidecar";
    close();
    return false;
  }
  js << side.dump(2) << "\n";
  return true;
}

namespace {
void appendNumber(std::string& b, double v) {
  char tmp[32];
  const auto r = std::to_chars(tmp, tmp + sizeof tmp, v);
  b.append(tmp, r.ptr);
}
void appendInt(std::string& b, long long v) {
  char tmp[24];
  const auto r = std::to_chars(tmp, tmp + sizeof tmp, v);
  b.append(tmp, r.ptr);
}
}  // namespace

void CsvRecorder::write(const engine::CycleSample& s) {
  if (!f_) return;
  appendNumber(buffer_, s.t);
  const engine::CycleSample::Joints* groups[] = {&s.q, &s.qRef, &s.qCmd, &s.qd};
  for (const auto* g : groups)
    for (int i = 0; i < dof_; ++i) {
      buffer_ += ',';
      appendNumber(buffer_, (*g)[static_cast<std::size_t>(i)]);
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

void CsvRecorder::close() {
  if (!f_) return;
  flush();
  std::fclose(f_);
  f_ = nullptr;
}

}  // namespace wb::record
