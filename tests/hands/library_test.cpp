// Loading hands: built-in models, GRASPX_DATA_DIR, and every kind of bad input.
#include "graspx/hands/library.h"

#include <cstdlib>
#include <filesystem>
#include <functional>

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>
#include <nlohmann/json.hpp>

#include "../test_util.h"
#include "graspx/hands/kinematics.h"

namespace graspx::hands {
namespace {

using namespace graspx::geometry;  // NOLINT: shapes and meshes

namespace fs = std::filesystem;
using graspx::test::ReadFile;
using graspx::test::ScratchDir;
using graspx::test::WriteFile;

fs::path ModelDir(const std::string& hand) {
  return fs::path(GRASPX_SOURCE_DIR) / "hands" / "models" / hand;
}

/// A scratch copy of a built-in hand whose description can be edited.
struct HandCopy {
  ScratchDir dir;
  fs::path json_path;
  nlohmann::json doc;
  explicit HandCopy(const std::string& hand) {
    for (const auto& entry : fs::directory_iterator(ModelDir(hand)))
      fs::copy_file(entry.path(), dir / entry.path().filename().string());
    json_path = dir / (hand + ".hand.json");
    doc = nlohmann::json::parse(ReadFile(json_path));
  }
  HandModel Load() {
    WriteFile(json_path, doc.dump(1));
    return LoadHand(json_path.string());
  }
};

TEST(Library, BuiltinHandsLoad) {
  EXPECT_EQ(BuiltinHandNames(), (std::vector<std::string>{"barrett", "robonaut"}));
  const HandModel barrett = LoadHand("barrett");
  EXPECT_EQ(barrett.name(), "barrett");
  EXPECT_EQ(barrett.num_links(), 9);
  EXPECT_EQ(barrett.num_joints(), 8);
  EXPECT_EQ(barrett.num_dofs(), 4);
  EXPECT_EQ(barrett.link(0).name, "palm");
  EXPECT_EQ(barrett.link(0).parent_joint, -1);
  // Palm frame at the palm surface, +z approach.
  EXPECT_TRUE(barrett.X_HP().translation().isApprox(Eigen::Vector3d(0, 0, 0.08)));
  EXPECT_TRUE(barrett.approach_P().isApprox(Eigen::Vector3d::UnitZ()));
  // Masses from source B; tactile pads on the three distal links only (the
  // seed's sensors; GraspIt!'s Barrett palm is bare plastic).
  EXPECT_DOUBLE_EQ(barrett.link(barrett.FindLink("f1_distal")).mass, 0.041377);
  EXPECT_EQ(barrett.tactile_links().size(), 3u);
  EXPECT_EQ(barrett.link(0).material, "plastic");
  EXPECT_EQ(barrett.link(barrett.FindLink("f1_proximal")).material, "wood");
  for (int l : barrett.tactile_links())
    for (const auto& s : barrett.link(l).sensors) EXPECT_EQ(s.material, "rubber") << s.name;
  for (int l : barrett.tactile_links()) EXPECT_TRUE(barrett.link(l).tactile);
  // Finger links carry capsules from the JSON; the palm its URDF cylinder.
  const Link& prox = barrett.link(barrett.FindLink("f3_proximal"));
  ASSERT_EQ(prox.collision.size(), 1u);
  EXPECT_EQ(prox.collision[0].kind, geometry::ShapeKind::kCapsule);
  EXPECT_EQ(barrett.link(0).collision[0].kind, geometry::ShapeKind::kCylinder);
  EXPECT_NEAR(barrett.link(0).collision[0].size.x(), 0.045, 1e-12);
  for (const Link& link : barrett.links()) {
    EXPECT_GT(link.mass, 0.0) << link.name;
    EXPECT_FALSE(link.collision.empty()) << link.name;
    EXPECT_GT(link.I_LLcm.eigenvalues().real().minCoeff(), 0.0) << link.name;
  }
  // Topological order.
  for (const Joint& j : barrett.joints()) EXPECT_LT(j.parent_link, j.child_link);

  const HandModel robonaut = LoadHand("robonaut");
  EXPECT_EQ(robonaut.num_joints(), 18);
  EXPECT_EQ(robonaut.num_dofs(), 12);
  EXPECT_EQ(robonaut.num_links(), 19);
  EXPECT_EQ(robonaut.tactile_links().size(), 5u);  // the five distal links
  EXPECT_EQ(robonaut.link(0).material, "metal");
  // Sensor normals point out of the link's closing side: at q = 0 the finger
  // pads face +z of H (the palm normal).
  const auto X_HL = ForwardKinematics(robonaut, Eigen::VectorXd::Zero(robonaut.num_joints()));
  const int index = robonaut.FindLink("index_distal");
  const Eigen::Vector3d n =
      X_HL[index].linear() * robonaut.link(index).sensors[0].X_LS.linear().col(2);
  EXPECT_NEAR((n - Eigen::Vector3d::UnitZ()).norm(), 0, 1e-9);
  // Cached instance is the same model.
  EXPECT_EQ(&BuiltinHand("barrett"), &BuiltinHand("barrett"));
  EXPECT_EQ(BuiltinHand("robonaut").num_dofs(), 12);
}

TEST(Library, LoadsFromPathAndDataDirOverride) {
  HandCopy copy("barrett");
  copy.doc["grasp_types"][0]["description"] = "edited";
  const HandModel hand = copy.Load();
  EXPECT_EQ(hand.FindGraspType("wrap").description, "edited");
  EXPECT_EQ(hand.description_path(), copy.json_path.string());

  ScratchDir data;
  fs::create_directories(data / "hands/models/barrett");
  for (const auto& entry : fs::directory_iterator(copy.dir.path()))
    fs::copy_file(entry.path(),
                  data / ("hands/models/barrett/" + entry.path().filename().string()));
  setenv("GRASPX_DATA_DIR", data.path().c_str(), 1);
  const HandModel overridden = LoadHand("barrett");
  unsetenv("GRASPX_DATA_DIR");
  EXPECT_EQ(overridden.FindGraspType("wrap").description, "edited");
  EXPECT_NE(LoadHand("barrett").FindGraspType("wrap").description, "edited");
}

TEST(Library, FixedJointsAreMerged) {
  // A fixed child link folds into its parent: its mass adds and its shape is
  // moved by the fixed joint's origin.
  HandCopy copy("barrett");
  std::string urdf = ReadFile(copy.dir / "barrett.urdf");
  const std::string extra = R"(
  <link name="palm_plate"><inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.1"/>
    <inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.01 0.02 0.03"/></geometry></collision></link>
  <joint name="plate_fixed" type="fixed"><parent link="palm"/><child link="palm_plate"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/></joint>
</robot>)";
  urdf.replace(urdf.rfind("</robot>"), 8, extra);
  WriteFile(copy.dir / "barrett.urdf", urdf);
  const HandModel hand = copy.Load();
  EXPECT_EQ(hand.num_links(), 9);
  const Link& palm = hand.link(0);
  EXPECT_NEAR(palm.mass, 0.50573 + 0.1, 1e-12);
  // Combined centre of mass: (0.50573 * 0.04 + 0.1 * 0.2) / 0.60573.
  EXPECT_NEAR(palm.p_LLcm.z(), (0.50573 * 0.04 + 0.1 * 0.2) / 0.60573, 1e-12);
  ASSERT_EQ(palm.collision.size(), 3u);
  EXPECT_NEAR(palm.collision[2].X_FS.translation().z(), 0.2, 1e-12);
  EXPECT_INPUT_ERROR(hand.FindLink("palm_plate"), "palm_plate");
}

TEST(Library, UnknownHand) {
  EXPECT_INPUT_ERROR(LoadHand("shadow"), "shadow", "barrett", "robonaut");
  EXPECT_INPUT_ERROR(BuiltinHand("shadow"), "shadow");
  EXPECT_INPUT_ERROR(LoadHand("/no/such/dir/x.hand.json"), "/no/such/dir/x.hand.json");
}

TEST(Library, MalformedJson) {
  HandCopy copy("barrett");
  WriteFile(copy.json_path, "{\"name\": \"barrett\", ");
  EXPECT_INPUT_ERROR(LoadHand(copy.json_path.string()), copy.json_path.string(), "malformed JSON");
  WriteFile(copy.json_path, "[1, 2]");
  EXPECT_INPUT_ERROR(LoadHand(copy.json_path.string()), copy.json_path.string());
}

TEST(Library, MalformedUrdf) {
  HandCopy copy("barrett");
  WriteFile(copy.dir / "barrett.urdf", "<robot name=\"x\"><link name=\"a\"></robot");
  EXPECT_INPUT_ERROR(copy.Load(), "barrett.urdf", "malformed URDF");
  // Well-formed XML but a prismatic joint.
  WriteFile(copy.dir / "barrett.urdf",
            "<robot name=\"x\"><link name=\"a\"/><link name=\"b\"/><joint name=\"s\" "
            "type=\"prismatic\"><parent link=\"a\"/><child link=\"b\"/><limit lower=\"0\" "
            "upper=\"1\" effort=\"1\" velocity=\"1\"/></joint></robot>");
  EXPECT_INPUT_ERROR(copy.Load(), "barrett.urdf", "'s'", "revolute");
}

TEST(Library, MissingUrdf) {
  HandCopy copy("barrett");
  fs::remove(copy.dir / "barrett.urdf");
  EXPECT_INPUT_ERROR(copy.Load(), copy.json_path.string(), "urdf", "barrett.urdf");
  copy.doc.erase("urdf");
  EXPECT_INPUT_ERROR(copy.Load(), "urdf: missing");
}

TEST(Library, InconsistentDescriptions) {
  {
    HandCopy copy("barrett");
    copy.doc["dofs"][1]["joints"][1]["joint"] = "f1_nope";
    EXPECT_INPUT_ERROR(copy.Load(), "dofs[1].joints[1].joint", "f1_nope");
  }
  {
    HandCopy copy("barrett");
    copy.doc["grasp_types"][0]["preshape"] = {0.0, 0.0, 0.0};
    EXPECT_INPUT_ERROR(copy.Load(), "grasp_types[0].preshape", "3 values", "4 DOFs");
  }
  {
    HandCopy copy("barrett");
    copy.doc["grasp_types"][1]["closing_speed"].erase("f2");
    EXPECT_INPUT_ERROR(copy.Load(), "grasp_types[1].closing_speed", "f2");
  }
  {
    HandCopy copy("barrett");
    copy.doc["grasp_types"][2]["preshape"]["spread"] = 4.0;
    EXPECT_INPUT_ERROR(copy.Load(), "grasp_types[2].preshape.spread", "limits");
  }
  {
    HandCopy copy("barrett");
    copy.doc["tactile_sensors"][0]["link"] = "wrist";
    EXPECT_INPUT_ERROR(copy.Load(), "tactile_sensors[0].link", "wrist");
  }
  {
    HandCopy copy("barrett");
    copy.doc["grasp_types"][0]["kind"] = "strong";
    EXPECT_INPUT_ERROR(copy.Load(), "grasp_types[0].kind", "strong");
  }
  {
    HandCopy copy("barrett");
    copy.doc["human_grasps"]["Large Diameter"] = "fist";
    EXPECT_INPUT_ERROR(copy.Load(), "human_grasps", "fist");
  }
  {
    HandCopy copy("barrett");
    copy.doc["human_grasps"]["Claw"] = "wrap";
    EXPECT_INPUT_ERROR(copy.Load(), "human_grasps.Claw", "unknown human grasp");
  }
  {
    // A joint driven by no DOF.
    HandCopy copy("barrett");
    copy.doc["dofs"][0]["joints"].erase(1);
    EXPECT_INPUT_ERROR(copy.Load(), "f2_spread", "no DOF");
  }
  {
    // A joint driven by two DOFs.
    HandCopy copy("barrett");
    copy.doc["dofs"][2]["joints"][0]["joint"] = "f1_prox";
    EXPECT_INPUT_ERROR(copy.Load(), "dofs[2].joints[0].joint", "f1_prox", "two DOFs");
  }
  {
    // A breakaway DOF without a distal joint.
    HandCopy copy("barrett");
    copy.doc["dofs"][3]["joints"].erase(1);
    EXPECT_INPUT_ERROR(copy.Load(), "dofs[3].joints", "breakaway");
  }
  {
    HandCopy copy("barrett");
    copy.doc["collision_capsules"][0]["radius"] = -1;
    EXPECT_INPUT_ERROR(copy.Load(), "collision_capsules[0]", "radius");
  }
  {
    HandCopy copy("robonaut");
    copy.doc["dofs"][0]["joints"][0].erase("joint");
    EXPECT_INPUT_ERROR(copy.Load(), "dofs[0].joints[0].joint", "missing");
  }
}

TEST(Library, MutatedDescriptionsNeverThrowAnythingElse) {
  // Replace every value of both descriptions in turn by values of the wrong
  // type or range: loading either succeeds or throws core::InputError.
  for (const std::string& hand : BuiltinHandNames()) {
    HandCopy copy(hand);
    const nlohmann::json original = copy.doc;
    const nlohmann::json flat = original.flatten();
    const std::vector<nlohmann::json> replacements = {
        nullptr, "x", -1.0, 1e300, nlohmann::json::array(), true};
    // Every leaf of the Barrett file, every 4th of the (repetitive) Robonaut one.
    const int stride = hand == "barrett" ? 1 : 4;
    int leaf = 0;
    int loaded = 0, rejected = 0;
    for (auto it = flat.begin(); it != flat.end(); ++it) {
      if (leaf++ % stride != 0) continue;
      for (const nlohmann::json& r : replacements) {
        copy.doc = original;
        copy.doc[nlohmann::json::json_pointer(it.key())] = r;
        try {
          copy.Load();
          ++loaded;
        } catch (const core::InputError&) {
          ++rejected;
        } catch (const std::exception& e) {
          ADD_FAILURE() << hand << " " << it.key() << " = " << r.dump() << ": " << e.what();
        }
      }
    }
    EXPECT_GT(rejected, 0);
    EXPECT_GT(loaded, 0);  // e.g. descriptions and benign numbers
  }
}

TEST(Library, TruncatedOrEditedUrdfIsAnInputError) {
  HandCopy copy("robonaut");
  const std::string urdf = ReadFile(copy.dir / "robonaut.urdf");
  std::vector<std::string> variants;
  for (int i = 1; i < 25; ++i) variants.push_back(urdf.substr(0, urdf.size() * i / 25));
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string u = urdf;
    u.replace(u.find(from), from.size(), to);
    return u;
  };
  variants.push_back(replaced("<axis xyz=\"0 0 1\"/>", "<axis xyz=\"0 0 0\"/>"));
  variants.push_back(replaced("lower=\"0\" upper=\"1.2217\"", "lower=\"2\" upper=\"1\""));
  variants.push_back(replaced("<mimic joint=\"index_j2\"", "<mimic joint=\"nope\""));
  variants.push_back(replaced("<parent link=\"palm\"/>", "<parent link=\"nowhere\"/>"));
  variants.push_back(replaced("<box size=\"0.096 0.082 0.03\"/>", "<mesh filename=\"palm.stl\"/>"));
  int rejected = 0;
  for (const std::string& v : variants) {
    WriteFile(copy.dir / "robonaut.urdf", v);
    try {
      LoadHand(copy.json_path.string());
    } catch (const core::InputError& e) {
      ++rejected;
      EXPECT_NE(std::string(e.what()).find("robonaut"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(rejected, static_cast<int>(variants.size()));
}

TEST(HandModel, ConstructorValidates) {
  HandModel::Data data = BuiltinHand("barrett").data();
  data.dofs[1].lower = 3.0;
  data.dofs[1].upper = 1.0;
  EXPECT_THROW(HandModel{data}, std::invalid_argument);
  data = BuiltinHand("barrett").data();
  data.joints[2].axis_J = Eigen::Vector3d(1, 1, 0);
  EXPECT_THROW(HandModel{data}, std::invalid_argument);
  data = BuiltinHand("barrett").data();
  data.grasp_types[0].closing_speed[1] = -1.0;
  EXPECT_THROW(HandModel{data}, std::invalid_argument);
  data = BuiltinHand("barrett").data();
  data.grasp_types[0].thumb = "f4_pad";  // not a tactile sensor of the hand
  EXPECT_THROW(HandModel{data}, std::invalid_argument);
  data = BuiltinHand("barrett").data();
  data.grasp_types[0].thumb = "f3_pad";
  EXPECT_NO_THROW(HandModel{data});
  EXPECT_EQ(BuiltinHand("robonaut").FindGraspType("thumb_wrap").thumb, "thumb_pad");
  EXPECT_EQ(BuiltinHand("barrett").FindGraspType("wrap").thumb, "");
  data = BuiltinHand("barrett").data();
  EXPECT_NO_THROW(HandModel{data});
  EXPECT_INPUT_ERROR(BuiltinHand("barrett").FindLink("thumb"), "thumb", "palm");
  EXPECT_INPUT_ERROR(BuiltinHand("barrett").FindJoint("j99"), "j99");
  EXPECT_INPUT_ERROR(BuiltinHand("barrett").FindDof("f4"), "f4", "spread");
}

}  // namespace
}  // namespace graspx::hands
