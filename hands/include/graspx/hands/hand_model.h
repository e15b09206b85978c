#pragma once
/// @file
/// The constant model of a robotic hand: links with collision geometry and
/// mass properties, revolute joints, actuated degrees of freedom (DOFs) with
/// their couplings, the palm frame, tactile sensors and grasp types.
///
/// Hands are data: a HandModel is built from a URDF plus a `.hand.json`
/// description by graspx::hands::LoadHand (library.h); see docs/hands.md.
///
/// Frames and conventions:
///  - H: the hand base frame, i.e. the URDF root link's frame.
///  - L: a link frame (URDF link frame), S: a shape/sensor frame in L.
///  - J: a joint frame; the joint rotates about `axis_J` (unit vector in J).
///  - P: the palm frame, X_HP. Its origin is at the centre of the palm
///    surface and +z_P is the approach direction, pointing out of the palm
///    towards the object; the fingers close towards +z_P.
///  - All lengths in metres, angles in radians, masses in kg, torques in N m.

#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "graspx/geometry/shape.h"

namespace graspx::hands {

/// A rectangular tactile sensor patch on a link surface.
struct TactileSensor {
  std::string name;
  /// Sensor frame in the link frame L: origin at the patch centre on the link
  /// surface, z_S = sensing normal pointing out of the link surface.
  Eigen::Isometry3d X_LS = Eigen::Isometry3d::Identity();
  /// Patch extents along x_S and y_S, metres.
  Eigen::Vector2d size = Eigen::Vector2d::Zero();
  /// Surface material of the patch (a name of planner/materials.h): a contact
  /// on the patch has this material's friction, elsewhere the link's.
  std::string material = "rubber";
};

/// True when the point p_L (in the link frame L, on or near the link's
/// surface) lies on the sensor's patch: its projection onto the patch plane
/// falls inside the size_x by size_y rectangle, on the patch's side of the
/// link (z_S >= -size_x / 2, so that a patch wrapped round a rounded link
/// still holds the contacts on its flanks).
bool OnSensorPatch(const TactileSensor& sensor, const Eigen::Vector3d& p_L);

/// A rigid link.
struct Link {
  std::string name;
  /// Index of the joint whose child this link is; -1 for the root link.
  int parent_joint = -1;
  /// Collision geometry: shapes placed in the link frame L (X_FS = X_LS).
  /// Boxes, cylinders, spheres and capsules (URDF collision elements and the
  /// description's capsules).
  std::vector<geometry::Shape> collision;
  /// Mass (kg).
  double mass = 0.0;
  /// Centre of mass in the link frame (m).
  Eigen::Vector3d p_LLcm = Eigen::Vector3d::Zero();
  /// Rotational inertia about the centre of mass, expressed in L (kg m^2).
  Eigen::Matrix3d I_LLcm = Eigen::Matrix3d::Zero();
  /// Surface material of the link outside its sensor patches (a name of
  /// planner/materials.h).
  std::string material = "metal";
  /// True when the link carries at least one tactile sensor.
  bool tactile = false;
  std::vector<TactileSensor> sensors;
};

/// Surface material of `link` at the point p_L (link frame): the material of
/// the first sensor patch holding the point, else the link's own.
const std::string& MaterialAt(const Link& link, const Eigen::Vector3d& p_L);

/// A revolute joint (the only kind a hand model has; fixed URDF joints are
/// merged into their parent link when loading).
struct Joint {
  std::string name;
  /// Link indices; parent_link < child_link (topological order).
  int parent_link = -1;
  int child_link = -1;
  /// Pose of the joint frame J in the parent link frame at q = 0. The child
  /// link frame coincides with J rotated by q about axis_J: X_PC(q) = X_PJ *
  /// AngleAxis(q, axis_J).
  Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();
  /// Unit rotation axis, expressed in J.
  Eigen::Vector3d axis_J = Eigen::Vector3d::UnitZ();
  /// Position limits (rad), lower <= upper.
  double lower = 0.0;
  double upper = 0.0;
  /// Maximum joint torque (N m), velocity (rad/s), viscous damping
  /// (N m s/rad) and Coulomb friction (N m) from the URDF.
  double max_effort = 0.0;
  double max_velocity = 0.0;
  double damping = 0.0;
  double friction = 0.0;
};

/// One joint driven by a DOF: q_joint = ratio * dof + offset (rad).
struct Coupling {
  int joint = -1;
  double ratio = 1.0;
  double offset = 0.0;
};

/// An actuated degree of freedom.
struct Dof {
  std::string name;
  /// The joints this DOF drives. For a breakaway DOF, joints[0] is the
  /// proximal joint (the one whose link stalls) and joints[1..] are the distal
  /// joints that keep closing after breakaway.
  std::vector<Coupling> joints;
  /// DOF value limits (rad).
  double lower = 0.0;
  double upper = 0.0;
  /// Barrett TorqueSwitch: when the proximal link stalls (its joint torque
  /// exceeds breakaway_torque), the proximal joint is held at its value and
  /// the DOF's distal joints keep closing with the DOF (q = ratio*dof+offset).
  bool breakaway = false;
  /// Proximal joint torque (N m) at which breakaway occurs; 0 if !breakaway.
  double breakaway_torque = 0.0;
};

/// A grasp type (preshape and closing behaviour).
struct GraspType {
  std::string name;
  enum class Kind { kPower, kPrecision };
  Kind kind = Kind::kPower;
  /// DOF values of the preshape, one per DOF (rad), within the DOF limits.
  Eigen::VectorXd preshape;
  /// DOF closing speeds (rad/s), one per DOF, >= 0; 0 = the DOF does not
  /// move during closing. Closing moves each DOF towards its upper limit.
  Eigen::VectorXd closing_speed;
  /// The tactile sensor (pad) of the finger that opposes the others in the
  /// grasp controller (dynamics::ControlledFingers; the seed's Barrett F3),
  /// or empty: derived from the pad normals at the preshape. Declared where
  /// the preshape cannot tell, e.g. the Robonaut thumb wrap, whose open
  /// fingers point along the approach, at right angles to the thumb's pad.
  std::string thumb;
  std::string description;
};

/// "power" or "precision".
std::string KindName(GraspType::Kind kind);

/// A fingertip point (for reporting and tests).
struct Fingertip {
  std::string name;
  /// Link that carries the tip.
  int link = -1;
  /// Tip point in that link's frame (m).
  Eigen::Vector3d p_LT = Eigen::Vector3d::Zero();
};

/// The constant hand model. Immutable once constructed; cheap to copy.
class HandModel {
 public:
  /// Everything a hand model holds; validated by the constructor.
  struct Data {
    std::string name;
    std::vector<Link> links;    ///< links[0] is the root (frame H).
    std::vector<Joint> joints;  ///< topological order.
    std::vector<Dof> dofs;
    Eigen::Isometry3d X_HP = Eigen::Isometry3d::Identity();
    std::vector<GraspType> grasp_types;
    std::vector<Fingertip> fingertips;
    /// Human grasp (canonical name of the seed's Table I, e.g. "Large
    /// Diameter") -> grasp type name of this hand.
    std::map<std::string, std::string> human_grasps;
    /// Files the model was loaded from (empty when built in code).
    std::string urdf_path;
    std::string description_path;
  };

  /// Validates and takes `data`. Throws std::invalid_argument (a caller's
  /// error; LoadHand reports it as core::InputError naming the file) on an
  /// inconsistent model (bad indices, non-topological order, limits with
  /// lower > upper, coupling to an unknown joint, a joint driven by no DOF or
  /// by several, preshape/closing speed of the wrong length or out of range,
  /// non-unit axis, duplicate names, human grasp mapped to an unknown type).
  explicit HandModel(Data data);

  /// An empty placeholder (no links, joints or DOFs) to be assigned a loaded
  /// model later; not a valid hand for kinematics.
  HandModel() = default;

  const std::string& name() const { return data_.name; }

  int num_links() const { return static_cast<int>(data_.links.size()); }
  int num_joints() const { return static_cast<int>(data_.joints.size()); }
  int num_dofs() const { return static_cast<int>(data_.dofs.size()); }

  const std::vector<Link>& links() const { return data_.links; }
  const std::vector<Joint>& joints() const { return data_.joints; }
  const std::vector<Dof>& dofs() const { return data_.dofs; }
  const Link& link(int i) const { return data_.links.at(i); }
  const Joint& joint(int i) const { return data_.joints.at(i); }
  const Dof& dof(int i) const { return data_.dofs.at(i); }

  /// Index lookups; throw core::InputError naming the unknown name and the
  /// valid ones.
  int FindLink(const std::string& name) const;
  int FindJoint(const std::string& name) const;
  int FindDof(const std::string& name) const;

  /// Index of the DOF driving joint `joint`, and the coupling's position in
  /// that DOF's `joints` list.
  int dof_of_joint(int joint) const { return joint_dof_.at(joint); }
  int coupling_of_joint(int joint) const { return joint_coupling_.at(joint); }

  /// Indices of the links carrying tactile sensors, ascending.
  const std::vector<int>& tactile_links() const { return tactile_links_; }

  /// Palm frame P in the hand base frame H.
  const Eigen::Isometry3d& X_HP() const { return data_.X_HP; }
  /// Unit approach direction expressed in P: always +z.
  Eigen::Vector3d approach_P() const { return Eigen::Vector3d::UnitZ(); }

  const std::vector<GraspType>& grasp_types() const { return data_.grasp_types; }
  /// Throws core::InputError naming `name`, the hand and its valid types.
  const GraspType& FindGraspType(const std::string& name) const;

  const std::vector<Fingertip>& fingertips() const { return data_.fingertips; }
  const std::map<std::string, std::string>& human_grasps() const { return data_.human_grasps; }

  /// DOF limits as vectors.
  Eigen::VectorXd dof_lower() const;
  Eigen::VectorXd dof_upper() const;

  const std::string& urdf_path() const { return data_.urdf_path; }
  const std::string& description_path() const { return data_.description_path; }

  const Data& data() const { return data_; }

 private:
  Data data_;
  std::vector<int> joint_dof_;
  std::vector<int> joint_coupling_;
  std::vector<int> tactile_links_;
};

}  // namespace graspx::hands
