#include "graspx/hands/grasp_mapping.h"

#include <algorithm>
#include <cctype>
#include <stdexcept>

#include "graspx/core/input_error.h"
#include "graspx/hands/library.h"

namespace graspx::hands {
namespace {

/// Lower case; '_' and '-' become spaces; runs of spaces collapse; trimmed.
std::string Normalize(const std::string& s) {
  std::string out;
  for (char c : s) {
    char x = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (x == '_' || x == '-' || std::isspace(static_cast<unsigned char>(x))) x = ' ';
    if (x == ' ' && (out.empty() || out.back() == ' ')) continue;
    out.push_back(x);
  }
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

}  // namespace

const std::vector<std::string>& HumanGraspNames() {
  static const std::vector<std::string> names = {
      "Large Diameter",    "Small Diameter",     "Medium Wrap",  "Abducted Thumb", "Light Tool",
      "Four-finger Thumb", "Three-finger Thumb", "Power Sphere", "Precision Disc", "Platform"};
  return names;
}

std::string CanonicalHumanGrasp(const std::string& human) {
  const std::string key = Normalize(human);
  for (const std::string& name : HumanGraspNames())
    if (Normalize(name) == key) return name;
  std::string valid;
  for (const std::string& name : HumanGraspNames()) valid += (valid.empty() ? "" : ", ") + name;
  throw core::InputError("unknown human grasp '" + human + "' (valid: " + valid + ")");
}

MappedGrasp MapHumanGrasp(const std::string& human, const HandModel& hand) {
  const std::string canonical = CanonicalHumanGrasp(human);
  auto it = hand.human_grasps().find(canonical);
  if (it == hand.human_grasps().end())
    throw core::InputError("hand '" + hand.name() + "' has no mapping for human grasp '" +
                           canonical + "'");
  const GraspType& grasp = hand.FindGraspType(it->second);
  return MappedGrasp{canonical, hand.name(), grasp.name, grasp.kind};
}

MappedGrasp MapHumanGrasp(const std::string& human, const std::string& hand) {
  const std::string canonical = CanonicalHumanGrasp(human);  // validate before loading
  const auto& names = BuiltinHandNames();
  if (std::find(names.begin(), names.end(), hand) != names.end())
    return MapHumanGrasp(canonical, BuiltinHand(hand));
  return MapHumanGrasp(canonical, LoadHand(hand));
}

}  // namespace graspx::hands
