// Loading hand models: URDF (urdfdom) + .hand.json description (nlohmann).
#include "graspx/hands/library.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>
#include <nlohmann/json.hpp>

#include "graspx/core/data_dir.h"
#include "graspx/hands/grasp_mapping.h"

namespace graspx::hands {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// Error context: the file and the JSON field being read.
struct Ctx {
  std::string file;
  [[noreturn]] void Fail(const std::string& field, const std::string& what) const {
    throw std::invalid_argument(file + ": field '" + field + "': " + what);
  }
};

const json& Get(const Ctx& ctx, const json& obj, const std::string& key, const std::string& path) {
  if (!obj.is_object()) ctx.Fail(path, "expected an object");
  auto it = obj.find(key);
  if (it == obj.end()) ctx.Fail(path.empty() ? key : path + "." + key, "missing");
  return *it;
}

double Num(const Ctx& ctx, const json& v, const std::string& path) {
  if (!v.is_number()) ctx.Fail(path, "expected a number");
  const double x = v.get<double>();
  if (!std::isfinite(x)) ctx.Fail(path, "not finite");
  return x;
}

double NumOr(const Ctx& ctx, const json& obj, const std::string& key, const std::string& path,
             double fallback) {
  auto it = obj.find(key);
  return it == obj.end() ? fallback : Num(ctx, *it, path + "." + key);
}

std::string Str(const Ctx& ctx, const json& v, const std::string& path) {
  if (!v.is_string()) ctx.Fail(path, "expected a string");
  return v.get<std::string>();
}

const json& Array(const Ctx& ctx, const json& v, const std::string& path) {
  if (!v.is_array()) ctx.Fail(path, "expected an array");
  return v;
}

Eigen::VectorXd Vec(const Ctx& ctx, const json& v, const std::string& path, int n) {
  Array(ctx, v, path);
  if (static_cast<int>(v.size()) != n)
    ctx.Fail(path, "expected " + std::to_string(n) + " numbers, got " + std::to_string(v.size()));
  Eigen::VectorXd out(n);
  for (int i = 0; i < n; ++i) out[i] = Num(ctx, v[i], path + "[" + std::to_string(i) + "]");
  return out;
}

Eigen::Matrix3d Rpy(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

/// {"xyz": [3], "rpy": [3]} (both optional, default 0) -> pose.
Eigen::Isometry3d Pose(const Ctx& ctx, const json& obj, const std::string& path) {
  if (!obj.is_object()) ctx.Fail(path, "expected an object");
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  if (obj.contains("xyz")) X.translation() = Vec(ctx, obj["xyz"], path + ".xyz", 3);
  if (obj.contains("rpy")) {
    const Eigen::Vector3d rpy = Vec(ctx, obj["rpy"], path + ".rpy", 3);
    X.linear() = Rpy(rpy.x(), rpy.y(), rpy.z());
  }
  return X;
}

Eigen::Isometry3d FromUrdf(const urdf::Pose& pose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  Eigen::Quaterniond q(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  if (!(q.norm() > 0.0)) q = Eigen::Quaterniond::Identity();
  X.linear() = q.normalized().toRotationMatrix();
  return X;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument(path + ": cannot read file");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Collects urdfdom's console_bridge messages instead of printing them, so
/// that a malformed URDF produces one error message (ours) naming the file.
class CaptureHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) {
      if (!errors.empty()) errors += "; ";
      errors += text;
    }
  }
  std::string errors;
};

/// Parses URDF text; throws std::invalid_argument naming `file` on failure.
urdf::ModelInterfaceSharedPtr ParseUrdf(const std::string& file, const std::string& text) {
  static std::mutex mutex;  // console_bridge's handler is process-global
  std::lock_guard<std::mutex> lock(mutex);
  CaptureHandler capture;
  console_bridge::OutputHandler* previous = console_bridge::getOutputHandler();
  console_bridge::useOutputHandler(&capture);
  urdf::ModelInterfaceSharedPtr model;
  std::string what;
  try {
    model = urdf::parseURDF(text);
  } catch (const std::exception& e) {
    what = e.what();
  }
  console_bridge::useOutputHandler(previous);
  if (!model) {
    std::string detail = !what.empty() ? what : capture.errors;
    for (char& c : detail)
      if (c == '\n' || c == '\r') c = ' ';
    throw std::invalid_argument(file + ": malformed URDF" + (detail.empty() ? "" : ": " + detail));
  }
  return model;
}

/// Where a URDF link ended up in the model (fixed joints are merged).
struct LinkRef {
  int index = -1;
  Eigen::Isometry3d X_ML = Eigen::Isometry3d::Identity();  ///< URDF link in model link
};

/// Adds the URDF link's inertia and collision geometry to model link `link`.
void MergeUrdfLink(const std::string& urdf_file, const urdf::Link& ulink,
                   const Eigen::Isometry3d& X_ML, Link* link) {
  if (ulink.inertial) {
    const urdf::Inertial& in = *ulink.inertial;
    const Eigen::Isometry3d X_MI = X_ML * FromUrdf(in.origin);
    Eigen::Matrix3d I_I;
    I_I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    const Eigen::Matrix3d I_M = X_MI.linear() * I_I * X_MI.linear().transpose();
    const double m1 = link->mass, m2 = in.mass;
    if (!(m2 >= 0.0))
      throw std::invalid_argument(urdf_file + ": link '" + ulink.name + "': negative mass");
    const double m = m1 + m2;
    if (m > 0.0) {
      const Eigen::Vector3d c1 = link->p_LLcm, c2 = X_MI.translation();
      const Eigen::Vector3d c = (m1 * c1 + m2 * c2) / m;
      auto shift = [](double mass, const Eigen::Vector3d& d) {
        return mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
      };
      link->I_LLcm = link->I_LLcm + shift(m1, c1 - c) + I_M + shift(m2, c2 - c);
      link->p_LLcm = c;
    }
    link->mass = m;
  }
  for (const urdf::CollisionSharedPtr& col : ulink.collision_array) {
    if (!col || !col->geometry) continue;
    Shape shape;
    shape.X_LS = X_ML * FromUrdf(col->origin);
    switch (col->geometry->type) {
      case urdf::Geometry::BOX: {
        const auto& box = static_cast<const urdf::Box&>(*col->geometry);
        shape.kind = Shape::kBox;
        shape.size = Eigen::Vector3d(box.dim.x, box.dim.y, box.dim.z);
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& cyl = static_cast<const urdf::Cylinder&>(*col->geometry);
        shape.kind = Shape::kCylinder;
        shape.size = Eigen::Vector3d(cyl.radius, cyl.radius, cyl.length);
        break;
      }
      case urdf::Geometry::SPHERE: {
        const auto& sph = static_cast<const urdf::Sphere&>(*col->geometry);
        shape.kind = Shape::kSphere;
        shape.size = Eigen::Vector3d::Constant(sph.radius);
        break;
      }
      default:
        throw std::invalid_argument(urdf_file + ": link '" + ulink.name +
                                    "': only box, cylinder and sphere collision geometry is "
                                    "supported (capsules go in the hand JSON)");
    }
    if (!(shape.size.minCoeff() > 0.0))
      throw std::invalid_argument(urdf_file + ": link '" + ulink.name +
                                  "': collision geometry with non-positive size");
    link->collision.push_back(shape);
  }
}

/// Builds links and joints from the URDF (depth first, children sorted by
/// joint name; fixed joints merged into their parent link).
void BuildTree(const std::string& urdf_file, const urdf::ModelInterface& model,
               HandModel::Data* data, std::map<std::string, LinkRef>* link_refs,
               std::map<std::string, urdf::JointConstSharedPtr>* urdf_joints) {
  const urdf::LinkConstSharedPtr root = model.getRoot();
  if (!root) throw std::invalid_argument(urdf_file + ": URDF has no root link");
  std::function<void(const urdf::Link&, int, const Eigen::Isometry3d&)> visit =
      [&](const urdf::Link& ulink, int index, const Eigen::Isometry3d& X_ML) {
        (*link_refs)[ulink.name] = {index, X_ML};
        MergeUrdfLink(urdf_file, ulink, X_ML, &data->links[index]);
        std::vector<urdf::JointSharedPtr> children = ulink.child_joints;
        std::sort(children.begin(), children.end(),
                  [](const auto& a, const auto& b) { return a->name < b->name; });
        for (const urdf::JointSharedPtr& ujoint : children) {
          const urdf::LinkConstSharedPtr child = model.getLink(ujoint->child_link_name);
          if (!child)
            throw std::invalid_argument(urdf_file + ": joint '" + ujoint->name +
                                        "': unknown child link");
          const Eigen::Isometry3d X_MJ = X_ML * FromUrdf(ujoint->parent_to_joint_origin_transform);
          if (ujoint->type == urdf::Joint::FIXED) {
            visit(*child, index, X_MJ);
            continue;
          }
          if (ujoint->type != urdf::Joint::REVOLUTE)
            throw std::invalid_argument(urdf_file + ": joint '" + ujoint->name +
                                        "': only revolute and fixed joints are supported");
          Joint joint;
          joint.name = ujoint->name;
          joint.parent_link = index;
          joint.X_PJ = X_MJ;
          Eigen::Vector3d axis(ujoint->axis.x, ujoint->axis.y, ujoint->axis.z);
          if (!(axis.norm() > 1e-12))
            throw std::invalid_argument(urdf_file + ": joint '" + ujoint->name + "': zero axis");
          joint.axis_J = axis.normalized();
          if (!ujoint->limits)
            throw std::invalid_argument(urdf_file + ": joint '" + ujoint->name +
                                        "': revolute joint without <limit>");
          joint.lower = ujoint->limits->lower;
          joint.upper = ujoint->limits->upper;
          if (!(joint.lower <= joint.upper))
            throw std::invalid_argument(urdf_file + ": joint '" + ujoint->name +
                                        "': lower limit above upper limit");
          joint.max_effort = ujoint->limits->effort;
          joint.max_velocity = ujoint->limits->velocity;
          if (ujoint->dynamics) {
            joint.damping = ujoint->dynamics->damping;
            joint.friction = ujoint->dynamics->friction;
          }
          const int child_index = static_cast<int>(data->links.size());
          joint.child_link = child_index;
          Link link;
          link.name = child->name;
          link.parent_joint = static_cast<int>(data->joints.size());
          data->links.push_back(link);
          data->joints.push_back(joint);
          (*urdf_joints)[joint.name] = ujoint;
          visit(*child, child_index, Eigen::Isometry3d::Identity());
        }
      };
  Link root_link;
  root_link.name = root->name;
  data->links.push_back(root_link);
  visit(*root, 0, Eigen::Isometry3d::Identity());
}

/// Reads a per-DOF vector: an array of num_dofs numbers or an object naming
/// every DOF.
Eigen::VectorXd DofVector(const Ctx& ctx, const json& v, const std::string& path,
                          const std::vector<Dof>& dofs) {
  const int n = static_cast<int>(dofs.size());
  if (v.is_array()) {
    if (static_cast<int>(v.size()) != n)
      ctx.Fail(path, "has " + std::to_string(v.size()) + " values, the hand has " +
                         std::to_string(n) + " DOFs");
    return Vec(ctx, v, path, n);
  }
  if (!v.is_object()) ctx.Fail(path, "expected an array or an object keyed by DOF name");
  Eigen::VectorXd out(n);
  for (int d = 0; d < n; ++d) {
    auto it = v.find(dofs[d].name);
    if (it == v.end()) ctx.Fail(path, "missing DOF '" + dofs[d].name + "'");
    out[d] = Num(ctx, *it, path + "." + dofs[d].name);
  }
  for (auto it = v.begin(); it != v.end(); ++it) {
    bool known = false;
    for (const Dof& dof : dofs) known = known || dof.name == it.key();
    if (!known) ctx.Fail(path, "unknown DOF '" + it.key() + "'");
  }
  return out;
}

HandModel LoadDescription(const std::string& json_path) {
  Ctx ctx{json_path};
  std::error_code ec;
  if (!fs::is_regular_file(json_path, ec))
    throw std::invalid_argument("hand description file not found: " + json_path);
  json doc;
  try {
    doc = json::parse(ReadFile(json_path));
  } catch (const json::exception& e) {
    throw std::invalid_argument(json_path + ": malformed JSON: " + e.what());
  }
  if (!doc.is_object()) ctx.Fail("", "top level must be an object");

  HandModel::Data data;
  data.description_path = json_path;
  data.name = Str(ctx, Get(ctx, doc, "name", ""), "name");
  if (data.name.empty()) ctx.Fail("name", "empty");

  // URDF.
  const std::string urdf_rel = Str(ctx, Get(ctx, doc, "urdf", ""), "urdf");
  const fs::path urdf_path = fs::path(json_path).parent_path() / urdf_rel;
  data.urdf_path = urdf_path.string();
  if (!fs::is_regular_file(urdf_path, ec))
    ctx.Fail("urdf", "URDF file not found: " + data.urdf_path);
  const urdf::ModelInterfaceSharedPtr model = ParseUrdf(data.urdf_path, ReadFile(data.urdf_path));
  std::map<std::string, LinkRef> link_refs;
  std::map<std::string, urdf::JointConstSharedPtr> urdf_joints;
  BuildTree(data.urdf_path, *model, &data, &link_refs, &urdf_joints);
  auto find_link = [&](const json& v, const std::string& path) -> const LinkRef& {
    const std::string name = Str(ctx, v, path);
    auto it = link_refs.find(name);
    if (it == link_refs.end()) ctx.Fail(path, "unknown link '" + name + "'");
    return it->second;
  };
  auto find_joint = [&](const std::string& name, const std::string& path) {
    for (size_t j = 0; j < data.joints.size(); ++j)
      if (data.joints[j].name == name) return static_cast<int>(j);
    ctx.Fail(path, "unknown joint '" + name + "' (not a revolute joint of " + data.urdf_path + ")");
  };

  // Palm frame, in the root link frame H (optionally relative to another link at q = 0 is not
  // supported: the palm is rigid with the root).
  {
    const json& palm = Get(ctx, doc, "palm_frame", "");
    data.X_HP = Pose(ctx, palm, "palm_frame");
    if (palm.contains("link")) {
      const LinkRef& ref = find_link(palm["link"], "palm_frame.link");
      if (ref.index != 0) ctx.Fail("palm_frame.link", "the palm frame must be on the root link");
      data.X_HP = ref.X_ML * data.X_HP;
    }
  }

  // DOFs.
  const json& dofs = Array(ctx, Get(ctx, doc, "dofs", ""), "dofs");
  std::map<int, std::string> joint_owner;  // joint -> DOF listing it
  for (size_t d = 0; d < dofs.size(); ++d) {
    const std::string path = "dofs[" + std::to_string(d) + "]";
    const json& jd = dofs[d];
    if (!jd.is_object()) ctx.Fail(path, "expected an object");
    Dof dof;
    dof.name = Str(ctx, Get(ctx, jd, "name", path), path + ".name");
    const json& joints = Array(ctx, Get(ctx, jd, "joints", path), path + ".joints");
    if (joints.empty()) ctx.Fail(path + ".joints", "empty");
    for (size_t c = 0; c < joints.size(); ++c) {
      const std::string cpath = path + ".joints[" + std::to_string(c) + "]";
      Coupling k;
      k.joint = find_joint(Str(ctx, Get(ctx, joints[c], "joint", cpath), cpath + ".joint"),
                           cpath + ".joint");
      k.ratio = NumOr(ctx, joints[c], "ratio", cpath, 1.0);
      k.offset = NumOr(ctx, joints[c], "offset", cpath, 0.0);
      if (k.ratio == 0.0) ctx.Fail(cpath + ".ratio", "must not be 0");
      auto [owner, inserted] = joint_owner.emplace(k.joint, dof.name);
      if (!inserted)
        ctx.Fail(cpath + ".joint", "joint '" + data.joints[k.joint].name +
                                       "' is driven by two DOFs ('" + owner->second + "' and '" +
                                       dof.name + "')");
      dof.joints.push_back(k);
    }
    if (jd.contains("breakaway")) {
      if (!jd["breakaway"].is_boolean()) ctx.Fail(path + ".breakaway", "expected true or false");
      dof.breakaway = jd["breakaway"].get<bool>();
    }
    dof.breakaway_torque = NumOr(ctx, jd, "breakaway_torque", path, 0.0);
    if (dof.breakaway && !(dof.breakaway_torque > 0.0))
      ctx.Fail(path + ".breakaway_torque", "must be > 0 for a breakaway DOF");
    if (dof.breakaway && dof.joints.size() < 2)
      ctx.Fail(path + ".joints", "a breakaway DOF needs a proximal and at least one distal joint");
    data.dofs.push_back(dof);
  }
  // Joints coupled by <mimic> tags and not listed in a DOF follow their master's DOF.
  for (bool progress = true; progress;) {
    progress = false;
    std::vector<int> driven(data.joints.size(), -1);
    std::vector<const Coupling*> coupling(data.joints.size(), nullptr);
    for (size_t d = 0; d < data.dofs.size(); ++d)
      for (const Coupling& k : data.dofs[d].joints) {
        driven[k.joint] = static_cast<int>(d);
        coupling[k.joint] = &k;
      }
    for (size_t j = 0; j < data.joints.size(); ++j) {
      if (driven[j] != -1) continue;
      const urdf::JointConstSharedPtr& uj = urdf_joints.at(data.joints[j].name);
      if (!uj->mimic) continue;
      int master = -1;
      for (size_t m = 0; m < data.joints.size(); ++m)
        if (data.joints[m].name == uj->mimic->joint_name) master = static_cast<int>(m);
      if (master < 0)
        throw std::invalid_argument(data.urdf_path + ": joint '" + data.joints[j].name +
                                    "' mimics unknown joint '" + uj->mimic->joint_name + "'");
      if (driven[master] == -1) continue;
      Coupling k;
      k.joint = static_cast<int>(j);
      k.ratio = uj->mimic->multiplier * coupling[master]->ratio;
      k.offset = uj->mimic->multiplier * coupling[master]->offset + uj->mimic->offset;
      data.dofs[driven[master]].joints.push_back(k);
      progress = true;
      break;  // pointers into the DOF vectors are stale now
    }
  }
  for (size_t j = 0; j < data.joints.size(); ++j) {
    bool found = false;
    for (const Dof& dof : data.dofs)
      for (const Coupling& k : dof.joints) found = found || k.joint == static_cast<int>(j);
    if (!found)
      ctx.Fail("dofs", "joint '" + data.joints[j].name +
                           "' is driven by no DOF (list it in a DOF or give it a <mimic>)");
  }
  // DOF limits: given, or the range in which every coupled joint stays within its limits.
  for (size_t d = 0; d < data.dofs.size(); ++d) {
    Dof& dof = data.dofs[d];
    const std::string path = "dofs[" + std::to_string(d) + "]";
    double lo = -std::numeric_limits<double>::infinity(), hi = -lo;
    for (const Coupling& k : dof.joints) {
      const Joint& joint = data.joints[k.joint];
      double a = (joint.lower - k.offset) / k.ratio, b = (joint.upper - k.offset) / k.ratio;
      if (a > b) std::swap(a, b);
      lo = std::max(lo, a);
      hi = std::min(hi, b);
    }
    dof.lower = NumOr(ctx, dofs[d], "lower", path, lo);
    dof.upper = NumOr(ctx, dofs[d], "upper", path, hi);
    if (!(dof.lower <= dof.upper))
      ctx.Fail(path, "empty DOF range (lower > upper or incompatible joint limits)");
  }

  // Extra collision capsules.
  if (doc.contains("collision_capsules")) {
    const json& caps = Array(ctx, doc["collision_capsules"], "collision_capsules");
    for (size_t i = 0; i < caps.size(); ++i) {
      const std::string path = "collision_capsules[" + std::to_string(i) + "]";
      const LinkRef& ref = find_link(Get(ctx, caps[i], "link", path), path + ".link");
      Shape s;
      s.kind = Shape::kCapsule;
      const double r = Num(ctx, Get(ctx, caps[i], "radius", path), path + ".radius");
      const double len = Num(ctx, Get(ctx, caps[i], "length", path), path + ".length");
      if (!(r > 0.0) || !(len > 0.0)) ctx.Fail(path, "radius and length must be > 0");
      s.size = Eigen::Vector3d(r, r, len);
      s.X_LS = ref.X_ML * Pose(ctx, caps[i], path);
      data.links[ref.index].collision.push_back(s);
    }
  }
  // Tactile sensors.
  if (doc.contains("tactile_sensors")) {
    const json& sensors = Array(ctx, doc["tactile_sensors"], "tactile_sensors");
    for (size_t i = 0; i < sensors.size(); ++i) {
      const std::string path = "tactile_sensors[" + std::to_string(i) + "]";
      const LinkRef& ref = find_link(Get(ctx, sensors[i], "link", path), path + ".link");
      TactileSensor s;
      s.name = Str(ctx, Get(ctx, sensors[i], "name", path), path + ".name");
      s.X_LS = ref.X_ML * Pose(ctx, sensors[i], path);
      s.size = Vec(ctx, Get(ctx, sensors[i], "size", path), path + ".size", 2);
      if (!(s.size.minCoeff() > 0.0)) ctx.Fail(path + ".size", "must be > 0");
      data.links[ref.index].sensors.push_back(s);
      data.links[ref.index].tactile = true;
    }
  }
  // Fingertips.
  if (doc.contains("fingertips")) {
    const json& tips = Array(ctx, doc["fingertips"], "fingertips");
    for (size_t i = 0; i < tips.size(); ++i) {
      const std::string path = "fingertips[" + std::to_string(i) + "]";
      const LinkRef& ref = find_link(Get(ctx, tips[i], "link", path), path + ".link");
      Fingertip tip;
      tip.name = Str(ctx, Get(ctx, tips[i], "name", path), path + ".name");
      tip.link = ref.index;
      tip.p_LT =
          ref.X_ML * Eigen::Vector3d(Vec(ctx, Get(ctx, tips[i], "xyz", path), path + ".xyz", 3));
      data.fingertips.push_back(tip);
    }
  }
  // Grasp types.
  const json& types = Array(ctx, Get(ctx, doc, "grasp_types", ""), "grasp_types");
  for (size_t i = 0; i < types.size(); ++i) {
    const std::string path = "grasp_types[" + std::to_string(i) + "]";
    GraspType g;
    g.name = Str(ctx, Get(ctx, types[i], "name", path), path + ".name");
    const std::string kind = Str(ctx, Get(ctx, types[i], "kind", path), path + ".kind");
    if (kind == "power") {
      g.kind = GraspType::Kind::kPower;
    } else if (kind == "precision") {
      g.kind = GraspType::Kind::kPrecision;
    } else {
      ctx.Fail(path + ".kind", "'" + kind + "' is not 'power' or 'precision'");
    }
    if (types[i].contains("description"))
      g.description = Str(ctx, types[i]["description"], path + ".description");
    g.preshape =
        DofVector(ctx, Get(ctx, types[i], "preshape", path), path + ".preshape", data.dofs);
    g.closing_speed = DofVector(ctx, Get(ctx, types[i], "closing_speed", path),
                                path + ".closing_speed", data.dofs);
    for (int d = 0; d < g.preshape.size(); ++d) {
      if (g.preshape[d] < data.dofs[d].lower - 1e-9 || g.preshape[d] > data.dofs[d].upper + 1e-9)
        ctx.Fail(path + ".preshape." + data.dofs[d].name, "outside the DOF limits");
      g.preshape[d] = std::clamp(g.preshape[d], data.dofs[d].lower, data.dofs[d].upper);
      if (!(g.closing_speed[d] >= 0.0))
        ctx.Fail(path + ".closing_speed." + data.dofs[d].name, "must be >= 0");
    }
    data.grasp_types.push_back(g);
  }
  if (data.grasp_types.empty()) ctx.Fail("grasp_types", "empty");
  // Human grasp mapping (Table I).
  if (doc.contains("human_grasps")) {
    const json& map = Get(ctx, doc, "human_grasps", "");
    if (!map.is_object()) ctx.Fail("human_grasps", "expected an object");
    for (auto it = map.begin(); it != map.end(); ++it) {
      const std::string path = "human_grasps." + it.key();
      std::string human;
      try {
        human = CanonicalHumanGrasp(it.key());
      } catch (const std::invalid_argument& e) {
        ctx.Fail(path, e.what());
      }
      const std::string grasp = Str(ctx, it.value(), path);
      bool known = false;
      for (const GraspType& g : data.grasp_types) known = known || g.name == grasp;
      if (!known) ctx.Fail(path, "unknown grasp type '" + grasp + "'");
      data.human_grasps[human] = grasp;
    }
  }
  try {
    return HandModel(std::move(data));
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(json_path + ": " + e.what());
  }
}

}  // namespace

const std::vector<std::string>& BuiltinHandNames() {
  static const std::vector<std::string> names = {"barrett", "robonaut"};
  return names;
}

std::string BuiltinHandPath(const std::string& name) {
  return (core::DataDir() / "hands" / "models" / name / (name + ".hand.json")).string();
}

HandModel LoadHand(const std::string& name_or_path) {
  const auto& names = BuiltinHandNames();
  if (std::find(names.begin(), names.end(), name_or_path) != names.end())
    return LoadDescription(BuiltinHandPath(name_or_path));
  const bool looks_like_path =
      name_or_path.find('/') != std::string::npos || name_or_path.find('.') != std::string::npos;
  if (!looks_like_path) {
    std::string valid;
    for (const auto& n : names) valid += (valid.empty() ? "" : ", ") + n;
    throw std::invalid_argument("unknown hand '" + name_or_path + "' (built-in hands: " + valid +
                                "; or give a path to a .hand.json file)");
  }
  return LoadDescription(name_or_path);
}

const HandModel& BuiltinHand(const std::string& name) {
  static std::mutex mutex;
  static std::map<std::string, std::unique_ptr<const HandModel>> cache;
  const auto& names = BuiltinHandNames();
  if (std::find(names.begin(), names.end(), name) == names.end()) LoadHand(name);  // throws
  std::lock_guard<std::mutex> lock(mutex);
  auto it = cache.find(name);
  if (it == cache.end())
    it = cache.emplace(name, std::make_unique<const HandModel>(LoadHand(name))).first;
  return *it->second;
}

}  // namespace graspx::hands
