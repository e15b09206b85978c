// The shared inputs: units, thread counts, loading objects.
#include "graspx/experience/inputs.h"

#include <cmath>

#include <gtest/gtest.h>

#include "../test_util.h"

namespace graspx::experience {
namespace {

TEST(Inputs, UnitsAndThreads) {
  EXPECT_EQ(UnitsScale("m"), 1.0);
  EXPECT_EQ(UnitsScale("mm"), 0.001);
  EXPECT_INPUT_ERROR(UnitsScale("inch"), "--units: expected m or mm, got 'inch'");
  EXPECT_EQ(ResolveThreads(3), 3);
  EXPECT_GE(ResolveThreads(0), 1);
  EXPECT_NO_THROW(CheckThreads(0));
  EXPECT_NO_THROW(CheckThreads(1024));
  EXPECT_INPUT_ERROR(CheckThreads(-1), "--threads -1: must be in 0..1024");
  EXPECT_INPUT_ERROR(CheckThreads(1025), "--threads 1025");
}

TEST(Inputs, DynamicStep) {
  struct Case {
    double step;
    bool dynamic;
    const char* error;  // nullptr: accepted
  };
  const Case cases[] = {
      {dynamics::kDefaultStep, false, nullptr},  // the default needs no --dynamic
      {dynamics::kDefaultStep, true, nullptr},
      {0.0025, true, nullptr},
      {1e-4, true, nullptr},
      {1e-2, true, nullptr},
      {0.0025, false, "--step needs --dynamic"},
      {0.0, true, "--step 0: must be in [0.0001, 0.01] s"},
      {-0.001, true, "--step -0.001: must be"},
      {5e-5, true, "--step 5e-05: must be"},
      {0.011, true, "--step 0.011: must be"},
      {NAN, true, "--step nan: must be"},
      {INFINITY, false, "--step inf: must be"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.step);
    if (c.error == nullptr) {
      EXPECT_NO_THROW(CheckStep(c.step, c.dynamic));
    } else {
      EXPECT_INPUT_ERROR(CheckStep(c.step, c.dynamic), c.error);
    }
  }
}

TEST(Inputs, UserDynamicOptionsAreTheDefaultsWithTheUsersChoices) {
  const dynamics::DynamicOptions d;
  const dynamics::DynamicOptions u = UserDynamicOptions("seed", 0.0025, 6);
  EXPECT_EQ(u.controller, dynamics::ControlLaw::kSeed);
  EXPECT_EQ(u.step, 0.0025);
  EXPECT_EQ(u.cone_edges, 6);
  EXPECT_EQ(u.desired_force, d.desired_force);
  EXPECT_EQ(u.close_time, d.close_time);
  EXPECT_EQ(u.solver_iterations, d.solver_iterations);
  EXPECT_EQ(UserDynamicOptions("graspx", d.step, 8).controller, d.controller);
}

TEST(Inputs, ObjectsByNameModelAndUnits) {
  const objects::Object full = LoadObject({"mug", "full", "m"}, {});
  const objects::Object prim = LoadObject({"mug", "primitive", "m"}, {});
  EXPECT_EQ(full.model(), "full");
  EXPECT_EQ(prim.model(), "primitive");
  test::ScratchDir dir;
  test::WriteFile(dir / "tet.obj",
                  "v 0 0 0\nv 100 0 0\nv 0 100 0\nv 0 0 100\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  const objects::Object mm = LoadObject({(dir / "tet.obj").string(), "full", "mm"}, {});
  EXPECT_NEAR(mm.mass_properties().volume, 1e-3 / 6, 1e-12);
  EXPECT_INPUT_ERROR(LoadObject({"mug", "detailed", "m"}, {}), "detailed");
}

}  // namespace
}  // namespace graspx::experience
