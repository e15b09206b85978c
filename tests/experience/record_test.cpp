// Record conversion: a simulated grasp as a database row and as the
// simulate document.
#include "graspx/experience/record.h"

#include <cmath>

#include <gtest/gtest.h>

#include "graspx/hands/library.h"
#include "graspx/objects/library.h"

namespace graspx::experience {
namespace {

TEST(Record, KeyMetricsJointsAndContacts) {
  const objects::Object object = objects::LoadObject("bottle", "primitive");
  const hands::HandModel& hand = hands::BuiltinHand("barrett");
  planner::SimulationOptions so;
  so.power_metrics = planner::Metrics::kEpsilon;  // volume not computed: NULL
  const planner::GraspSimulator sim(object, hand, so);
  const planner::ApproachGrid grid = planner::ApproachGrid::Parse("5x6x3", false);
  bool saw_contacts = false;
  for (int i = 0; i < grid.size(); ++i) {
    const planner::Approach a = grid.at(i);
    const planner::GraspOutcome out = sim.Simulate(hand.FindGraspType("wrap"), a);
    const database::GraspRecord r = ToRecord(out, a, object, hand, "wrap", "kinematic", 0.25);
    EXPECT_EQ(r.key.object, "bottle");
    EXPECT_EQ(r.key.model, "primitive");
    EXPECT_EQ(r.key.hand, "barrett");
    EXPECT_EQ(r.key.i_theta, a.i_theta);
    EXPECT_EQ(r.key.i_psi, a.i_psi);
    EXPECT_EQ(r.theta, a.theta);
    EXPECT_EQ(r.status, planner::StatusName(out.status));
    EXPECT_EQ(r.force_closure, out.status == planner::GraspStatus::kForceClosure);
    EXPECT_EQ(r.sim_seconds, 0.25);
    ASSERT_EQ(static_cast<int>(r.joints.size()), hand.num_joints());
    EXPECT_EQ(r.joints[0].first, hand.joint(0).name);
    ASSERT_EQ(r.contacts.size(), out.contacts.size());
    const bool evaluated =
        !out.contacts.empty() && out.status != planner::GraspStatus::kTableCollision;
    if (evaluated) {
      saw_contacts = true;
      EXPECT_TRUE(std::isnan(r.volume_l1));  // not computed, stored as NULL
      EXPECT_EQ(r.epsilon_l1, out.quality.epsilon_l1);
      EXPECT_EQ(r.contacts[0].link, hand.link(out.contacts[0].link).name);
      EXPECT_EQ(r.contacts[0].p_OC, out.contacts[0].contact.p_OC);
    }
    const nlohmann::json doc = OutcomeJson(out, hand, Eigen::Isometry3d::Identity());
    EXPECT_EQ(doc["contacts"].size(), out.contacts.size());
    EXPECT_EQ(doc["joints"].size(), static_cast<std::size_t>(hand.num_joints()));
  }
  EXPECT_TRUE(saw_contacts);
}

}  // namespace
}  // namespace graspx::experience
