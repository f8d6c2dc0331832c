// SPDX-License-Identifier: Apache-2.0
#pragma once
// Numbers as a person reads them: SI inside, millimetres and degrees on screen, fixed
// decimals, and never "-0.00" (a value that rounds to zero has no sign).
#include <QString>

namespace wb::widgets {

/// `v` with `decimals` decimals; "0.00", not "-0.00", for what rounds to zero; "nan"/"inf" as such.
QString fixed(double v, int decimals);
/// An angle given in rad, shown in degrees with the unit: "12.3°".
QString degrees(double rad, int decimals = 1);
/// A length given in m, shown in millimetres with the unit: "12.3 mm".
QString mm(double m, int decimals = 1);

}  // namespace wb::widgets
