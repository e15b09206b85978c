#pragma once
/// @file
/// Static Coulomb friction between object and hand-link materials.
///
/// The table is GraspIt!'s (glass, metal, plastic, wood, rubber, stone; see
/// shared/data/hands_kinematics.md), extended with "cardboard" (treated like
/// wood: paper on metal ~0.3, on rubber ~1.0) and "fruit" (a waxy peel:
/// like plastic) and "ceramic" (like glass). It is symmetric.
#include <string>
#include <vector>

namespace graspx::planner {

/// Known material names, in table order.
const std::vector<std::string>& MaterialNames();

/// Static friction coefficient between materials `a` and `b`.
/// @throws core::InputError naming an unknown material (user input: an object description's
/// "material").
double FrictionCoefficient(const std::string& a, const std::string& b);

/// Material of a hand link in the kinematic grasp simulation: links that
/// carry tactile sensors are covered with "rubber" pads (the seed's
/// high-friction tactile sensors), every other link is "metal".
std::string HandLinkMaterial(bool link_has_tactile_sensor);

}  // namespace graspx::planner
