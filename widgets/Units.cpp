// SPDX-License-Identifier: Apache-2.0
#include "Units.hpp"

#include <algorithm>
#include <cmath>

namespace wb::widgets {

QString fixed(double v, int decimals) {
  if (!std::isfinite(v)) return std::isnan(v) ? QStringLiteral("nan") : v > 0 ? QStringLiteral("inf") : QStringLiteral("-inf");
  QString s = QString::number(v, 'f', decimals);
  // Only a minus followed by zeros is a negative zero (e.g. -0.004 at 2 decimals).
  if (s.startsWith(QLatin1Char('-')) &&
      std::all_of(s.begin() + 1, s.end(), [](QChar c) { return c == QLatin1Char('0') || c == QLatin1Char('.'); }))
    s.remove(0, 1);
  return s;
}

QString degrees(double rad, int decimals) { return fixed(rad * 180.0 / M_PI, decimals) + QStringLiteral("°"); }

QString mm(double m, int decimals) { return fixed(m * 1e3, decimals) + QStringLiteral(" mm"); }

}  // namespace wb::widgets
