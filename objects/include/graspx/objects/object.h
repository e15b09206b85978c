#pragma once
/// @file
/// The constant object model: geometry, mass properties, material.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "graspx/geometry/shape.h"
#include "graspx/objects/mass_properties.h"
#include "graspx/objects/mesh.h"

namespace graspx::objects {

struct CollisionPart;  // collision.h
namespace internal {
struct CollisionCache;  // defined in collision.cpp
}

/// An immutable object model (cheap to copy: shares its data).
///
/// Object frame O: origin on the table plane at the centre of the footprint,
/// z up, so the object occupies z >= 0 when it rests on the table. Precisely:
/// the factories re-centre the given geometry (expressed in its source frame F,
/// e.g. the mesh file's frame or the description's frame) so that the exact
/// axis-aligned bounding box in O has x and y centred at 0 and min z = 0;
/// X_FileO() is the pose of O in F (a pure translation): p_F = X_FileO * p_O.
///
/// For primitive compositions, mass properties are exact sums (overlaps are
/// summed twice, see Combine). For meshes, they come from the divergence
/// theorem when the mesh is watertight; an open mesh gets a warning and its
/// convex hull's mass properties are used instead (volume included).
class Object {
 public:
  /// Options shared by the factories.
  struct Spec {
    std::string name;
    std::string model = "full";  ///< "full", "primitive", "mesh", "file", ...
    double density = 1000.0;     ///< kg/m^3, > 0
    double mass = 0.0;           ///< if > 0: overrides density (density = mass / volume)
    std::string material = "plastic";
    std::filesystem::path source;  ///< file it came from (may be empty)
    bool recentre = true;          ///< apply the frame rule above (else F = O)
  };

  /// A composition of primitives, given in frame F.
  /// @throws std::invalid_argument for an empty list, an invalid primitive, or
  ///   a non-positive/non-finite density or negative mass.
  static Object FromPrimitives(const std::vector<geometry::Shape>& primitives_F, const Spec& spec);

  /// A mesh object, given in frame F (see LoadMesh for `report`).
  /// @throws std::invalid_argument for an invalid/empty mesh or density.
  static Object FromMesh(const geometry::TriangleMesh& mesh_F, const Spec& spec,
                         const MeshLoadReport& report = {});

  const std::string& name() const;
  const std::string& model() const;
  /// Primitives in O (empty for mesh objects).
  const std::vector<geometry::Shape>& primitives() const;
  bool is_mesh() const;
  /// The mesh in O. @throws std::logic_error if !is_mesh().
  const geometry::TriangleMesh& mesh() const;
  /// Triangulated surface in O: the mesh itself, or the union of the primitive
  /// triangulations (48 segments) for compositions.
  const geometry::TriangleMesh& surface() const;
  const MassProperties& mass_properties() const;
  double density() const;  ///< kg/m^3
  double mass() const;     ///< kg
  const std::string& material() const;
  /// Largest distance (m) from the centre of mass to the surface: exact for
  /// primitives (max over MaxDistanceFrom), max over vertices for meshes.
  double max_radius() const;
  /// Meshes: IsWatertight(mesh). Primitive compositions: true (each primitive
  /// is a closed solid).
  bool watertight() const;
  const Eigen::Vector3d& bbox_min() const;   ///< in O (exact for primitives)
  const Eigen::Vector3d& bbox_max() const;   ///< in O
  const Eigen::Isometry3d& X_FileO() const;  ///< pose of O in the source frame F
  const std::filesystem::path& source() const;
  const std::vector<std::string>& warnings() const;

  /// FCL collision geometry (see collision.h), built once on first use and
  /// shared read-only by all copies and threads. Defined in collision.cpp.
  const std::vector<CollisionPart>& collision_parts() const;

 private:
  struct Data;
  Object() = default;
  std::shared_ptr<const Data> data_;
  std::shared_ptr<internal::CollisionCache> collision_;
};

}  // namespace graspx::objects
