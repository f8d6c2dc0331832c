// SPDX-License-Identifier: Apache-2.0
#include "vision/CameraSource.hpp"

#include <cstdio>
#include <sstream>

namespace wb::vision {

bool SourceMode::parse(const std::string& text, SourceMode& out) {
  int w = 0, h = 0;
  double fps = 0;
  char x = 0, at = 0;
  std::istringstream in(text);
  if (!(in >> w >> x >> h >> at >> fps) || x != 'x' || at != '@' || !in.eof()) return false;
  if (w < 16 || h < 16 || w > 8192 || h > 8192 || !(fps > 0 && fps <= 1000)) return false;
  out = {w, h, fps};
  return true;
}

std::string SourceMode::text() const {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%dx%d@%g", width, height, fps);
  return buf;
}

}  // namespace wb::vision
