#pragma once
// The constant model of a kinematic grasp simulation (one object, one hand)
// and its distance queries: certified distances between hand links and the
// object, the table and each other. Internal to planner/; see
// grasp_simulator.h for frames and docs/planner.md for the rules.
#include <limits>
#include <memory>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "graspx/geometry/collider.h"
#include "graspx/geometry/convex.h"
#include "graspx/geometry/mesh_tree.h"
#include "graspx/hands/hand_model.h"
#include "graspx/objects/object.h"
#include "graspx/planner/grasp_simulator.h"

namespace graspx::planner::internal {

using Eigen::Isometry3d;
using Eigen::Vector3d;
using Eigen::VectorXd;

/// The nearest points between one link shape and the object.
struct LinkDistance {
  double distance = 1e300;                 // certified lower bound (<= 0: may touch)
  Vector3d p_O_object = Vector3d::Zero();  // nearest point on the object, O
  Vector3d p_O_link = Vector3d::Zero();    // nearest point on the link, O
  int shape = -1;                          // link shape index
  int part = -1;                           // object primitive (-1 for a mesh)
  int triangle = -1;                       // mesh triangle
};

/// What the last object query of one link shape found, to skip queries
/// whose answer is already known (scratch state of one grasp: SimState).
struct ShapeQuery {
  bool valid = false;
  Isometry3d X_OS = Isometry3d::Identity();  ///< the shape's pose at the query
  geometry::Distance result;                 ///< the answer ObjectDistance used
  bool exact = false;                        ///< result is the exact query's (no slack)
};
/// The last object queries of one link, one per shape.
using LinkQueries = std::vector<ShapeQuery>;

/// Collision geometry of one hand link.
struct LinkGeometry {
  std::vector<geometry::Convex> convex;  // one per shape
  std::vector<geometry::Shape> shapes;   // in L
  std::vector<double> radius;            // per shape: ball about its origin S holding it (m)
  double extent = 0.0;                   // ball about the link origin holding its shapes (m)
};

/// A pair of links that may collide with each other (GraspIt!'s rule).
struct LinkPair {
  int a = -1, b = -1;
};

struct SimModel {
  objects::Object object;
  hands::HandModel hand;
  SimulationOptions options;
  std::vector<geometry::Collider> parts;  // object primitives, placed by their X_FS
  std::shared_ptr<geometry::MeshTree> mesh;
  Vector3d centre = Vector3d::Zero();  // approach centre (bounding box centre), O
  double bound_radius = 0.0;           // bounding sphere about `centre` (m)
  std::vector<LinkGeometry> links;
  /// Joints upstream of every link (its chain to the root), nearest first.
  std::vector<std::vector<int>> link_ancestors;
  /// rho[j][l]: bound on the distance of any point of link l from joint j's
  /// origin in every configuration (0 when l is not downstream of j).
  std::vector<std::vector<double>> rho;
  /// downstream[j][l]: link l moves with joint j.
  std::vector<std::vector<bool>> downstream;
  /// Link pairs checked for self-collision.
  std::vector<LinkPair> self_pairs;
  /// Friction of each link's own material with the object's.
  std::vector<double> link_mu;

  /// @throws std::invalid_argument for invalid options or an unknown material.
  SimModel(const objects::Object& object, const hands::HandModel& hand,
           const SimulationOptions& options);

  std::vector<Isometry3d> LinkPoses(const Isometry3d& X_OH, const VectorXd& q) const;
  /// The poses X_OS = X_OL * X_FS of link `link`'s shapes at X_OL, in order.
  void ShapePoses(int link, const Isometry3d& X_OL, std::vector<Isometry3d>* X_OS) const;
  /// Certified distance between link `link` at X_OL and the object. With
  /// `last` (the link's last queries, updated) and `moved` (a bound on how
  /// far any point of the link moved since them, m), a mesh query whose
  /// answer is already known is not run again (MeshDistance); the answer is
  /// the same.
  LinkDistance ObjectDistance(int link, const Isometry3d& X_OL, int* queries,
                              LinkQueries* last = nullptr,
                              double moved = std::numeric_limits<double>::infinity()) const;
  /// The same with the link's shape poses X_OS (ShapePoses) given.
  LinkDistance ObjectDistance(int link, const std::vector<Isometry3d>& X_OS, int* queries,
                              LinkQueries* last = nullptr,
                              double moved = std::numeric_limits<double>::infinity()) const;
  /// As ObjectDistance for one shape of the link against one object part
  /// (part -1: the mesh) with an exact answer (`last`: the shape's last
  /// query, reused when it was exact at the same pose).
  LinkDistance ShapePartDistance(int link, int shape, int part, const Isometry3d& X_OL,
                                 int* queries, const ShapeQuery* last = nullptr) const;
  /// The mesh distance ObjectDistance uses for a placed link shape: a query
  /// with 25 % slack, then the exact query when the slack bound is below
  /// twice the contact tolerance. Skipped, with the same answer: the whole
  /// query when `last` was made at bitwise the same pose; the slack query
  /// when last's witness distance plus `moved` (an upper bound on the
  /// distance now) is below twice the tolerance, so that the slack bound
  /// (at most the distance) would be too.
  geometry::Distance MeshDistance(const geometry::PlacedConvex& shape, ShapeQuery* last,
                                  double moved, int* queries) const;
  /// True when `last`, a query of shape `shape` of link `link`, certifies
  /// that the shape at X_OL is more than the contact tolerance plus 1 um from
  /// the mesh: its exact distance (whose lower bound is within GJK's 1e-9 m
  /// of the distance) is then at least the tolerance too. At bitwise the
  /// query's pose its lower bound must exceed that; at another pose, its
  /// lower bound less a bound on how far a point of the shape moved between
  /// the two poses (ShapeMotionBound).
  bool KnownApart(int link, int shape, const Isometry3d& X_OL, const ShapeQuery& last) const;
  /// Lowest z_O of the link (the table is z_O = 0).
  double LowestZ(int link, const Isometry3d& X_OL) const;
  /// The same from the link's shape poses X_OS (ShapePoses).
  double LowestZ(int link, const std::vector<Isometry3d>& X_OS) const;
  /// Certified distance between the links of a self-collision pair.
  double PairDistance(const LinkPair& pair, const std::vector<Isometry3d>& X_OL,
                      int* queries) const;
  /// The same from the shape poses (ShapePoses) of pair.a and pair.b.
  double PairDistance(const LinkPair& pair, const std::vector<Isometry3d>& X_OS_a,
                      const std::vector<Isometry3d>& X_OS_b, int* queries) const;
  /// Outward unit normal of the object at a contact (analytic for primitives,
  /// the triangle's for meshes).
  Vector3d OutwardNormal(const LinkDistance& d) const;
  /// Friction coefficient of a contact at p_O on link `link` at X_OL: the
  /// object's material against hands::MaterialAt (the pad's or the link's).
  double ContactFriction(int link, const Isometry3d& X_OL, const Vector3d& p_O) const;
  /// The preshape's reach ahead of the palm along +z_P (m).
  double PreshapeReach(const hands::GraspType& grasp) const;
};

}  // namespace graspx::planner::internal
