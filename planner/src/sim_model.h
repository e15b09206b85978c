#pragma once
// The constant model of a kinematic grasp simulation (one object, one hand)
// and its distance queries: certified distances between hand links and the
// object, the table and each other. Internal to planner/; see
// grasp_simulator.h for frames and docs/planner.md for the rules.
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

/// Collision geometry of one hand link.
struct LinkGeometry {
  std::vector<geometry::Convex> convex;  // one per shape
  std::vector<geometry::Shape> shapes;   // in L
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
  /// Certified distance between link `link` at X_OL and the object.
  LinkDistance ObjectDistance(int link, const Isometry3d& X_OL, int* queries) const;
  /// As ObjectDistance for one shape of the link against one object part
  /// (part -1: the mesh) with an exact answer.
  LinkDistance ShapePartDistance(int link, int shape, int part, const Isometry3d& X_OL,
                                 int* queries) const;
  /// Lowest z_O of the link (the table is z_O = 0).
  double LowestZ(int link, const Isometry3d& X_OL) const;
  /// Certified distance between the links of a self-collision pair.
  double PairDistance(const LinkPair& pair, const std::vector<Isometry3d>& X_OL,
                      int* queries) const;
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
