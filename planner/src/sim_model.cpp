// The constant model of the kinematic grasp simulation and its certified
// distances (sim_model.h).
#include "sim_model.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include "graspx/core/input_error.h"
#include "graspx/geometry/contact_region.h"
#include "graspx/hands/kinematics.h"
#include "graspx/planner/materials.h"

namespace graspx::planner::internal {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Bitwise the same pose (so that a query at it gives bitwise the same answer).
bool SamePose(const Isometry3d& a, const Isometry3d& b) {
  return std::memcmp(a.data(), b.data(), sizeof(double) * 16) == 0;
}

/// Link index of a link's parent (-1 for the root).
int ParentLink(const hands::HandModel& hand, int l) {
  const int j = hand.link(l).parent_joint;
  return j < 0 ? -1 : hand.joint(j).parent_link;
}

/// True when `up` lies on the chain from `l` to the root.
bool IsUpstream(const hands::HandModel& hand, int up, int l) {
  for (int p = ParentLink(hand, l); p >= 0; p = ParentLink(hand, p)) {
    if (p == up) return true;
  }
  return false;
}

/// An upper bound on how far a point within `radius` of the origin of S
/// moves from X_OA * p_S to X_OB * p_S (m): |t_B - t_A| + |R_B - R_A|_F
/// radius, enlarged by 1e-9 relative and 1e-12 m for its own rounding.
double ShapeMotionBound(const Isometry3d& X_OA, const Isometry3d& X_OB, double radius) {
  const double moved = (X_OB.translation() - X_OA.translation()).norm() +
                       (X_OB.linear() - X_OA.linear()).norm() * radius;
  return moved * (1 + 1e-9) + 1e-12;
}

}  // namespace

SimModel::SimModel(const objects::Object& obj, const hands::HandModel& h,
                   const SimulationOptions& opts)
    : object(obj), hand(h), options(opts) {
  if (!(options.contact_tolerance > 0) || !std::isfinite(options.contact_tolerance)) {
    throw std::invalid_argument("contact tolerance must be a positive finite length (m)");
  }
  if (options.cone_edges < 3) throw std::invalid_argument("cone_edges must be at least 3");
  if (!(options.standoff_margin >= 0) || !std::isfinite(options.standoff_margin)) {
    throw std::invalid_argument("standoff margin must be a non-negative finite length (m)");
  }
  if (object.is_mesh()) {
    mesh = std::make_shared<geometry::MeshTree>(object.mesh().vertices, object.mesh().triangles);
  } else {
    for (const auto& p : object.primitives()) parts.emplace_back(p);
  }
  centre = 0.5 * (object.bbox_min() + object.bbox_max());
  bound_radius = 0.5 * (object.bbox_max() - object.bbox_min()).norm();

  const int n_links = hand.num_links();
  const int n_joints = hand.num_joints();
  links.resize(n_links);
  link_mu.resize(n_links);
  auto friction = [&](const std::string& material, const std::string& where) {
    try {
      return FrictionCoefficient(object.material(), material);
    } catch (const core::InputError& e) {  // a material of the object's or the hand's file
      throw e.WithContext("object '" + object.name() + "' and hand '" + hand.name() + "' " + where);
    }
  };
  for (int l = 0; l < n_links; ++l) {
    const auto& link = hand.link(l);
    auto& lg = links[l];
    for (const auto& shape : link.collision) {
      lg.convex.push_back(geometry::ConvexOf(shape));
      lg.shapes.push_back(shape);
      lg.radius.push_back(lg.convex.back().BoundingRadius());
      lg.extent =
          std::max(lg.extent, shape.X_FS.translation().norm() + geometry::BoundingRadius(shape));
    }
    link_mu[l] = friction(link.material, "link '" + link.name + "'");
    // Pad materials are checked here, so that ContactFriction cannot throw.
    for (const auto& s : link.sensors) friction(s.material, "sensor '" + s.name + "'");
  }

  // Chains: the joints upstream of each link.
  link_ancestors.assign(n_links, {});
  for (int l = 0; l < n_links; ++l) {
    for (int j = hand.link(l).parent_joint; j >= 0;
         j = hand.link(hand.joint(j).parent_link).parent_joint) {
      link_ancestors[l].push_back(j);
    }
  }
  // Motion bounds: |p - o_j| <= sum of joint-to-joint offsets down the chain
  // plus the link's own extent about its frame origin (= its joint origin).
  rho.assign(n_joints, std::vector<double>(n_links, 0.0));
  downstream.assign(n_joints, std::vector<bool>(n_links, false));
  for (int l = 0; l < n_links; ++l) {
    const auto& anc = link_ancestors[l];  // nearest joint first
    double chain = links[l].extent;
    for (std::size_t i = 0; i < anc.size(); ++i) {
      if (i > 0) chain += hand.joint(anc[i - 1]).X_PJ.translation().norm();
      rho[anc[i]][l] = chain;
      downstream[anc[i]][l] = true;
    }
  }

  // Self-collision pairs, GraspIt!'s rule (World::addRobot): links of one
  // chain do not collide with each other, nor a chain's first link with the
  // palm; every other pair does, except pairs that already overlap with all
  // joints at zero (GraspIt! models switch those off by hand).
  const Eigen::VectorXd q0 = hands::ClampJoints(hand, Eigen::VectorXd::Zero(n_joints));
  const auto X_OL0 = LinkPoses(Isometry3d::Identity(), q0);
  int queries = 0;
  for (int a = 0; a < n_links; ++a) {
    for (int b = a + 1; b < n_links; ++b) {
      if (links[a].convex.empty() || links[b].convex.empty()) continue;
      const bool same_chain = IsUpstream(hand, a, b) || IsUpstream(hand, b, a);
      const bool chain_start_on_palm = a == 0 && ParentLink(hand, b) == 0;
      if ((same_chain && a != 0) || chain_start_on_palm) continue;
      const LinkPair pair{a, b};
      if (PairDistance(pair, X_OL0, &queries) < options.contact_tolerance) continue;
      self_pairs.push_back(pair);
    }
  }
}

std::vector<Isometry3d> SimModel::LinkPoses(const Isometry3d& X_OH, const VectorXd& q) const {
  std::vector<Isometry3d> X_HL = hands::ForwardKinematics(hand, q);
  for (auto& X : X_HL) X = X_OH * X;
  return X_HL;
}

void SimModel::ShapePoses(int link, const Isometry3d& X_OL, std::vector<Isometry3d>* X_OS) const {
  const auto& shapes = links[link].shapes;
  X_OS->resize(shapes.size());
  for (std::size_t s = 0; s < shapes.size(); ++s) (*X_OS)[s] = X_OL * shapes[s].X_FS;
}

LinkDistance SimModel::ShapePartDistance(int link, int s, int part, const Isometry3d& X_OL,
                                         int* queries, const ShapeQuery* last) const {
  const auto& lg = links[link];
  const geometry::PlacedConvex shape{&lg.convex[s], X_OL * lg.shapes[s].X_FS};
  geometry::Distance d;
  if (part < 0 && last && last->valid && last->exact && SamePose(last->X_OS, shape.X)) {
    d = last->result;  // the same exact query
  } else if (part < 0) {
    d = mesh->Query(shape);
    ++*queries;
  } else {
    d = parts[part].Query(shape, object.primitives()[part].X_FS);
    ++*queries;
  }
  LinkDistance out;
  out.distance = d.intersecting ? -1.0 : d.lower_bound;
  out.p_O_link = d.p_a;
  out.p_O_object = d.p_b;
  out.shape = s;
  out.part = part;
  out.triangle = d.triangle;
  return out;
}

geometry::Distance SimModel::MeshDistance(const geometry::PlacedConvex& shape, ShapeQuery* last,
                                          double moved, int* queries) const {
  if (last && last->valid && SamePose(last->X_OS, shape.X)) return last->result;
  // Far from contact a 25 % slack lower bound is enough; near contact the
  // exact nearest triangle is needed. 1e-12 m covers the rounding of the
  // bounds compared.
  const double near = 2 * options.contact_tolerance;
  const bool surely_near = last && last->valid && last->result.distance + moved < near - 1e-12;
  geometry::Distance d;
  bool exact = surely_near;
  if (!surely_near) {
    d = mesh->Query(shape, kInf, 0.25);
    ++*queries;
    exact = d.lower_bound < near;
  }
  if (exact) {
    d = mesh->Query(shape);
    ++*queries;
  }
  if (last) *last = ShapeQuery{true, shape.X, d, exact};
  return d;
}

bool SimModel::KnownApart(int link, int s, const Isometry3d& X_OL, const ShapeQuery& last) const {
  const double apart = options.contact_tolerance + 1e-6;
  if (!last.valid || !(last.result.lower_bound >= apart)) return false;
  const Isometry3d X_OS = X_OL * links[link].shapes[s].X_FS;
  if (SamePose(last.X_OS, X_OS)) return true;
  return last.result.lower_bound - ShapeMotionBound(last.X_OS, X_OS, links[link].radius[s]) >=
         apart;
}

LinkDistance SimModel::ObjectDistance(int link, const Isometry3d& X_OL, int* queries,
                                      LinkQueries* last, double moved) const {
  std::vector<Isometry3d> X_OS;
  ShapePoses(link, X_OL, &X_OS);
  return ObjectDistance(link, X_OS, queries, last, moved);
}

LinkDistance SimModel::ObjectDistance(int link, const std::vector<Isometry3d>& X_OS, int* queries,
                                      LinkQueries* last, double moved) const {
  LinkDistance best;
  const auto& lg = links[link];
  for (std::size_t s = 0; s < lg.convex.size(); ++s) {
    const geometry::PlacedConvex shape{&lg.convex[s], X_OS[s]};
    auto consider = [&](const geometry::Distance& d, int part) {
      const double lb = d.intersecting ? -1.0 : d.lower_bound;
      if (lb < best.distance) {
        best.distance = lb;
        best.p_O_link = d.p_a;
        best.p_O_object = d.p_b;
        best.shape = static_cast<int>(s);
        best.part = part;
        best.triangle = d.triangle;
      }
    };
    if (mesh) {
      ShapeQuery* shape_last = nullptr;
      if (last) {
        if (last->size() != lg.convex.size()) last->assign(lg.convex.size(), ShapeQuery{});
        shape_last = &(*last)[s];
      }
      consider(MeshDistance(shape, shape_last, moved, queries), -1);
    }
    for (std::size_t p = 0; p < parts.size(); ++p) {
      consider(parts[p].Query(shape, object.primitives()[p].X_FS), static_cast<int>(p));
      ++*queries;
    }
  }
  return best;
}

double SimModel::LowestZ(int link, const Isometry3d& X_OL) const {
  std::vector<Isometry3d> X_OS;
  ShapePoses(link, X_OL, &X_OS);
  return LowestZ(link, X_OS);
}

double SimModel::LowestZ(int link, const std::vector<Isometry3d>& X_OS) const {
  double z = kInf;
  const auto& shapes = links[link].shapes;
  for (std::size_t s = 0; s < shapes.size(); ++s) {
    geometry::Shape placed = shapes[s];  // geometry::Placed(shapes[s], X_OL)
    placed.X_FS = X_OS[s];
    z = std::min(z, geometry::Support(placed, -Vector3d::UnitZ()).z());
  }
  return z;
}

double SimModel::PairDistance(const LinkPair& pair, const std::vector<Isometry3d>& X_OL,
                              int* queries) const {
  std::vector<Isometry3d> X_OS_a, X_OS_b;
  ShapePoses(pair.a, X_OL[pair.a], &X_OS_a);
  ShapePoses(pair.b, X_OL[pair.b], &X_OS_b);
  return PairDistance(pair, X_OS_a, X_OS_b, queries);
}

double SimModel::PairDistance(const LinkPair& pair, const std::vector<Isometry3d>& X_OS_a,
                              const std::vector<Isometry3d>& X_OS_b, int* queries) const {
  double best = kInf;
  const auto& la = links[pair.a];
  const auto& lb = links[pair.b];
  for (std::size_t i = 0; i < la.convex.size(); ++i) {
    const geometry::PlacedConvex a{&la.convex[i], X_OS_a[i]};
    for (std::size_t k = 0; k < lb.convex.size(); ++k) {
      const geometry::PlacedConvex b{&lb.convex[k], X_OS_b[k]};
      const geometry::Distance d = geometry::ConvexDistance(a, b);
      ++*queries;
      best = std::min(best, d.intersecting ? -1.0 : d.lower_bound);
    }
  }
  return best;
}

Vector3d SimModel::OutwardNormal(const LinkDistance& d) const {
  Vector3d sep = d.p_O_link - d.p_O_object;
  sep = d.distance > 0 && sep.norm() > 0 ? Vector3d(sep.normalized()) : Vector3d::Zero();
  Vector3d n_out = Vector3d::Zero();
  bool ok = false;
  if (object.is_mesh()) {
    if (d.triangle >= 0 && d.triangle < static_cast<int>(object.mesh().triangles.size())) {
      n_out = geometry::TriangleNormal(object.mesh(), d.triangle);
      ok = n_out.norm() > 0;
    }
  } else if (d.part >= 0 && d.part < static_cast<int>(object.primitives().size())) {
    ok = geometry::OutwardNormal(object.primitives()[d.part], d.p_O_object, sep, &n_out);
  }
  if (!ok) {
    // No analytic normal: the direction between the nearest points.
    n_out = d.p_O_link - d.p_O_object;
    if (n_out.norm() == 0) n_out = d.p_O_object - centre;
    return n_out.normalized();
  }
  // On an edge, a rim or a mesh edge (the separating direction lies between
  // the normals of the faces that meet there, more than the angle tolerance
  // from the chosen one) the normal is the separating direction, as GraspIt!
  // has it (n = normalise(p_link - p_object)): one face's normal would jump
  // between the faces under a perturbation of 1e-16 m.
  if (sep.norm() > 0 && n_out.dot(sep) < std::cos(geometry::kContactAngleTolerance)) n_out = sep;
  return n_out;
}

double SimModel::ContactFriction(int link, const Isometry3d& X_OL, const Vector3d& p_O) const {
  return FrictionCoefficient(object.material(),
                             hands::MaterialAt(hand.link(link), X_OL.inverse() * p_O));
}

double SimModel::PreshapeReach(const hands::GraspType& grasp) const {
  const VectorXd q = hands::JointPositions(hand, hands::ClampDofs(hand, grasp.preshape));
  const Isometry3d X_PH = hand.X_HP().inverse();
  const auto X_HL = hands::ForwardKinematics(hand, q);
  double forward = 0.0;
  for (int l = 0; l < hand.num_links(); ++l) {
    for (const auto& s : links[l].shapes) {
      const Isometry3d X_PS = X_PH * X_HL[l] * s.X_FS;
      forward = std::max(forward, X_PS.translation().z() + geometry::BoundingRadius(s));
    }
  }
  return forward;
}

}  // namespace graspx::planner::internal
