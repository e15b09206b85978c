#pragma once
// A self-contained SVG line chart of success rate (0..1) against the
// translation error (m), one polyline with markers per series.
#include <string>
#include <vector>

#include "graspx/planner/robustness.h"

namespace graspx::experience::internal {

/// One line of the chart: success rate per error level.
struct Series {
  std::string label;
  std::vector<planner::LevelResult> levels;
};

std::string SuccessRateSvg(const std::string& title, const std::vector<Series>& series);

/// "%.10g" of `v`.
std::string Num(double v);

}  // namespace graspx::experience::internal
