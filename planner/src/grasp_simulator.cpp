// Kinematic grasp simulation by conservative advancement on certified
// distances (see grasp_simulator.h, geometry/convex.h and docs/planner.md).
#include "graspx/planner/grasp_simulator.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <stdexcept>

#include "graspx/geometry/collider.h"
#include "graspx/geometry/convex.h"
#include "graspx/geometry/mesh_tree.h"
#include "graspx/hands/kinematics.h"
#include "graspx/planner/materials.h"

namespace graspx::planner {

using Eigen::Isometry3d;
using Eigen::Vector3d;
using Eigen::VectorXd;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Lowest z of the shape placed at X_OS.
double ShapeLowestZ(const geometry::Shape& s, const Isometry3d& X_OS) {
  geometry::Shape placed = s;
  placed.X_FS = X_OS;
  return geometry::Support(placed, -Vector3d::UnitZ()).z();
}

}  // namespace

namespace internal {

struct LinkGeometry {
  std::vector<geometry::Convex> geometry;  // one per shape
  std::vector<geometry::Shape> shapes;
  double mu = 0.5;  // friction against the object
};

/// Exact distance between one link and the object.
struct LinkDistance {
  double distance = kInf;
  Vector3d p_O_object = Vector3d::Zero();  // nearest point on the object, O
  Vector3d p_O_link = Vector3d::Zero();    // nearest point on the link, O
  int part = -1;                           // object primitive (-1 for a mesh)
  int triangle = -1;                       // mesh triangle
};

struct SimulatorData {
  objects::Object object;
  hands::HandModel hand;
  SimulationOptions options;
  std::vector<geometry::Collider> parts;  // object primitives, placed by their X_FS
  std::shared_ptr<geometry::MeshTree> mesh;
  Vector3d centre = Vector3d::Zero();
  double bound_radius = 0.0;
  std::vector<LinkGeometry> links;
  /// Joints upstream of every link (its chain to the root).
  std::vector<std::vector<int>> link_ancestors;
  /// rho[j][l]: bound on the distance of any point of link l from joint j's
  /// origin, valid in every configuration (0 when l is not downstream of j).
  std::vector<std::vector<double>> rho;
  /// downstream[j][l]: link l moves with joint j.
  std::vector<std::vector<bool>> downstream;

  /// Certified distance between one link and the object: `distance` is a
  /// lower bound on the true distance (<= 0 when they may touch).
  LinkDistance Distance(int link, const Isometry3d& X_OL, int* queries) const {
    LinkDistance best;
    for (std::size_t s = 0; s < links[link].geometry.size(); ++s) {
      const LinkDistance d = ShapeDistance(link, static_cast<int>(s), X_OL, queries);
      if (d.distance < best.distance) best = d;
    }
    return best;
  }

  /// As Distance, for one collision shape of the link.
  LinkDistance ShapeDistance(int link, int s, const Isometry3d& X_OL, int* queries) const {
    LinkDistance best;
    const auto& lg = links[link];
    {
      const geometry::PlacedConvex shape{&lg.geometry[s], X_OL * lg.shapes[s].X_FS};
      auto consider = [&](const geometry::Distance& d, int part) {
        const double lb = d.intersecting ? -1.0 : d.lower_bound;
        if (lb < best.distance) {
          best.distance = lb;
          best.p_O_link = d.p_a;
          best.p_O_object = d.p_b;
          best.part = part;
          best.triangle = d.triangle;
        }
      };
      if (mesh) {
        // Far from contact a 25 % slack lower bound is enough; near contact
        // (and for the contact itself) the exact nearest triangle is needed.
        geometry::Distance dm = mesh->Query(shape, kInf, 0.25);
        if (dm.lower_bound < 2 * options.contact_tolerance) dm = mesh->Query(shape);
        consider(dm, -1);
        ++*queries;
      }
      for (std::size_t p = 0; p < parts.size(); ++p) {
        consider(parts[p].Query(shape, object.primitives()[p].X_FS), static_cast<int>(p));
        ++*queries;
      }
    }
    return best;
  }

  double LowestZ(int link, const Isometry3d& X_OL) const {
    double z = kInf;
    for (const auto& s : links[link].shapes) z = std::min(z, ShapeLowestZ(s, X_OL * s.X_FS));
    return z;
  }

  /// Inward (into the object) unit normal at a contact.
  Vector3d InwardNormal(const LinkDistance& d) const {
    Vector3d n_out;
    bool ok = false;
    if (object.is_mesh()) {
      const auto& tri_mesh = object.mesh();
      if (d.triangle >= 0 && d.triangle < static_cast<int>(tri_mesh.triangles.size())) {
        const auto& t = tri_mesh.triangles[d.triangle];
        const Vector3d a = tri_mesh.vertices[t(0)], b = tri_mesh.vertices[t(1)],
                       c = tri_mesh.vertices[t(2)];
        n_out = (b - a).cross(c - a);
        ok = n_out.norm() > 0;
        if (ok) n_out.normalize();
      }
    } else if (d.part >= 0 && d.part < static_cast<int>(object.primitives().size())) {
      Vector3d sep = d.p_O_link - d.p_O_object;
      sep = sep.norm() > 0 ? Vector3d(sep.normalized()) : Vector3d::Zero();
      ok = geometry::OutwardNormal(object.primitives()[d.part], d.p_O_object, sep, &n_out);
    }
    if (!ok) {
      // No analytic normal: the direction between the nearest points.
      n_out = d.p_O_link - d.p_O_object;
      if (n_out.norm() == 0) n_out = d.p_O_object - centre;
      n_out.normalize();
    }
    return -n_out;
  }

  std::vector<Isometry3d> LinkPoses(const Isometry3d& X_OH, const VectorXd& q) const {
    std::vector<Isometry3d> X_HL = hands::ForwardKinematics(hand, q);
    for (auto& X : X_HL) X = X_OH * X;
    return X_HL;
  }
};

}  // namespace internal

std::string StatusName(GraspStatus status) {
  switch (status) {
    case GraspStatus::kForceClosure:
      return "force_closure";
    case GraspStatus::kNoForceClosure:
      return "no_force_closure";
    case GraspStatus::kNoContact:
      return "no_contact";
    case GraspStatus::kTableCollision:
      return "table_collision";
    case GraspStatus::kUnreachable:
      return "unreachable";
    case GraspStatus::kInitialCollision:
      return "initial_collision";
  }
  return "unknown";
}

const std::vector<GraspStatus>& AllStatuses() {
  static const std::vector<GraspStatus> all = {
      GraspStatus::kForceClosure,   GraspStatus::kNoForceClosure, GraspStatus::kNoContact,
      GraspStatus::kTableCollision, GraspStatus::kUnreachable,    GraspStatus::kInitialCollision};
  return all;
}

GraspSimulator::GraspSimulator(const objects::Object& object, const hands::HandModel& hand,
                               const SimulationOptions& options)
    : data_(std::make_unique<internal::SimulatorData>(
          internal::SimulatorData{object, hand, options, {}, {}, {}, 0.0, {}, {}, {}, {}})) {
  if (!(options.contact_tolerance > 0) || !std::isfinite(options.contact_tolerance)) {
    throw std::invalid_argument("contact tolerance must be a positive finite length (m)");
  }
  if (options.cone_edges < 3) throw std::invalid_argument("cone_edges must be at least 3");
  if (!(options.standoff_margin >= 0) || !std::isfinite(options.standoff_margin)) {
    throw std::invalid_argument("standoff margin must be a non-negative finite length (m)");
  }
  auto& d = *data_;
  if (object.is_mesh()) {
    d.mesh = std::make_shared<geometry::MeshTree>(object.mesh().vertices, object.mesh().triangles);
  } else {
    for (const auto& p : object.primitives()) d.parts.emplace_back(p);
  }
  d.centre = 0.5 * (object.bbox_min() + object.bbox_max());
  d.bound_radius = 0.5 * (object.bbox_max() - object.bbox_min()).norm();

  const int n_links = hand.num_links();
  const int n_joints = hand.num_joints();
  d.links.resize(n_links);
  for (int l = 0; l < n_links; ++l) {
    const auto& link = hand.link(l);
    auto& lg = d.links[l];
    for (const auto& shape : link.collision) {
      lg.geometry.push_back(geometry::ConvexOf(shape));
      lg.shapes.push_back(shape);
    }
    try {
      lg.mu = FrictionCoefficient(object.material(), HandLinkMaterial(link.tactile));
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("object '" + object.name() + "': " + e.what());
    }
  }

  // Chains: the joints upstream of each link.
  d.link_ancestors.assign(n_links, {});
  for (int l = 0; l < n_links; ++l) {
    int j = hand.link(l).parent_joint;
    while (j >= 0) {
      d.link_ancestors[l].push_back(j);
      j = hand.link(hand.joint(j).parent_link).parent_joint;
    }
  }
  // Motion bounds: |p - o_j| <= sum of joint-to-joint offsets down the chain
  // plus the link's own extent about its frame origin (= its joint origin).
  std::vector<double> link_extent(n_links, 0.0);
  for (int l = 0; l < n_links; ++l) {
    for (const auto& s : hand.link(l).collision) {
      link_extent[l] =
          std::max(link_extent[l], s.X_FS.translation().norm() + geometry::BoundingRadius(s));
    }
  }
  d.rho.assign(n_joints, std::vector<double>(n_links, 0.0));
  d.downstream.assign(n_joints, std::vector<bool>(n_links, false));
  for (int l = 0; l < n_links; ++l) {
    const auto& anc = d.link_ancestors[l];  // nearest joint first
    double chain = link_extent[l];
    for (std::size_t i = 0; i < anc.size(); ++i) {
      const int j = anc[i];
      if (i > 0) chain += hand.joint(anc[i - 1]).X_PJ.translation().norm();
      d.rho[j][l] = chain;
      d.downstream[j][l] = true;
    }
  }
}

GraspSimulator::~GraspSimulator() = default;
GraspSimulator::GraspSimulator(GraspSimulator&&) noexcept = default;
GraspSimulator& GraspSimulator::operator=(GraspSimulator&&) noexcept = default;

const objects::Object& GraspSimulator::object() const { return data_->object; }
const hands::HandModel& GraspSimulator::hand() const { return data_->hand; }
const SimulationOptions& GraspSimulator::options() const { return data_->options; }
const Vector3d& GraspSimulator::approach_centre() const { return data_->centre; }
double GraspSimulator::LinkFriction(int link) const { return data_->links.at(link).mu; }

double GraspSimulator::HandObjectDistance(const Isometry3d& X_OH, const VectorXd& joints) const {
  const auto X_OL = data_->LinkPoses(X_OH, joints);
  int queries = 0;
  double best = kInf;
  for (int l = 0; l < data_->hand.num_links(); ++l) {
    best = std::min(best, data_->Distance(l, X_OL[l], &queries).distance);
  }
  return best;
}

double GraspSimulator::HandLowestPoint(const Isometry3d& X_OH, const VectorXd& joints) const {
  const auto X_OL = data_->LinkPoses(X_OH, joints);
  double z = kInf;
  for (int l = 0; l < data_->hand.num_links(); ++l) z = std::min(z, data_->LowestZ(l, X_OL[l]));
  return z;
}

GraspOutcome GraspSimulator::Simulate(const std::string& grasp_type,
                                      const Approach& approach) const {
  return Simulate(data_->hand.FindGraspType(grasp_type), approach);
}

double GraspSimulator::PreshapeReach(const hands::GraspType& grasp) const {
  const auto& d = *data_;
  const auto& hand = d.hand;
  const VectorXd q = hands::JointPositions(hand, hands::ClampDofs(hand, grasp.preshape));
  const Isometry3d X_PH = hand.X_HP().inverse();
  const auto X_HL = hands::ForwardKinematics(hand, q);
  double forward = 0.0;
  for (int l = 0; l < hand.num_links(); ++l) {
    for (const auto& s : d.links[l].shapes) {
      const Isometry3d X_PS = X_PH * X_HL[l] * s.X_FS;
      forward = std::max(forward, X_PS.translation().z() + geometry::BoundingRadius(s));
    }
  }
  return forward;
}

Isometry3d GraspSimulator::PregraspPose(const hands::GraspType& grasp,
                                        const Approach& approach) const {
  const auto& d = *data_;
  const double standoff = d.bound_radius + PreshapeReach(grasp) + d.options.standoff_margin;
  return PalmPose(approach, d.centre, standoff) * d.hand.X_HP().inverse();
}

GraspOutcome GraspSimulator::Simulate(const hands::GraspType& grasp,
                                      const Approach& approach) const {
  for (double v : {approach.theta, approach.phi, approach.psi, approach.retract}) {
    if (!std::isfinite(v)) throw std::invalid_argument("approach parameters must be finite");
  }
  return SimulateFrom(grasp, PregraspPose(grasp, approach), approach.retract);
}

GraspOutcome GraspSimulator::SimulateFrom(const hands::GraspType& grasp,
                                          const Isometry3d& X_OH_start, double retract) const {
  const auto& d = *data_;
  const auto& hand = d.hand;
  const double tol = d.options.contact_tolerance;
  const int n_links = hand.num_links();
  const int n_joints = hand.num_joints();
  const int n_dofs = hand.num_dofs();
  if (grasp.preshape.size() != n_dofs || grasp.closing_speed.size() != n_dofs) {
    throw std::invalid_argument("grasp type '" + grasp.name + "' does not fit hand '" +
                                hand.name() + "'");
  }
  if (!std::isfinite(retract) || retract < 0) {
    throw std::invalid_argument("retract distance must be finite and >= 0");
  }
  if (!X_OH_start.matrix().allFinite()) throw std::invalid_argument("hand pose must be finite");
  struct Approach approach;
  approach.retract = retract;

  GraspOutcome out;
  VectorXd dofs = hands::ClampDofs(hand, grasp.preshape);
  VectorXd broke = VectorXd::Constant(n_dofs, kInf);  // DOF value at breakaway
  VectorXd q = hands::JointPositionsWithBreakaway(hand, dofs, broke);
  const double forward = PreshapeReach(grasp);
  Isometry3d X_OH = X_OH_start;
  out.X_OH_pregrasp = X_OH;
  const Isometry3d X_OP0 = X_OH * hand.X_HP();
  const Vector3d dir_O = X_OP0.linear().col(2);  // approach direction z_P in O
  // Travel limit: past the approach centre by the object's radius and the
  // fingers' reach (the hand has then passed the object).
  const double standoff = std::max(0.0, (d.centre - X_OP0.translation()).dot(dir_O));
  int queries = 0;

  auto finish = [&](GraspStatus status) {
    out.status = status;
    out.dofs = dofs;
    out.joints = q;
    out.X_OH = X_OH;
    out.distance_queries = queries;
    return out;
  };

  // Wrist constraint: the hand may not come from below the table plane.
  // (1e-5: theta typed as 1.5708 for pi/2 still counts as horizontal.)
  if (d.options.table && dir_O.z() > 1e-5) return finish(GraspStatus::kUnreachable);
  auto X_OL = d.LinkPoses(X_OH, q);
  if (d.options.table) {
    double z = kInf;
    for (int l = 0; l < n_links; ++l) z = std::min(z, d.LowestZ(l, X_OL[l]));
    if (z < tol) return finish(GraspStatus::kTableCollision);
  }

  // --- Approach: translate along dir_O until the first contact. -------------
  std::vector<double> dist(n_links, kInf);  // last exact distance
  std::vector<double> moved(n_links, 0.0);  // motion bound since that distance
  std::vector<bool> fresh(n_links, false);
  for (int l = 0; l < n_links; ++l) {
    if (d.links[l].geometry.empty()) continue;
    dist[l] = d.Distance(l, X_OL[l], &queries).distance;
    fresh[l] = true;
    if (dist[l] <= 0) return finish(GraspStatus::kInitialCollision);
  }
  const double table_rate = std::max(0.0, -dir_O.z());
  const double max_travel = standoff + d.bound_radius + forward;
  double travel = 0.0;
  bool touched = false;
  for (int iter = 0; iter < 10000; ++iter) {
    // Lazy exact distances: refresh the link with the smallest lower bound
    // until that link's bound is exact.
    double d_min = kInf;
    for (;;) {
      int arg = -1;
      double lb_min = kInf;
      for (int l = 0; l < n_links; ++l) {
        const double lb = dist[l] - moved[l];
        if (lb < lb_min) {
          lb_min = lb;
          arg = l;
        }
      }
      if (arg < 0) break;
      if (fresh[arg]) {
        d_min = lb_min;
        break;
      }
      dist[arg] = d.Distance(arg, X_OL[arg], &queries).distance;
      moved[arg] = 0.0;
      fresh[arg] = true;
    }
    if (d_min < tol) {
      touched = true;
      break;
    }
    double step = d_min - 0.5 * tol;
    if (d.options.table && table_rate > 0) {
      double z = kInf;
      for (int l = 0; l < n_links; ++l) z = std::min(z, d.LowestZ(l, X_OL[l]));
      if (z < tol) return finish(GraspStatus::kTableCollision);
      step = std::min(step, (z - 0.5 * tol) / table_rate);
    }
    if (travel + step > max_travel) break;
    travel += step;
    X_OH.translation() += step * dir_O;
    for (auto& X : X_OL) X.translation() += step * dir_O;
    for (int l = 0; l < n_links; ++l) {
      moved[l] += step;
      fresh[l] = false;
    }
  }
  out.approach_travel = travel;
  if (!touched) return finish(GraspStatus::kNoContact);

  // --- Precision grasps back off by the retract distance. ------------------
  if (grasp.kind == hands::GraspType::Kind::kPrecision && approach.retract > 0) {
    X_OH.translation() -= approach.retract * dir_O;
    out.approach_travel -= approach.retract;
    X_OL = d.LinkPoses(X_OH, q);
    if (d.options.table) {
      double z = kInf;
      for (int l = 0; l < n_links; ++l) z = std::min(z, d.LowestZ(l, X_OL[l]));
      if (z < tol) return finish(GraspStatus::kTableCollision);
    }
    std::fill(fresh.begin(), fresh.end(), false);
    std::fill(moved.begin(), moved.end(), kInf);  // force a refresh
  }

  // --- Closing: every DOF with a positive speed moves towards its upper limit
  // in common (fictitious) time until blocked by contact or limit. --------
  std::vector<bool> dof_active(n_dofs, false);
  for (int k = 0; k < n_dofs; ++k) {
    dof_active[k] = grasp.closing_speed(k) > 0 && dofs(k) < hand.dof(k).upper;
  }
  bool table_touched = false;
  std::vector<bool> blocked(n_links, false);
  std::vector<double> joint_rate(n_joints, 0.0);
  std::vector<double> link_rate(n_links, 0.0);

  auto update_rates = [&]() {
    for (int j = 0; j < n_joints; ++j) {
      const int k = hand.dof_of_joint(j);
      const int c = hand.coupling_of_joint(j);
      const auto& dof = hand.dof(k);
      double rate = 0.0;
      if (dof_active[k]) {
        const bool held = dof.breakaway && c == 0 && std::isfinite(broke(k));
        if (!held) rate = std::abs(dof.joints[c].ratio) * grasp.closing_speed(k);
        // A joint already at its upper limit no longer moves this way.
        const auto& joint = hand.joint(j);
        if (rate > 0 && dof.joints[c].ratio > 0 && q(j) >= joint.upper - 1e-12) rate = 0.0;
      }
      joint_rate[j] = rate;
    }
    for (int l = 0; l < n_links; ++l) {
      double m = 0.0;
      for (int j : d.link_ancestors[l]) m += joint_rate[j] * d.rho[j][l];
      link_rate[l] = m;
    }
  };

  // Stops what a blocked link stops: every DOF moving it, except that a
  // breakaway DOF whose proximal link (and not a distal one) is blocked only
  // holds its proximal joint.
  auto block_link = [&](int l) {
    blocked[l] = true;
    for (int j : d.link_ancestors[l]) {
      const int k = hand.dof_of_joint(j);
      if (!dof_active[k]) continue;
      const auto& dof = hand.dof(k);
      if (dof.breakaway && dof.joints.size() > 1) {
        bool distal_moves_link = false;
        for (std::size_t c = 1; c < dof.joints.size(); ++c) {
          if (d.downstream[dof.joints[c].joint][l]) distal_moves_link = true;
        }
        if (!distal_moves_link) {
          if (!std::isfinite(broke(k))) broke(k) = dofs(k);
          continue;
        }
      }
      dof_active[k] = false;
    }
  };

  for (int iter = 0; iter < 20000; ++iter) {
    q = hands::JointPositionsWithBreakaway(hand, dofs, broke);
    X_OL = d.LinkPoses(X_OH, q);
    // Rigid couplings stop when one of their joints reaches its limit.
    for (int k = 0; k < n_dofs; ++k) {
      if (!dof_active[k]) continue;
      const auto& dof = hand.dof(k);
      if (dofs(k) >= dof.upper - 1e-12) {
        dof_active[k] = false;
        continue;
      }
      for (std::size_t c = 0; c < dof.joints.size(); ++c) {
        const int j = dof.joints[c].joint;
        const bool held = dof.breakaway && c == 0 && std::isfinite(broke(k));
        if (held) continue;
        if (dof.joints[c].ratio > 0 && q(j) >= hand.joint(j).upper - 1e-12) {
          if (dof.breakaway && c == 0) {
            broke(k) = dofs(k);  // the proximal joint is at its stop: hold it
          } else {
            dof_active[k] = false;
          }
        }
      }
    }
    update_rates();
    // Contacts: exact distances for links that may be within tolerance.
    bool any_active = false;
    for (int k = 0; k < n_dofs; ++k) any_active = any_active || dof_active[k];
    if (!any_active) break;
    for (int l = 0; l < n_links; ++l) {
      if (link_rate[l] <= 0 || blocked[l] || d.links[l].geometry.empty()) continue;
      if (!fresh[l] && dist[l] - moved[l] < tol) {
        dist[l] = d.Distance(l, X_OL[l], &queries).distance;
        moved[l] = 0.0;
        fresh[l] = true;
      }
      if (fresh[l] && dist[l] < tol) {
        block_link(l);
        continue;
      }
      if (d.options.table && d.LowestZ(l, X_OL[l]) < tol) {
        table_touched = true;
        block_link(l);
      }
    }
    update_rates();
    any_active = false;
    for (int k = 0; k < n_dofs; ++k) any_active = any_active || dof_active[k];
    if (!any_active) break;

    // Time step: the most constraining link's bound must be exact.
    double dt = kInf;
    for (int k = 0; k < n_dofs; ++k) {
      if (dof_active[k]) dt = std::min(dt, (hand.dof(k).upper - dofs(k)) / grasp.closing_speed(k));
    }
    for (int j = 0; j < n_joints; ++j) {
      const int k = hand.dof_of_joint(j);
      const int c = hand.coupling_of_joint(j);
      const double ratio = hand.dof(k).joints[c].ratio;
      if (joint_rate[j] > 0 && ratio > 0) {
        dt = std::min(dt, std::max(0.0, hand.joint(j).upper - q(j)) / joint_rate[j] + 1e-12);
      }
    }
    for (;;) {
      int arg = -1;
      double dt_min = dt;
      for (int l = 0; l < n_links; ++l) {
        if (link_rate[l] <= 0 || blocked[l] || d.links[l].geometry.empty()) continue;
        double gap = dist[l] - moved[l];
        if (d.options.table) gap = std::min(gap, d.LowestZ(l, X_OL[l]));
        const double t = std::max(0.0, gap - 0.5 * tol) / link_rate[l];
        if (t < dt_min) {
          dt_min = t;
          arg = l;
        }
      }
      if (arg < 0 || fresh[arg]) {
        dt = dt_min;
        break;
      }
      dist[arg] = d.Distance(arg, X_OL[arg], &queries).distance;
      moved[arg] = 0.0;
      fresh[arg] = true;
    }
    // Guard against a stall: a link whose exact gap is within tolerance is
    // blocked at the top of the next iteration.
    for (int k = 0; k < n_dofs; ++k) {
      if (dof_active[k])
        dofs(k) = std::min(hand.dof(k).upper, dofs(k) + grasp.closing_speed(k) * dt);
    }
    for (int l = 0; l < n_links; ++l) {
      if (link_rate[l] > 0) {
        moved[l] += link_rate[l] * dt;
        fresh[l] = false;
      }
    }
  }
  q = hands::JointPositionsWithBreakaway(hand, dofs, broke);
  X_OL = d.LinkPoses(X_OH, q);

  // --- Contacts and quality. -------------------------------------------------
  for (int l = 0; l < n_links; ++l) {
    if (d.links[l].geometry.empty()) continue;
    if (d.options.table && d.LowestZ(l, X_OL[l]) < tol) table_touched = true;
    // One contact per collision shape of the link that touches.
    for (int s = 0; s < static_cast<int>(d.links[l].geometry.size()); ++s) {
      const internal::LinkDistance ld = d.ShapeDistance(l, s, X_OL[l], &queries);
      if (ld.distance >= tol) continue;
      GraspContact gc;
      gc.link = l;
      gc.gap = std::max(0.0, ld.distance);
      gc.contact.p_OC = ld.p_O_object;
      gc.contact.n_OC = d.InwardNormal(ld);
      gc.contact.mu = d.links[l].mu;
      gc.contact.link = hand.link(l).name;
      out.contacts.push_back(gc);
    }
  }
  if (table_touched) {
    out.contacts.clear();
    return finish(GraspStatus::kTableCollision);
  }
  if (out.contacts.empty()) return finish(GraspStatus::kNoContact);
  std::vector<Contact> contacts;
  contacts.reserve(out.contacts.size());
  for (const auto& c : out.contacts) contacts.push_back(c.contact);
  WrenchSpaceParams params;
  params.cone_edges = d.options.cone_edges;
  params.p_OCenter = d.object.mass_properties().p_OScm;
  params.torque_scale = d.object.max_radius();
  out.quality =
      EvaluateGrasp(contacts, params,
                    grasp.kind == hands::GraspType::Kind::kPrecision ? d.options.precision_metrics
                                                                     : d.options.power_metrics);
  return finish(out.quality.force_closure ? GraspStatus::kForceClosure
                                          : GraspStatus::kNoForceClosure);
}

}  // namespace graspx::planner
