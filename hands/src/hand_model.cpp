#include "graspx/hands/hand_model.h"

#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

#include "graspx/core/input_error.h"

namespace graspx::hands {
namespace {

[[noreturn]] void Fail(const std::string& hand, const std::string& what) {
  throw std::invalid_argument("hand '" + hand + "': " + what);
}

std::string JoinNames(const std::vector<std::string>& names) {
  std::string out;
  for (size_t i = 0; i < names.size(); ++i) out += (i ? ", " : "") + names[i];
  return out;
}

template <typename T>
int FindByName(const std::vector<T>& items, const std::string& name, const std::string& hand,
               const char* what) {
  for (size_t i = 0; i < items.size(); ++i)
    if (items[i].name == name) return static_cast<int>(i);
  std::vector<std::string> names;
  for (const T& item : items) names.push_back(item.name);
  throw core::InputError("hand '" + hand + "' has no " + what + " '" + name +
                         "' (valid: " + JoinNames(names) + ")");
}

bool IsFinite(const Eigen::Isometry3d& X) { return X.matrix().allFinite(); }

}  // namespace

bool OnSensorPatch(const TactileSensor& sensor, const Eigen::Vector3d& p_L) {
  const Eigen::Vector3d p_S = sensor.X_LS.inverse() * p_L;
  return std::abs(p_S.x()) <= 0.5 * sensor.size.x() && std::abs(p_S.y()) <= 0.5 * sensor.size.y() &&
         p_S.z() >= -0.5 * sensor.size.x();
}

const std::string& MaterialAt(const Link& link, const Eigen::Vector3d& p_L) {
  for (const auto& s : link.sensors) {
    if (OnSensorPatch(s, p_L)) return s.material;
  }
  return link.material;
}

std::string KindName(GraspType::Kind kind) {
  return kind == GraspType::Kind::kPower ? "power" : "precision";
}

HandModel::HandModel(Data data) : data_(std::move(data)) {
  const std::string& hand = data_.name;
  if (hand.empty()) Fail(hand, "empty hand name");
  const int nl = num_links(), nj = num_joints(), nd = num_dofs();
  if (nl == 0) Fail(hand, "no links");
  if (data_.links[0].parent_joint != -1) Fail(hand, "link 0 must be the root (parent_joint -1)");
  std::set<std::string> names;
  for (int i = 0; i < nl; ++i) {
    const Link& link = data_.links[i];
    if (!names.insert(link.name).second) Fail(hand, "duplicate link name '" + link.name + "'");
    if (i > 0 && (link.parent_joint < 0 || link.parent_joint >= nj))
      Fail(hand, "link '" + link.name + "' has no valid parent joint");
    if (i > 0 && data_.joints[link.parent_joint].child_link != i)
      Fail(hand, "link '" + link.name + "': parent joint's child is a different link");
    if (!(link.mass >= 0.0) || !std::isfinite(link.mass))
      Fail(hand, "link '" + link.name + "': invalid mass");
    if (!link.I_LLcm.allFinite() || !link.p_LLcm.allFinite())
      Fail(hand, "link '" + link.name + "': invalid inertia");
    for (const geometry::Shape& s : link.collision) {
      try {
        geometry::ValidateShape(s, "link '" + link.name + "': collision shape");
      } catch (const std::invalid_argument& e) {
        Fail(hand, e.what());
      }
    }
    if (link.tactile != !link.sensors.empty())
      Fail(hand, "link '" + link.name + "': tactile flag disagrees with its sensors");
    for (const TactileSensor& s : link.sensors)
      if (!(s.size.minCoeff() > 0.0) || !IsFinite(s.X_LS))
        Fail(hand, "tactile sensor '" + s.name + "': invalid size or pose");
    if (link.tactile) tactile_links_.push_back(i);
  }
  names.clear();
  for (int j = 0; j < nj; ++j) {
    const Joint& joint = data_.joints[j];
    if (!names.insert(joint.name).second) Fail(hand, "duplicate joint name '" + joint.name + "'");
    if (joint.parent_link < 0 || joint.child_link <= joint.parent_link || joint.child_link >= nl)
      Fail(hand, "joint '" + joint.name + "': links not in topological order");
    if (data_.links[joint.child_link].parent_joint != j)
      Fail(hand, "joint '" + joint.name + "': child link does not name it as parent joint");
    if (j > 0 && joint.child_link <= data_.joints[j - 1].child_link)
      Fail(hand, "joint '" + joint.name + "': joints not in topological order");
    if (!(joint.lower <= joint.upper)) Fail(hand, "joint '" + joint.name + "': lower > upper");
    if (!joint.axis_J.allFinite() || std::abs(joint.axis_J.norm() - 1.0) > 1e-9)
      Fail(hand, "joint '" + joint.name + "': axis is not a unit vector");
    if (!IsFinite(joint.X_PJ)) Fail(hand, "joint '" + joint.name + "': invalid origin");
  }
  joint_dof_.assign(nj, -1);
  joint_coupling_.assign(nj, -1);
  names.clear();
  for (int d = 0; d < nd; ++d) {
    const Dof& dof = data_.dofs[d];
    if (!names.insert(dof.name).second) Fail(hand, "duplicate DOF name '" + dof.name + "'");
    if (dof.joints.empty()) Fail(hand, "DOF '" + dof.name + "' drives no joint");
    if (!(dof.lower <= dof.upper) || !std::isfinite(dof.lower) || !std::isfinite(dof.upper))
      Fail(hand, "DOF '" + dof.name + "': invalid limits");
    if (dof.breakaway && (dof.joints.size() < 2 || !(dof.breakaway_torque > 0.0)))
      Fail(hand, "DOF '" + dof.name +
                     "': breakaway needs a proximal and a distal joint and a positive torque");
    for (size_t c = 0; c < dof.joints.size(); ++c) {
      const Coupling& coupling = dof.joints[c];
      if (coupling.joint < 0 || coupling.joint >= nj)
        Fail(hand, "DOF '" + dof.name + "': coupling to an unknown joint");
      if (!std::isfinite(coupling.ratio) || coupling.ratio == 0.0 ||
          !std::isfinite(coupling.offset))
        Fail(hand, "DOF '" + dof.name + "': invalid coupling ratio/offset");
      if (joint_dof_[coupling.joint] != -1)
        Fail(hand, "joint '" + data_.joints[coupling.joint].name + "' is driven by two DOFs");
      joint_dof_[coupling.joint] = d;
      joint_coupling_[coupling.joint] = static_cast<int>(c);
    }
  }
  for (int j = 0; j < nj; ++j)
    if (joint_dof_[j] == -1) Fail(hand, "joint '" + data_.joints[j].name + "' is driven by no DOF");
  if (!IsFinite(data_.X_HP)) Fail(hand, "invalid palm frame");
  names.clear();
  for (const GraspType& g : data_.grasp_types) {
    if (!names.insert(g.name).second) Fail(hand, "duplicate grasp type '" + g.name + "'");
    if (g.preshape.size() != nd || g.closing_speed.size() != nd) {
      std::ostringstream msg;
      msg << "grasp type '" << g.name << "': preshape/closing_speed have " << g.preshape.size()
          << "/" << g.closing_speed.size() << " values, the hand has " << nd << " DOFs";
      Fail(hand, msg.str());
    }
    bool thumb_found = g.thumb.empty();
    for (const Link& link : data_.links)
      for (const TactileSensor& pad : link.sensors)
        thumb_found = thumb_found || pad.name == g.thumb;
    if (!thumb_found)
      Fail(hand, "grasp type '" + g.name + "': thumb '" + g.thumb + "' is not a tactile sensor");
    for (int d = 0; d < nd; ++d) {
      const Dof& dof = data_.dofs[d];
      if (!(g.preshape[d] >= dof.lower - 1e-12 && g.preshape[d] <= dof.upper + 1e-12))
        Fail(hand,
             "grasp type '" + g.name + "': preshape of DOF '" + dof.name + "' outside its limits");
      if (!(g.closing_speed[d] >= 0.0) || !std::isfinite(g.closing_speed[d]))
        Fail(hand, "grasp type '" + g.name + "': closing speed of DOF '" + dof.name +
                       "' must be finite and >= 0");
    }
  }
  for (const Fingertip& tip : data_.fingertips)
    if (tip.link < 0 || tip.link >= nl || !tip.p_LT.allFinite())
      Fail(hand, "fingertip '" + tip.name + "': invalid link or point");
  for (const auto& [human, grasp] : data_.human_grasps) {
    bool found = false;
    for (const GraspType& g : data_.grasp_types) found = found || g.name == grasp;
    if (!found)
      Fail(hand, "human grasp '" + human + "' maps to unknown grasp type '" + grasp + "'");
  }
}

int HandModel::FindLink(const std::string& name) const {
  return FindByName(data_.links, name, data_.name, "link");
}
int HandModel::FindJoint(const std::string& name) const {
  return FindByName(data_.joints, name, data_.name, "joint");
}
int HandModel::FindDof(const std::string& name) const {
  return FindByName(data_.dofs, name, data_.name, "DOF");
}

const GraspType& HandModel::FindGraspType(const std::string& name) const {
  for (const GraspType& g : data_.grasp_types)
    if (g.name == name) return g;
  std::vector<std::string> names;
  for (const GraspType& g : data_.grasp_types) names.push_back(g.name);
  throw core::InputError("unknown grasp type '" + name + "' for hand '" + data_.name +
                         "' (valid: " + JoinNames(names) + ")");
}

Eigen::VectorXd HandModel::dof_lower() const {
  Eigen::VectorXd v(num_dofs());
  for (int d = 0; d < num_dofs(); ++d) v[d] = data_.dofs[d].lower;
  return v;
}

Eigen::VectorXd HandModel::dof_upper() const {
  Eigen::VectorXd v(num_dofs());
  for (int d = 0; d < num_dofs(); ++d) v[d] = data_.dofs[d].upper;
  return v;
}

}  // namespace graspx::hands
