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

#include "graspx/core/data_dir.h"
#include "graspx/core/input_error.h"
#include "graspx/core/json_reader.h"
#include "graspx/hands/grasp_mapping.h"

namespace graspx::hands {
namespace {

namespace fs = std::filesystem;

using core::InputError;
using core::JsonField;

Eigen::VectorXd Vec(const JsonField& f, int n) {
  const std::vector<double> v = f.Numbers(static_cast<std::size_t>(n));
  return Eigen::Map<const Eigen::VectorXd>(v.data(), n);
}

Eigen::Matrix3d Rpy(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

/// {"xyz": [3], "rpy": [3]} (both optional, default 0) -> pose.
Eigen::Isometry3d Pose(const JsonField& obj) {
  obj.Object();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  if (const auto xyz = obj.Find("xyz")) X.translation() = Vec(*xyz, 3);
  if (const auto f = obj.Find("rpy")) {
    const Eigen::Vector3d rpy = Vec(*f, 3);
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
  if (!in) throw InputError(path + ": cannot read file");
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

/// Parses URDF text; throws InputError naming `file` on failure.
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
    throw InputError(file + ": malformed URDF" + (detail.empty() ? "" : ": " + detail));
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
    if (!(m2 >= 0.0)) throw InputError(urdf_file + ": link '" + ulink.name + "': negative mass");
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
    geometry::Shape shape;
    shape.X_FS = X_ML * FromUrdf(col->origin);
    switch (col->geometry->type) {
      case urdf::Geometry::BOX: {
        const auto& box = static_cast<const urdf::Box&>(*col->geometry);
        shape.kind = geometry::ShapeKind::kBox;
        shape.size = Eigen::Vector3d(box.dim.x, box.dim.y, box.dim.z);
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& cyl = static_cast<const urdf::Cylinder&>(*col->geometry);
        shape.kind = geometry::ShapeKind::kCylinder;
        shape.size = Eigen::Vector3d(cyl.radius, cyl.radius, cyl.length);
        break;
      }
      case urdf::Geometry::SPHERE: {
        const auto& sph = static_cast<const urdf::Sphere&>(*col->geometry);
        shape.kind = geometry::ShapeKind::kSphere;
        shape.size = Eigen::Vector3d::Constant(sph.radius);
        break;
      }
      default:
        throw InputError(urdf_file + ": link '" + ulink.name +
                         "': only box, cylinder and sphere collision geometry is "
                         "supported (capsules go in the hand JSON)");
    }
    if (!(shape.size.minCoeff() > 0.0))
      throw InputError(urdf_file + ": link '" + ulink.name +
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
  if (!root) throw InputError(urdf_file + ": URDF has no root link");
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
            throw InputError(urdf_file + ": joint '" + ujoint->name + "': unknown child link");
          const Eigen::Isometry3d X_MJ = X_ML * FromUrdf(ujoint->parent_to_joint_origin_transform);
          if (ujoint->type == urdf::Joint::FIXED) {
            visit(*child, index, X_MJ);
            continue;
          }
          if (ujoint->type != urdf::Joint::REVOLUTE)
            throw InputError(urdf_file + ": joint '" + ujoint->name +
                             "': only revolute and fixed joints are supported");
          Joint joint;
          joint.name = ujoint->name;
          joint.parent_link = index;
          joint.X_PJ = X_MJ;
          Eigen::Vector3d axis(ujoint->axis.x, ujoint->axis.y, ujoint->axis.z);
          if (!(axis.norm() > 1e-12))
            throw InputError(urdf_file + ": joint '" + ujoint->name + "': zero axis");
          joint.axis_J = axis.normalized();
          if (!ujoint->limits)
            throw InputError(urdf_file + ": joint '" + ujoint->name +
                             "': revolute joint without <limit>");
          joint.lower = ujoint->limits->lower;
          joint.upper = ujoint->limits->upper;
          if (!(joint.lower <= joint.upper))
            throw InputError(urdf_file + ": joint '" + ujoint->name +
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
Eigen::VectorXd DofVector(const JsonField& v, const std::vector<Dof>& dofs) {
  const int n = static_cast<int>(dofs.size());
  if (v.IsArray()) {
    if (static_cast<int>(v.Size()) != n)
      v.Fail("has " + std::to_string(v.Size()) + " values, the hand has " + std::to_string(n) +
             " DOFs");
    return Vec(v, n);
  }
  if (!v.IsObject()) v.Fail("expected an array or an object keyed by DOF name");
  Eigen::VectorXd out(n);
  for (int d = 0; d < n; ++d) {
    if (!v.Has(dofs[d].name)) v.Fail("missing DOF '" + dofs[d].name + "'");
    out[d] = v.Get(dofs[d].name).Number();
  }
  for (const std::string& key : v.Keys()) {
    bool known = false;
    for (const Dof& dof : dofs) known = known || dof.name == key;
    if (!known) v.Fail("unknown DOF '" + key + "'");
  }
  return out;
}

/// Links and joints of the URDF a description names, by name.
struct UrdfIndex {
  std::map<std::string, LinkRef> links;
  std::map<std::string, urdf::JointConstSharedPtr> joints;
};

const LinkRef& FindLink(const UrdfIndex& urdf, const JsonField& name) {
  const auto it = urdf.links.find(name.String());
  if (it == urdf.links.end()) name.Fail("unknown link '" + name.String() + "'");
  return it->second;
}

int FindJoint(const HandModel::Data& data, const JsonField& name) {
  const std::string n = name.String();
  for (size_t j = 0; j < data.joints.size(); ++j)
    if (data.joints[j].name == n) return static_cast<int>(j);
  name.Fail("unknown joint '" + n + "' (not a revolute joint of " + data.urdf_path + ")");
}

/// "urdf": loads the URDF beside the description into links and joints.
UrdfIndex LoadUrdf(const JsonField& doc, const std::string& json_path, HandModel::Data* data) {
  const JsonField urdf = doc.Get("urdf");
  const fs::path urdf_path = fs::path(json_path).parent_path() / urdf.String();
  data->urdf_path = urdf_path.string();
  std::error_code ec;
  if (!fs::is_regular_file(urdf_path, ec)) urdf.Fail("URDF file not found: " + data->urdf_path);
  const urdf::ModelInterfaceSharedPtr model = ParseUrdf(data->urdf_path, ReadFile(data->urdf_path));
  UrdfIndex index;
  BuildTree(data->urdf_path, *model, data, &index.links, &index.joints);
  return index;
}

/// "palm_frame": the palm frame in the root link frame H (rigid with the root).
Eigen::Isometry3d PalmFrame(const JsonField& doc, const UrdfIndex& urdf) {
  const JsonField palm = doc.Get("palm_frame");
  Eigen::Isometry3d X_HP = Pose(palm);
  if (const auto link = palm.Find("link")) {
    const LinkRef& ref = FindLink(urdf, *link);
    if (ref.index != 0) link->Fail("the palm frame must be on the root link");
    X_HP = ref.X_ML * X_HP;
  }
  return X_HP;
}

/// One entry of "dofs": its name, coupled joints and breakaway.
Dof ParseDof(const JsonField& jd, const HandModel::Data& data,
             std::map<int, std::string>* joint_owner) {
  jd.Object();
  Dof dof;
  dof.name = jd.Get("name").String();
  const JsonField joints = jd.Get("joints");
  if (joints.Size() == 0) joints.Fail("empty");
  for (size_t c = 0; c < joints.Size(); ++c) {
    const JsonField jc = joints.At(c);
    Coupling k;
    k.joint = FindJoint(data, jc.Get("joint"));
    k.ratio = jc.NumberOr("ratio", 1.0);
    k.offset = jc.NumberOr("offset", 0.0);
    if (k.ratio == 0.0) jc.Get("ratio").Fail("must not be 0");
    auto [owner, inserted] = joint_owner->emplace(k.joint, dof.name);
    if (!inserted)
      jc.Get("joint").Fail("joint '" + data.joints[k.joint].name + "' is driven by two DOFs ('" +
                           owner->second + "' and '" + dof.name + "')");
    dof.joints.push_back(k);
  }
  dof.breakaway = jd.BoolOr("breakaway", false);
  dof.breakaway_torque = jd.NumberOr("breakaway_torque", 0.0);
  if (dof.breakaway && !(dof.breakaway_torque > 0.0))
    jd.Fail("breakaway_torque must be > 0 for a breakaway DOF");
  if (dof.breakaway && dof.joints.size() < 2)
    joints.Fail("a breakaway DOF needs a proximal and at least one distal joint");
  return dof;
}

/// Joints coupled by <mimic> tags and not listed in a DOF follow their
/// master's DOF.
void AddMimicJoints(const UrdfIndex& urdf, HandModel::Data* data) {
  for (bool progress = true; progress;) {
    progress = false;
    std::vector<int> driven(data->joints.size(), -1);
    std::vector<const Coupling*> coupling(data->joints.size(), nullptr);
    for (size_t d = 0; d < data->dofs.size(); ++d)
      for (const Coupling& k : data->dofs[d].joints) {
        driven[k.joint] = static_cast<int>(d);
        coupling[k.joint] = &k;
      }
    for (size_t j = 0; j < data->joints.size(); ++j) {
      if (driven[j] != -1) continue;
      const urdf::JointConstSharedPtr& uj = urdf.joints.at(data->joints[j].name);
      if (!uj->mimic) continue;
      int master = -1;
      for (size_t m = 0; m < data->joints.size(); ++m)
        if (data->joints[m].name == uj->mimic->joint_name) master = static_cast<int>(m);
      if (master < 0)
        throw InputError(data->urdf_path + ": joint '" + data->joints[j].name +
                         "' mimics unknown joint '" + uj->mimic->joint_name + "'");
      if (driven[master] == -1) continue;
      Coupling k;
      k.joint = static_cast<int>(j);
      k.ratio = uj->mimic->multiplier * coupling[master]->ratio;
      k.offset = uj->mimic->multiplier * coupling[master]->offset + uj->mimic->offset;
      data->dofs[driven[master]].joints.push_back(k);
      progress = true;
      break;  // pointers into the DOF vectors are stale now
    }
  }
}

/// "dofs": the DOFs, their couplings (with <mimic> joints) and limits (given,
/// or the range in which every coupled joint stays within its limits).
void ParseDofs(const JsonField& doc, const UrdfIndex& urdf, HandModel::Data* data) {
  const JsonField dofs = doc.Get("dofs").Array();
  std::map<int, std::string> joint_owner;  // joint -> DOF listing it
  for (size_t d = 0; d < dofs.Size(); ++d) {
    data->dofs.push_back(ParseDof(dofs.At(d), *data, &joint_owner));
  }
  AddMimicJoints(urdf, data);
  for (size_t j = 0; j < data->joints.size(); ++j) {
    bool found = false;
    for (const Dof& dof : data->dofs)
      for (const Coupling& k : dof.joints) found = found || k.joint == static_cast<int>(j);
    if (!found)
      dofs.Fail("joint '" + data->joints[j].name +
                "' is driven by no DOF (list it in a DOF or give it a <mimic>)");
  }
  for (size_t d = 0; d < data->dofs.size(); ++d) {
    Dof& dof = data->dofs[d];
    double lo = -std::numeric_limits<double>::infinity(), hi = -lo;
    for (const Coupling& k : dof.joints) {
      const Joint& joint = data->joints[k.joint];
      double a = (joint.lower - k.offset) / k.ratio, b = (joint.upper - k.offset) / k.ratio;
      if (a > b) std::swap(a, b);
      lo = std::max(lo, a);
      hi = std::min(hi, b);
    }
    dof.lower = dofs.At(d).NumberOr("lower", lo);
    dof.upper = dofs.At(d).NumberOr("upper", hi);
    if (!(dof.lower <= dof.upper))
      dofs.At(d).Fail("empty DOF range (lower > upper or incompatible joint limits)");
  }
}

/// "collision_capsules", "tactile_sensors" and "fingertips" (all optional).
void ParseLinkExtras(const JsonField& doc, const UrdfIndex& urdf, HandModel::Data* data) {
  if (const auto caps = doc.Find("collision_capsules")) {
    for (size_t i = 0; i < caps->Size(); ++i) {
      const JsonField c = caps->At(i);
      const LinkRef& ref = FindLink(urdf, c.Get("link"));
      geometry::Shape s;
      s.kind = geometry::ShapeKind::kCapsule;
      const double r = c.Get("radius").Number();
      const double len = c.Get("length").Number();
      if (!(r > 0.0) || !(len > 0.0)) c.Fail("radius and length must be > 0");
      s.size = Eigen::Vector3d(r, r, len);
      s.X_FS = ref.X_ML * Pose(c);
      data->links[ref.index].collision.push_back(s);
    }
  }
  // Link materials: "default" for every link, then per-link names.
  if (const auto mats = doc.Find("link_materials")) {
    mats->Object();
    if (const auto def = mats->Find("default")) {
      const std::string m = def->NonEmptyString();
      for (auto& link : data->links) link.material = m;
    }
    for (const std::string& key : mats->Keys()) {
      if (key == "default") continue;
      const JsonField entry = mats->Get(key);
      const auto it = urdf.links.find(key);
      if (it == urdf.links.end()) entry.Fail("unknown link '" + key + "'");
      data->links[it->second.index].material = entry.NonEmptyString();
    }
  }
  if (const auto sensors = doc.Find("tactile_sensors")) {
    for (size_t i = 0; i < sensors->Size(); ++i) {
      const JsonField js = sensors->At(i);
      const LinkRef& ref = FindLink(urdf, js.Get("link"));
      TactileSensor s;
      s.name = js.Get("name").String();
      s.X_LS = ref.X_ML * Pose(js);
      s.size = Vec(js.Get("size"), 2);
      if (!(s.size.minCoeff() > 0.0)) js.Get("size").Fail("must be > 0");
      s.material = js.StringOr("material", s.material);
      data->links[ref.index].sensors.push_back(s);
      data->links[ref.index].tactile = true;
    }
  }
  if (const auto tips = doc.Find("fingertips")) {
    for (size_t i = 0; i < tips->Size(); ++i) {
      const JsonField jt = tips->At(i);
      const LinkRef& ref = FindLink(urdf, jt.Get("link"));
      Fingertip tip;
      tip.name = jt.Get("name").String();
      tip.link = ref.index;
      tip.p_LT = ref.X_ML * Eigen::Vector3d(Vec(jt.Get("xyz"), 3));
      data->fingertips.push_back(tip);
    }
  }
}

/// One entry of "grasp_types": name, kind, preshape and closing speeds.
GraspType ParseGraspType(const JsonField& jg, const std::vector<Dof>& dofs) {
  GraspType g;
  g.name = jg.Get("name").String();
  const JsonField kind = jg.Get("kind");
  if (kind.String() == "power") {
    g.kind = GraspType::Kind::kPower;
  } else if (kind.String() == "precision") {
    g.kind = GraspType::Kind::kPrecision;
  } else {
    kind.Fail("'" + kind.String() + "' is not 'power' or 'precision'");
  }
  g.description = jg.StringOr("description", "");
  g.thumb = jg.StringOr("thumb", "");
  const JsonField preshape = jg.Get("preshape");
  const JsonField speed = jg.Get("closing_speed");
  g.preshape = DofVector(preshape, dofs);
  g.closing_speed = DofVector(speed, dofs);
  // The field of DOF d in a per-DOF vector (array element or named member).
  auto entry = [&](const JsonField& v, int d) {
    return v.IsArray() ? v.At(d) : v.Get(dofs[d].name);
  };
  for (int d = 0; d < g.preshape.size(); ++d) {
    if (g.preshape[d] < dofs[d].lower - 1e-9 || g.preshape[d] > dofs[d].upper + 1e-9)
      entry(preshape, d).Fail("outside the DOF limits");
    g.preshape[d] = std::clamp(g.preshape[d], dofs[d].lower, dofs[d].upper);
    if (!(g.closing_speed[d] >= 0.0)) entry(speed, d).Fail("must be >= 0");
  }
  return g;
}

/// "grasp_types" and the optional "human_grasps" (Table I) mapping.
void ParseGraspTypes(const JsonField& doc, HandModel::Data* data) {
  const JsonField types = doc.Get("grasp_types");
  for (size_t i = 0; i < types.Size(); ++i) {
    data->grasp_types.push_back(ParseGraspType(types.At(i), data->dofs));
  }
  if (data->grasp_types.empty()) types.Fail("empty");
  const auto map = doc.Find("human_grasps");
  if (!map) return;
  for (const std::string& key : map->Keys()) {
    const JsonField entry = map->Get(key);
    std::string human;
    try {
      human = CanonicalHumanGrasp(key);
    } catch (const InputError& e) {
      entry.Fail(e.what());
    }
    const std::string grasp = entry.String();
    bool known = false;
    for (const GraspType& g : data->grasp_types) known = known || g.name == grasp;
    if (!known) entry.Fail("unknown grasp type '" + grasp + "'");
    data->human_grasps[human] = grasp;
  }
}

HandModel LoadDescription(const std::string& json_path) {
  std::error_code ec;
  if (!fs::is_regular_file(json_path, ec))
    throw InputError("hand description file not found: " + json_path);
  const core::JsonDocument file = core::JsonDocument::Load(json_path);
  const JsonField doc = file.root().Object();
  HandModel::Data data;
  data.description_path = json_path;
  data.name = doc.Get("name").String();
  if (data.name.empty()) doc.Get("name").Fail("empty");
  const UrdfIndex urdf = LoadUrdf(doc, json_path, &data);
  data.X_HP = PalmFrame(doc, urdf);
  ParseDofs(doc, urdf, &data);
  ParseLinkExtras(doc, urdf, &data);
  ParseGraspTypes(doc, &data);
  try {
    return HandModel(std::move(data));
  } catch (const std::invalid_argument& e) {
    throw InputError(json_path + ": " + e.what());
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
    throw InputError("unknown hand '" + name_or_path + "' (built-in hands: " + valid +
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
