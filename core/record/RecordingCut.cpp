// SPDX-License-Identifier: Apache-2.0
#include "record/RecordingCut.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <system_error>

#include "record/Recording.hpp"
#include "record/RecordingSummary.hpp"
#include "util/NumberText.hpp"

namespace wb::record {

namespace {

namespace fs = std::filesystem;

using util::appendNumber;

// Cycle numbers and stop codes are whole numbers in the recorder's sidecar.
nlohmann::json whole(double v) {
  if (std::abs(v) < 9e15 && v == std::floor(v)) return static_cast<long long>(v);
  return v;
}

bool samePath(const std::string& a, const std::string& b) {
  std::error_code ec;
  if (fs::equivalent(a, b, ec)) return true;
  return fs::weakly_canonical(a, ec) == fs::weakly_canonical(b, ec) && !ec;
}

// Both files through temporary ones, renamed only when both are written: a failure leaves
// neither (nor a new CSV beside an old sidecar).
void writePair(const std::string& csv, const std::string& csvText, const std::string& side, const std::string& sideText) {
  const std::string tmpCsv = csv + ".tmp", tmpSide = side + ".tmp";
  auto write = [](const std::string& path, const std::string& text) {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    return f && (f << text) && f.flush();
  };
  auto fail = [&](const std::string& what) {
    std::remove(tmpCsv.c_str());
    std::remove(tmpSide.c_str());
    throw RecordingError(what, "", "cannot write the file");
  };
  if (!write(tmpCsv, csvText)) fail(csv);
  if (!write(tmpSide, sideText)) fail(side);
  if (std::rename(tmpCsv.c_str(), csv.c_str()) != 0) fail(csv);
  if (std::rename(tmpSide.c_str(), side.c_str()) != 0) {
    std::remove(csv.c_str());
    fail(side);
  }
}

}  // namespace

CutResult cutRecording(const std::string& in, double from, double to, const std::string& out) {
  if (!std::isfinite(from) || !std::isfinite(to) || from > to)
    throw RecordingError(in, "", "the cut's window must run forwards: from " + std::to_string(from) + " s to " + std::to_string(to) + " s");
  // Neither file written (nor its temporary) may be one of the source's.
  for (const std::string& o : {out, out + ".tmp", out + ".json", out + ".json.tmp"})
    for (const std::string& i : {in, in + ".json"})
      if (samePath(i, o)) throw RecordingError(out, "", "is the recording being cut (or its sidecar): choose another file");
  const Recording r = loadRecording(in);
  const int tc = r.find("t_s");
  if (tc < 0) throw RecordingError(in, "", "no t_s column: cannot tell which rows lie in the window");
  const auto& t = r.columns[static_cast<std::size_t>(tc)];
  std::size_t first = t.size(), last = 0;
  for (std::size_t k = 0; k < t.size(); ++k)
    if (t[k] >= from && t[k] <= to) {
      first = std::min(first, k);
      last = k;
    }
  if (first == t.size()) {
    const std::string span = t.empty() ? "it has no rows" : "it runs from " + std::to_string(t.front()) + " s to " + std::to_string(t.back()) + " s";
    throw RecordingError(in, "", "no row between " + std::to_string(from) + " s and " + std::to_string(to) + " s (" + span + ")");
  }
  // The rows in between that lie outside the window (t_s is not monotonic in a foreign CSV) are skipped.
  Recording part;
  part.path = out;
  part.info = r.info;
  part.info.finished = false;  // how the part ends is its last row's stop code, not the source's end
  part.names = r.names;
  part.columns.assign(r.names.size(), {});
  const double t0 = t[first];
  std::string text;
  for (std::size_t c = 0; c < r.names.size(); ++c) text += (c ? "," : "") + r.names[c];
  text += '\n';
  for (std::size_t k = first; k <= last; ++k) {
    if (!(t[k] >= from && t[k] <= to)) continue;
    for (std::size_t c = 0; c < r.names.size(); ++c) {
      const double v = static_cast<int>(c) == tc ? t[k] - t0 : r.columns[c][k];
      part.columns[c].push_back(v);
      if (c) text += ',';
      appendNumber(text, v);
    }
    text += '\n';
  }
  const RecordingSummary s = summarize(part);
  // A new description, from what the loader read (bounded and checked), not a copy of the
  // source's document: its end, times and drops are the source's, not the part's.
  nlohmann::json side = {{"format", kRecordingFormat},
                         {"csv", out},
                         {"robot", r.info.robot},
                         {"link", r.info.link},
                         {"controller", r.info.controller},
                         {"period_s", r.info.period},
                         {"dof", r.info.dof},
                         {"columns", text.substr(0, text.find('\n'))},
                         {"finished", true},
                         {"ended_by", "cut from a longer recording"},
                         {"samples", s.samples},
                         {"cycles", s.cycles},
                         {"samples_dropped", s.samplesDropped},
                         {"duration_s", s.duration}};
  if (!r.info.stopCodes.empty()) {
    nlohmann::json codes = nlohmann::json::object();
    for (const auto& [code, name] : r.info.stopCodes) codes[std::to_string(code)] = name;
    side["stop_codes"] = codes;
  }
  if (const auto* c = part.column("cycle")) side["first_cycle"] = whole(c->front());
  if (const auto* c = part.column("stop_code")) {
    side["stop_code"] = whole(c->back());
    side["stop_reason"] = s.stopReason;
  }
  side["cut"] = {{"source", in}, {"from_s", from}, {"to_s", to}, {"source_t_s_of_first_row", t0}};
  std::string sideText;
  try {
    sideText = side.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
  } catch (const nlohmann::json::exception& e) {
    throw RecordingError(out + ".json", "", std::string("cannot write the sidecar: ") + e.what());
  }
  writePair(out, text, out + ".json", sideText);
  return {s.samples, s.duration};
}

}  // namespace wb::record
