// Built-in objects (realistic sizes and masses, the hollow mug) and object
// description JSON parsing, including every kind of bad input.
#include "graspx/objects/library.h"

#include <cmath>
#include <cstdlib>

#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <gtest/gtest.h>

#include "../test_util.h"
#include "graspx/objects/collision.h"

namespace graspx::objects {
namespace {

using namespace graspx::geometry;  // NOLINT: shapes and meshes

namespace fs = std::filesystem;
using Eigen::Vector3d;
using graspx::test::ScratchDir;
using graspx::test::WriteFile;
using graspx::test::YcbDir;

/// True when a small sphere at p_O collides with any collision part.
bool Occupied(const Object& o, const Vector3d& p_O, double r = 0.001) {
  auto probe = std::make_shared<fcl::Sphered>(r);
  fcl::CollisionObjectd b(probe, Eigen::Isometry3d(Eigen::Translation3d(p_O)));
  for (const CollisionPart& part : o.collision_parts()) {
    fcl::CollisionObjectd a(part.geometry, part.X_OP);
    fcl::CollisionRequestd req;
    fcl::CollisionResultd res;
    if (fcl::collide(&a, &b, req, res) > 0) return true;
  }
  return false;
}

TEST(LibraryTest, BuiltinNamesAndModels) {
  const std::vector<std::string> expected = {"bottle", "mug", "orange", "rice_box", "zip_disc_box"};
  EXPECT_EQ(BuiltinObjectNames(), expected);
  for (const auto& name : expected) {
    EXPECT_EQ(BuiltinModels(name), (std::vector<std::string>{"full", "primitive"}));
  }
  EXPECT_INPUT_ERROR(BuiltinModels("teapot"), "teapot");
}

TEST(LibraryTest, BuiltinObjectsAreRealisticAndRestOnTheTable) {
  struct Expect {
    const char* name;
    double mass, height;
  };
  for (const Expect& e :
       {Expect{"bottle", 0.6, 0.22}, Expect{"mug", 0.35, 0.081}, Expect{"rice_box", 1.0, 0.2},
        Expect{"zip_disc_box", 0.15, 0.04}, Expect{"orange", 0.2, 0.074}}) {
    for (const char* model : {"full", "primitive"}) {
      SCOPED_TRACE(std::string(e.name) + "/" + model);
      const Object o = LoadObject(e.name, model);
      EXPECT_EQ(o.name(), e.name);
      EXPECT_EQ(o.model(), model);
      EXPECT_FALSE(o.is_mesh());
      EXPECT_TRUE(o.watertight());
      EXPECT_NEAR(o.mass(), e.mass, 1e-9);
      EXPECT_GT(o.density(), 300);
      EXPECT_LT(o.density(), 3000);
      EXPECT_NEAR(o.bbox_min().z(), 0.0, 1e-12);
      EXPECT_NEAR(o.bbox_max().z(), e.height, 1e-9);
      EXPECT_GE(o.max_radius(), 0.5 * e.height - 1e-12);
      EXPECT_FALSE(o.material().empty());
      EXPECT_TRUE(o.warnings().empty());
      // COM inside the bounding box, on the axis for the axisymmetric ones.
      const Vector3d c = o.mass_properties().p_OScm;
      EXPECT_TRUE((c.array() > o.bbox_min().array()).all() &&
                  (c.array() < o.bbox_max().array()).all());
      // Inertia is symmetric positive definite.
      const Eigen::Matrix3d I = o.mass_properties().I_SScm_O;
      EXPECT_TRUE(I.isApprox(I.transpose()));
      EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I).eigenvalues().minCoeff(), 0);
    }
  }
}

TEST(LibraryTest, FullMugIsHollowWithOpenTopAndHandle) {
  const Object full = LoadObject("mug", "full");
  const Object solid = LoadObject("mug", "primitive");
  // Same frame: axis at the origin, bottom on the table.
  EXPECT_NEAR(solid.bbox_min().x(), -0.04, 1e-12);
  EXPECT_NEAR(full.bbox_min().x(), -0.04, 1e-4);
  EXPECT_GT(full.bbox_max().x(), 0.06);  // the handle on +x
  EXPECT_LT(full.mass_properties().volume, 0.4 * solid.mass_properties().volume);
  // The cavity is empty above the 6 mm bottom, all the way up to the open top.
  for (double z : {0.01, 0.04, 0.078, 0.085}) EXPECT_FALSE(Occupied(full, Vector3d(0, 0, z)));
  EXPECT_TRUE(Occupied(full, Vector3d(0, 0, 0.003)));  // bottom
  // The wall is a tube, 6 mm thick (FCL collides with its surface: the probe
  // reaches both faces from the middle of the wall).
  EXPECT_TRUE(Occupied(full, Vector3d(-0.037, 0, 0.079), 0.0035));  // rim, -x side
  EXPECT_TRUE(Occupied(full, Vector3d(0, 0.037, 0.05), 0.0035));    // wall
  EXPECT_FALSE(Occupied(full, Vector3d(0, 0.0325, 0.05)));          // inside the wall
  EXPECT_FALSE(Occupied(full, Vector3d(0, 0.0415, 0.05)));          // outside the wall
  EXPECT_FALSE(Occupied(full, Vector3d(0.05, 0, 0.043)));           // through the handle
  EXPECT_TRUE(Occupied(full, Vector3d(0.062, 0, 0.043)));           // handle bar
  EXPECT_TRUE(Occupied(solid, Vector3d(0, 0, 0.04)));
  // Centre of mass shifted towards the handle.
  EXPECT_GT(full.mass_properties().p_OScm.x(), 0.0);
}

TEST(LibraryTest, FullBottleHasShoulderNeckAndCap) {
  const Object full = LoadObject("bottle");
  ASSERT_EQ(full.primitives().size(), 4u);
  EXPECT_EQ(full.primitives()[1].kind, ShapeKind::kCone);
  EXPECT_TRUE(Occupied(full, Vector3d(0, 0, 0.215)));    // cap
  EXPECT_FALSE(Occupied(full, Vector3d(0.02, 0, 0.2)));  // beside the neck
  const Object prim = LoadObject("bottle", "primitive");
  EXPECT_EQ(prim.primitives().size(), 2u);
  EXPECT_NEAR(prim.bbox_max().z(), full.bbox_max().z(), 1e-12);
}

TEST(LibraryTest, UnknownNamesModelsAndFilesAreReported) {
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const core::InputError& e) {
      return std::string(e.what());
    }
    return std::string("<no exception>");
  };
  EXPECT_NE(message([] { LoadObject("teapot"); }).find("teapot"), std::string::npos);
  EXPECT_NE(message([] { LoadObject("mug", "detailed"); }).find("detailed"), std::string::npos);
  EXPECT_NE(message([] { LoadObject("/no/such/file.obj"); }).find("/no/such/file.obj"),
            std::string::npos);
  EXPECT_THROW(LoadObject("mug", "full", 0.0), std::invalid_argument);
}

TEST(LibraryTest, MeshFilesAndUnits) {
  const fs::path orange = YcbDir() / "orange/017_orange_google_16k_textured.obj";
  const Object o = LoadObject(orange.string());
  EXPECT_EQ(o.model(), "mesh");
  EXPECT_EQ(o.name(), "017_orange_google_16k_textured");
  EXPECT_TRUE(o.is_mesh());
  EXPECT_TRUE(o.watertight());
  EXPECT_EQ(o.mesh().triangles.size(), 16384u);
  EXPECT_NEAR(o.mass_properties().volume, 202.7e-6, 0.06e-6);
  EXPECT_NEAR(o.bbox_min().z(), 0.0, 1e-15);
  EXPECT_NEAR(o.bbox_min().x() + o.bbox_max().x(), 0.0, 1e-12);
  EXPECT_GT(o.max_radius(), 0.036);
  EXPECT_LT(o.max_radius(), 0.045);
  EXPECT_NO_THROW(LoadObject(orange.string(), "mesh"));
  EXPECT_INPUT_ERROR(LoadObject(orange.string(), "primitive"), "unknown model 'primitive'");
  const Object big = LoadObject(orange.string(), "full", 1000.0);
  EXPECT_NEAR(big.mass_properties().volume, 1e9 * o.mass_properties().volume,
              1e-6 * big.mass_properties().volume);
}

class DescriptionTest : public ::testing::Test {
 protected:
  /// Loads `json` as a description; returns the error message ("" if none).
  std::string Error(const std::string& json, const std::string& model = "full") {
    WriteFile(dir_ / "d.json", json);
    try {
      LoadObject((dir_ / "d.json").string(), model);
    } catch (const core::InputError& e) {
      return e.what();
    }
    return "";
  }
  ScratchDir dir_;
};

TEST_F(DescriptionTest, PrimitivesInMillimetres) {
  WriteFile(dir_ / "can.json", R"({"name": "can", "units": "mm", "density": 1000,
    "material": "metal", "primitives": [
      {"type": "cylinder", "radius": 33, "length": 120, "position": [0, 0, 60]},
      {"type": "box", "size": [10, 20, 5], "position": [0, 0, 122.5], "rpy": [0, 0, 0.5]}]})");
  const Object o = LoadObject((dir_ / "can.json").string());
  EXPECT_EQ(o.name(), "can");
  EXPECT_EQ(o.model(), "file");
  EXPECT_EQ(o.material(), "metal");
  EXPECT_NEAR(o.mass_properties().volume, M_PI * 0.033 * 0.033 * 0.12 + 1e-6, 1e-12);
  EXPECT_NEAR(o.bbox_max().z(), 0.125, 1e-12);
  EXPECT_EQ(DescriptionModels(dir_ / "can.json"), std::vector<std::string>{"file"});
}

TEST_F(DescriptionTest, MeshReferenceIsRelativeToTheFile) {
  fs::create_directories(dir_ / "meshes");
  WriteFile(dir_ / "meshes/tet.obj",
            "v 0 0 0\nv 100 0 0\nv 0 100 0\nv 0 0 100\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  WriteFile(dir_ / "tet.json", R"({"name": "tet", "units": "mm", "mass": 0.5,
    "mesh": "meshes/tet.obj"})");
  const Object o = LoadObject((dir_ / "tet.json").string());
  EXPECT_TRUE(o.is_mesh());
  EXPECT_NEAR(o.mass_properties().volume, 1e-3 / 6, 1e-12);
  EXPECT_NEAR(o.mass(), 0.5, 1e-12);
}

TEST_F(DescriptionTest, BadDescriptionsNameFileAndField) {
  struct Case {
    const char* json;
    const char* expect;  // substring of the message
  };
  const Case cases[] = {
      {"", "malformed JSON"},
      {"{\"name\": \"x\", \"primitives\": [", "malformed JSON"},
      {"[1, 2]", "top level"},
      {R"({"primitives": []})", "primitives"},
      {R"({"primitives": [{"type": "torus", "radius": 1}]})", "primitives[0].type"},
      {R"({"primitives": [{"radius": 1}]})", "primitives[0].type"},
      {R"({"primitives": [{"type": "box", "size": [1, -1, 1]}]})", "primitives[0].size[1]"},
      {R"({"primitives": [{"type": "box", "size": [1, 1]}]})", "primitives[0].size"},
      {R"({"primitives": [{"type": "box", "size": [1, "a", 1]}]})",
       "primitives[0].size: expected 3"},
      {R"({"primitives": [{"type": "sphere", "radius": 0}]})", "primitives[0].radius"},
      {R"({"primitives": [{"type": "sphere", "radius": "big"}]})", "primitives[0].radius"},
      {R"({"primitives": [{"type": "cylinder", "radius": 1}]})", "primitives[0].length"},
      {R"({"primitives": [{"type": "cone", "bottom_radius": 0, "top_radius": 0, "height": 1}]})",
       "primitives[0]"},
      {R"({"primitives": [{"type": "box", "size": [1, 1, 1], "position": [0, 0]}]})",
       "primitives[0].position"},
      {R"({"density": -5, "primitives": [{"type": "sphere", "radius": 1}]})", "density"},
      {R"({"units": "inch", "primitives": [{"type": "sphere", "radius": 1}]})", "units"},
      {R"({"name": 7, "primitives": [{"type": "sphere", "radius": 1}]})", "name"},
      {R"({"name": "x"})", "primitives"},
      {R"({"mesh": "nothere.obj"})", "nothere.obj"},
      {R"({"mesh": 3})", "mesh"},
      {R"({"models": {"full": {"primitives": [{"type": "sphere", "radius": -1}]}}})",
       "models.full.primitives[0].radius"},
      {R"({"models": [1]})", "models"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.json);
    const std::string msg = Error(c.json);
    EXPECT_NE(msg.find("d.json"), std::string::npos) << msg;
    EXPECT_NE(msg.find(c.expect), std::string::npos) << msg;
  }
  const std::string msg = Error(
      R"({"models": {"full": {"primitives": [{"type": "sphere", "radius": 1}]}}})", "primitive");
  EXPECT_NE(msg.find("unknown model 'primitive'"), std::string::npos) << msg;
  EXPECT_NE(Error(R"({"primitives": [{"type": "sphere", "radius": 1}]})", "primitive")
                .find("unknown model"),
            std::string::npos);
}

TEST(LibraryTest, DataDirEnvironmentOverride) {
  ScratchDir dir;
  fs::create_directories(dir / "objects/models");
  WriteFile(dir / "objects/models/pebble.json",
            R"({"name": "pebble", "models": {"full": {"primitives": [
               {"type": "sphere", "radius": 0.01, "position": [0, 0, 0.01]}]}}})");
  ::setenv("GRASPX_DATA_DIR", (dir.path()).c_str(), 1);
  EXPECT_EQ(BuiltinObjectNames(), std::vector<std::string>{"pebble"});
  EXPECT_NEAR(LoadObject("pebble").max_radius(), 0.01, 1e-15);
  ::unsetenv("GRASPX_DATA_DIR");
  EXPECT_EQ(BuiltinObjectNames().size(), 5u);
}

}  // namespace
}  // namespace graspx::objects
