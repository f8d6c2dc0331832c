// SPDX-License-Identifier: Apache-2.0
#pragma once
// What replaying a recording needs beyond reading it: the row at a time, the rows of a time
// window drawn at one value pair (min, max) per pixel column so a million rows draw as fast
// as a thousand and no spike is lost, and the stops as events on the time axis.
#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

#include "record/Recording.hpp"

namespace wb::record {

/// The last row with t[row] <= time (t ascending); 0 when time is before the first row.
[[nodiscard]] std::size_t rowAt(const std::vector<double>& t, double time);

/// The rows with t in [t0, t1] (t ascending), at most two points per column of `columns`
/// equal parts: the smallest and largest value(i) in the column, in the order they occur, both
/// at the time of the earlier of the two (an empty column's share goes to the next rows). When the window holds at most 2 * columns rows they are all given as they are.
/// `value(i)` is the row's value (a column, or a difference of two). Output vectors are
/// cleared first.
template <class Value>
void minMaxPerColumn(const std::vector<double>& t, double t0, double t1, int columns, Value value, std::vector<double>& outT,
                     std::vector<double>& outY) {
  outT.clear();
  outY.clear();
  if (t.empty() || !(t1 >= t0) || columns < 1) return;
  const std::size_t first = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), t0) - t.begin());
  const std::size_t end = static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), t1) - t.begin());
  if (first >= end) return;
  if (end - first <= 2 * static_cast<std::size_t>(columns)) {
    for (std::size_t i = first; i < end; ++i) outT.push_back(t[i]), outY.push_back(value(i));
    return;
  }
  const double span = (t1 - t0) / columns;
  std::size_t i = first;
  for (int c = 0; c < columns && i < end; ++c) {
    const double stop = c == columns - 1 ? t1 : t0 + (c + 1) * span;
    std::size_t iMin = i, iMax = i;
    double vMin = value(i), vMax = vMin;
    for (++i; i < end && t[i] < stop; ++i) {
      const double v = value(i);
      if (v < vMin) vMin = v, iMin = i;
      if (v > vMax) vMax = v, iMax = i;
    }
    if (c == columns - 1)
      for (; i < end; ++i) {
        const double v = value(i);
        if (v < vMin) vMin = v, iMin = i;
        if (v > vMax) vMax = v, iMax = i;
      }
    const double tc = t[std::min(iMin, iMax)];
    if (iMin <= iMax) outT.push_back(tc), outY.push_back(vMin), outT.push_back(tc), outY.push_back(vMax);
    else outT.push_back(tc), outY.push_back(vMax), outT.push_back(tc), outY.push_back(vMin);
  }
}

/// A stop in a recording: where stop_code became non-zero, and the code's name (the
/// sidecar's, else "stop <code>").
struct StopEvent {
  double t = 0;
  int code = 0;
  std::string name;
};
[[nodiscard]] std::vector<StopEvent> stopEvents(const Recording& r);

}  // namespace wb::record
