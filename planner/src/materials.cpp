#include "graspx/planner/materials.h"

#include <algorithm>
#include <array>
#include <stdexcept>

#include "graspx/core/input_error.h"

namespace graspx::planner {
namespace {

// Rows/columns in MaterialNames() order. GraspIt! values for the first six.
constexpr int kN = 9;
constexpr std::array<std::array<double, kN>, kN> kMu = {{
    //  glass metal plastic wood rubber stone cardboard fruit ceramic
    {0.2, 0.2, 0.2, 0.3, 1.0, 0.3, 0.3, 0.2, 0.2},  // glass
    {0.2, 0.2, 0.2, 0.3, 1.0, 0.4, 0.3, 0.2, 0.2},  // metal
    {0.2, 0.2, 0.3, 0.4, 1.0, 0.4, 0.4, 0.3, 0.2},  // plastic
    {0.3, 0.3, 0.4, 0.4, 1.0, 0.6, 0.4, 0.4, 0.3},  // wood
    {1.0, 1.0, 1.0, 1.0, 2.0, 1.5, 1.0, 1.0, 1.0},  // rubber
    {0.3, 0.4, 0.4, 0.6, 1.5, 0.7, 0.6, 0.4, 0.3},  // stone
    {0.3, 0.3, 0.4, 0.4, 1.0, 0.6, 0.4, 0.4, 0.3},  // cardboard
    {0.2, 0.2, 0.3, 0.4, 1.0, 0.4, 0.4, 0.3, 0.2},  // fruit
    {0.2, 0.2, 0.2, 0.3, 1.0, 0.3, 0.3, 0.2, 0.2},  // ceramic (like glass)
}};

int Index(const std::string& name) {
  const auto& names = MaterialNames();
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) {
    std::string known;
    for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
    throw core::InputError("unknown material '" + name + "' (known: " + known + ")");
  }
  return static_cast<int>(it - names.begin());
}

}  // namespace

const std::vector<std::string>& MaterialNames() {
  static const std::vector<std::string> names = {
      "glass", "metal", "plastic", "wood", "rubber", "stone", "cardboard", "fruit", "ceramic"};
  return names;
}

double FrictionCoefficient(const std::string& a, const std::string& b) {
  return kMu[Index(a)][Index(b)];
}

std::string HandLinkMaterial(bool link_has_tactile_sensor) {
  return link_has_tactile_sensor ? "rubber" : "metal";
}

}  // namespace graspx::planner
