// Table I of the seed paper: human grasp -> Barrett / Robonaut grasp type.
#include "graspx/hands/grasp_mapping.h"

#include <gtest/gtest.h>

#include "../test_util.h"
#include "graspx/hands/library.h"

namespace graspx::hands {
namespace {

struct Row {
  const char* human;
  const char* barrett;
  const char* robonaut;
};

// Transcribed from the seed text (line ~1144):
// Human Grasp | Barrett Grasp | Robonaut Grasp
const Row kTableI[] = {
    {"Large Diameter", "wrap", "thumb_wrap"},
    {"Small Diameter", "wrap", "thumb_wrap"},
    {"Medium Wrap", "wrap", "thumb_wrap"},
    {"Abducted Thumb", "wrap", "wrap"},
    {"Light Tool", "wrap", "wrap"},
    {"Four-finger Thumb", "two_finger_thumb", "four_finger_thumb"},
    {"Three-finger Thumb", "two_finger_thumb", "four_finger_thumb"},
    {"Power Sphere", "wrap", "wrap"},
    {"Precision Disc", "precision_disc", "precision_disc"},
    {"Platform", "wrap", "platform"},
};

GraspType::Kind ExpectedKind(const std::string& grasp) {
  // Power: Barrett wrap; Robonaut thumb_wrap, wrap, platform.
  return (grasp == "wrap" || grasp == "thumb_wrap" || grasp == "platform")
             ? GraspType::Kind::kPower
             : GraspType::Kind::kPrecision;
}

TEST(GraspMapping, ReproducesEveryCellOfTableI) {
  ASSERT_EQ(HumanGraspNames().size(), 10u);
  int cells = 0;
  for (size_t i = 0; i < std::size(kTableI); ++i) {
    const Row& row = kTableI[i];
    EXPECT_EQ(HumanGraspNames()[i], row.human);
    for (const auto& [hand, grasp] : {std::pair<std::string, std::string>{"barrett", row.barrett},
                                      {"robonaut", row.robonaut}}) {
      const MappedGrasp m = MapHumanGrasp(row.human, hand);
      EXPECT_EQ(m.human, row.human);
      EXPECT_EQ(m.hand, hand);
      EXPECT_EQ(m.grasp, grasp) << row.human << " / " << hand;
      EXPECT_EQ(m.kind, ExpectedKind(grasp)) << row.human << " / " << hand;
      EXPECT_EQ(m.kind, BuiltinHand(hand).FindGraspType(grasp).kind);
      ++cells;
    }
  }
  EXPECT_EQ(cells, 20);
}

TEST(GraspMapping, AcceptsCaseInsensitiveAndUnderscoreForms) {
  EXPECT_EQ(MapHumanGrasp("large_diameter", "robonaut").grasp, "thumb_wrap");
  EXPECT_EQ(MapHumanGrasp("LARGE DIAMETER", "barrett").human, "Large Diameter");
  EXPECT_EQ(MapHumanGrasp("four_finger_thumb", "barrett").grasp, "two_finger_thumb");
  EXPECT_EQ(MapHumanGrasp("Four-Finger thumb", "robonaut").grasp, "four_finger_thumb");
  EXPECT_EQ(MapHumanGrasp("three-finger_thumb", "robonaut").grasp, "four_finger_thumb");
  EXPECT_EQ(MapHumanGrasp("  precision   disc ", "barrett").grasp, "precision_disc");
  EXPECT_EQ(MapHumanGrasp("platform", "robonaut").kind, GraspType::Kind::kPower);
  EXPECT_EQ(CanonicalHumanGrasp("power_sphere"), "Power Sphere");
  // With a loaded model.
  EXPECT_EQ(MapHumanGrasp("light_tool", LoadHand("robonaut")).grasp, "wrap");
}

TEST(GraspMapping, UnknownNamesThrow) {
  EXPECT_INPUT_ERROR(MapHumanGrasp("karate chop", "barrett"), "karate chop", "Large Diameter");
  EXPECT_INPUT_ERROR(MapHumanGrasp("large_diameter", "shadow"), "shadow");
  EXPECT_INPUT_ERROR(CanonicalHumanGrasp(""), "unknown human grasp");
  EXPECT_INPUT_ERROR(CanonicalHumanGrasp("largediameter"), "largediameter");
}

}  // namespace
}  // namespace graspx::hands
