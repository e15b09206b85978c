// The shared inputs: units, thread counts, loading objects.
#include "graspx/experience/inputs.h"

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
