// SPDX-License-Identifier: Apache-2.0
#pragma once
// The session file, `wb-session/1` JSON (.wbsession):
//   {"format": "wb-session/1", "saved_by": "Tracking Workbench 1.6.0",
//    "robot": {"name": "rv2f"} | {"file": "robots/my-arm.urdf"},
//    "joints_rad": [...],
//    "trajectory": {"path": {"type": "helix", "centre": [m], "a": m, "b": m, "pitch": m,
//                            "duration": s, ...}, "knots": 11, "placement": "time",
//                   "methods": ["cubic", ...]},
//    "program": "pick.wbprog.json",
//    "cameras": {"sources": [{"kind": "synthetic", "location": "", "mode": "320x240@50"}],
//                "synthetic_obstacles": [[x, y, z, r], ...]},
//    "explorer": {"controller": "...", "horizon": "20ms", "bandwidth_rad_s": 30,
//                 "period_ms": 1, "spheres": [[x, y, z, r], ...]},
//    "identification": {"source": "file", "data_file": "runs/axis1.csv", ..., "models": [...]},
//    "layout": "<base64>"}
// Paths are relative to the session file's folder where the file lies in that folder or
// its parent's tree, else absolute. Opening is forgiving below the document: a section that
// is broken, or a file it names that is missing, is named in `problems` and left at its
// default, and the rest opens. The document itself (not JSON, duplicated keys, no format,
// a newer or another format) is refused.
#include <string>
#include <vector>

#include "session/Session.hpp"

namespace wb::session {

constexpr const char* kSessionFormat = "wb-session/1";

struct LoadedSession {
  Session session;
  std::vector<std::string> problems;  ///< "FILE: /path: reason", each a part left at its default
};

/// Throws SessionError(file, JSON path, reason) for a document that is refused as a whole.
LoadedSession loadSession(const std::string& path);
/// `origin` names the text in messages; relative paths resolve against `baseDir`.
LoadedSession parseSession(const std::string& text, const std::string& origin, const std::string& baseDir);
/// The document, paths made relative to `baseDir` where they can be.
std::string sessionToJson(const Session& s, const std::string& baseDir, const std::string& savedBy = {});
/// Writes atomically (a temporary file renamed over the target); false with `error` set.
[[nodiscard]] bool saveSession(const Session& s, const std::string& path, std::string& error,
                               const std::string& savedBy = {});

/// `file` as the session at `baseDir` stores it (relative when inside baseDir's parent).
std::string storedPath(const std::string& file, const std::string& baseDir);
/// A stored path back to an absolute one.
std::string resolvedPath(const std::string& stored, const std::string& baseDir);

}  // namespace wb::session
