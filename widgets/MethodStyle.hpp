// SPDX-License-Identifier: Apache-2.0
#pragma once
#include <QColor>

#include "trajectory/JointTrajectory.hpp"

namespace wb::widgets {

/// One colour per approximation method, shared by the 3D view and the plots.
inline QColor methodColor(trajectory::Method m) {
  switch (m) {
    case trajectory::Method::Ptp3: return QColor(220, 60, 60);
    case trajectory::Method::Ptp5: return QColor(240, 160, 30);
    case trajectory::Method::Spline3: return QColor(40, 170, 80);
    case trajectory::Method::Spline5: return QColor(50, 110, 230);
    case trajectory::Method::Bspline2: return QColor(190, 60, 200);
  }
  return Qt::gray;
}

}  // namespace wb::widgets
