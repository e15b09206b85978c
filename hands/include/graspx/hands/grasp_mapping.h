#pragma once
/// @file
/// Human (Cutkosky) grasp -> robot grasp type mapping: the seed's Table I.
/// The table is data: each hand's `.hand.json` has a "human_grasps" object.

#include <string>
#include <vector>

#include "graspx/hands/hand_model.h"

namespace graspx::hands {

struct MappedGrasp {
  std::string human;  ///< canonical human grasp name, e.g. "Large Diameter"
  std::string hand;   ///< hand name, e.g. "barrett"
  std::string grasp;  ///< grasp type of that hand, e.g. "wrap"
  GraspType::Kind kind = GraspType::Kind::kPower;
};

/// The ten canonical human grasp names, in the order of Table I:
/// Large Diameter, Small Diameter, Medium Wrap, Abducted Thumb, Light Tool,
/// Four-finger Thumb, Three-finger Thumb, Power Sphere, Precision Disc,
/// Platform.
const std::vector<std::string>& HumanGraspNames();

/// Canonical form of a human grasp name: case-insensitive, '_' / '-' / ' '
/// interchangeable ("large_diameter" -> "Large Diameter"). Throws
/// core::InputError naming `human` and listing the valid names.
std::string CanonicalHumanGrasp(const std::string& human);

/// Maps a human grasp onto a built-in hand (or a hand .hand.json path).
/// Throws core::InputError for an unknown human grasp or hand, or a hand
/// without a mapping for it.
MappedGrasp MapHumanGrasp(const std::string& human, const std::string& hand);

/// Same, with an already loaded hand.
MappedGrasp MapHumanGrasp(const std::string& human, const HandModel& hand);

}  // namespace graspx::hands
