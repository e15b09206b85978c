#include "graspx/objects/object.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "collision_cache.h"

namespace graspx::objects {

using geometry::TriangleMesh;

using Eigen::Isometry3d;
using Eigen::Vector3d;

struct Object::Data {
  std::string name;
  std::string model;
  std::vector<geometry::Shape> primitives;
  bool is_mesh = false;
  TriangleMesh mesh;  // the surface (mesh objects) or the primitives' triangulation
  MassProperties mass_properties;
  double density = 0.0;
  std::string material;
  double max_radius = 0.0;
  bool watertight = false;
  Vector3d bbox_min = Vector3d::Zero();
  Vector3d bbox_max = Vector3d::Zero();
  Isometry3d X_FileO = Isometry3d::Identity();
  std::filesystem::path source;
  std::vector<std::string> warnings;
};

namespace {

void CheckSpec(const Object::Spec& spec) {
  const std::string what = "object '" + spec.name + "'";
  if (!(std::isfinite(spec.density) && spec.density > 0)) {
    throw std::invalid_argument(what + ": density must be finite and > 0 (got " +
                                std::to_string(spec.density) + ")");
  }
  if (!(std::isfinite(spec.mass) && spec.mass >= 0)) {
    throw std::invalid_argument(what + ": mass must be finite and >= 0 (got " +
                                std::to_string(spec.mass) + ")");
  }
}

/// X_FileO from the bounds of the geometry in F (see object.h).
Isometry3d Recentre(const Vector3d& min_F, const Vector3d& max_F) {
  Isometry3d X = Isometry3d::Identity();
  X.translation() << 0.5 * (min_F.x() + max_F.x()), 0.5 * (min_F.y() + max_F.y()), min_F.z();
  return X;
}

/// Refuses objects whose size the planner cannot handle: a largest bounding
/// box extent outside [kMinExtent, kMaxExtent] (1 um, 1 km) (an object in millimetres read
/// as metres is 1000x too large), or mass properties that are not finite
/// (e.g. a 1e200 m radius overflows the volume).
constexpr double kMinExtent = 1e-6;  // m
constexpr double kMaxExtent = 1e3;   // m

std::string Number(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%g", x);
  return buffer;
}

void CheckSize(const std::string& what, const Vector3d& bbox_min, const Vector3d& bbox_max,
               const MassProperties& mp, double max_radius) {
  const double extent = (bbox_max - bbox_min).maxCoeff();
  if (!(extent >= kMinExtent && extent <= kMaxExtent)) {
    throw std::invalid_argument(
        what + " is " + Number(extent) + " m across (largest bounding-box extent); objects " +
        "must be between " + Number(kMinExtent) + " and " + Number(kMaxExtent) + " m" +
        (extent > kMaxExtent ? " (a mesh in millimetres? use --units mm)" : ""));
  }
  const bool finite = std::isfinite(mp.volume) && std::isfinite(mp.mass) && mp.p_OScm.allFinite() &&
                      mp.I_SScm_O.allFinite() && std::isfinite(max_radius);
  if (!finite || !(mp.volume > 0) || !(mp.mass > 0) || !(max_radius > 0)) {
    throw std::invalid_argument(what +
                                ": volume, mass, centre of mass or inertia is not finite and "
                                "positive (degenerate or out-of-range geometry)");
  }
}

}  // namespace

Object Object::FromPrimitives(const std::vector<geometry::Shape>& primitives_F, const Spec& spec) {
  CheckSpec(spec);
  if (primitives_F.empty()) {
    throw std::invalid_argument("object '" + spec.name + "': no primitives");
  }
  auto d = std::make_shared<Data>();
  d->name = spec.name;
  d->model = spec.model;
  d->material = spec.material;
  d->source = spec.source;
  Vector3d min_F = Vector3d::Constant(INFINITY), max_F = Vector3d::Constant(-INFINITY);
  for (std::size_t i = 0; i < primitives_F.size(); ++i) {
    geometry::ValidateShape(primitives_F[i],
                            "object '" + spec.name + "' primitive " + std::to_string(i));
    Vector3d lo, hi;
    geometry::ShapeBounds(primitives_F[i], &lo, &hi);
    min_F = min_F.cwiseMin(lo);
    max_F = max_F.cwiseMax(hi);
  }
  d->X_FileO = spec.recentre ? Recentre(min_F, max_F) : Isometry3d::Identity();
  const Isometry3d X_OF = d->X_FileO.inverse();
  d->bbox_min = X_OF * min_F;
  d->bbox_max = X_OF * max_F;
  double volume = 0.0;
  for (const geometry::Shape& p_F : primitives_F) {
    geometry::Shape p = p_F;
    p.X_FS = X_OF * p_F.X_FS;
    d->primitives.push_back(p);
    volume += Volume(p);
  }
  d->density = spec.mass > 0 ? spec.mass / volume : spec.density;
  std::vector<MassProperties> parts;
  for (const geometry::Shape& p : d->primitives) {
    parts.push_back(PrimitiveMassProperties(p, d->density));
    geometry::Append(Triangulate(p, 48), &d->mesh);
  }
  d->mass_properties = Combine(parts);
  for (const geometry::Shape& p : d->primitives) {
    d->max_radius =
        std::max(d->max_radius, geometry::MaxDistanceFrom(p, d->mass_properties.p_OScm));
  }
  CheckSize("object '" + spec.name + "'", d->bbox_min, d->bbox_max, d->mass_properties,
            d->max_radius);
  d->watertight = true;
  Object o;
  o.data_ = std::move(d);
  o.collision_ = internal::NewCollisionCache();
  return o;
}

Object Object::FromMesh(const TriangleMesh& mesh_F, const Spec& spec,
                        const MeshLoadReport& report) {
  CheckSpec(spec);
  const std::string what = "object '" + spec.name + "'";
  if (mesh_F.triangles.empty()) throw std::invalid_argument(what + ": mesh has no triangles");
  geometry::ValidateMesh(mesh_F, what);
  auto d = std::make_shared<Data>();
  d->name = spec.name;
  d->model = spec.model;
  d->material = spec.material;
  d->source = spec.source;
  d->is_mesh = true;
  d->warnings = report.warnings;
  Vector3d min_F, max_F;
  geometry::BoundingBox(mesh_F, &min_F, &max_F);
  d->X_FileO = spec.recentre ? Recentre(min_F, max_F) : Isometry3d::Identity();
  d->mesh = geometry::Transformed(mesh_F, d->X_FileO.inverse());
  geometry::BoundingBox(d->mesh, &d->bbox_min, &d->bbox_max);
  d->watertight = geometry::IsWatertight(d->mesh);
  MassProperties unit;  // density 1
  if (d->watertight) {
    if (geometry::SignedVolume(d->mesh) < 0) {
      for (auto& t : d->mesh.triangles) std::swap(t[1], t[2]);
      d->warnings.push_back(what + ": mesh was inside out (clockwise); flipped its triangles");
    }
    unit = MeshMassProperties(d->mesh, 1.0);
  } else {
    d->warnings.push_back(what +
                          ": mesh is not watertight; volume, mass, centre of mass and inertia "
                          "are those of its convex hull");
    try {
      unit = MeshMassProperties(ConvexHull(d->mesh.vertices), 1.0);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(what +
                                  ": open mesh with a degenerate (flat) convex hull: " + e.what());
    }
  }
  d->density = spec.mass > 0 ? spec.mass / unit.volume : spec.density;
  d->mass_properties = unit;
  d->mass_properties.mass = d->density * unit.volume;
  d->mass_properties.I_SScm_O = d->density * unit.I_SScm_O;
  for (const Vector3d& v : d->mesh.vertices) {
    d->max_radius = std::max(d->max_radius, (v - d->mass_properties.p_OScm).norm());
  }
  CheckSize(what, d->bbox_min, d->bbox_max, d->mass_properties, d->max_radius);
  Object o;
  o.data_ = std::move(d);
  o.collision_ = internal::NewCollisionCache();
  return o;
}

const std::string& Object::name() const { return data_->name; }
const std::string& Object::model() const { return data_->model; }
const std::vector<geometry::Shape>& Object::primitives() const { return data_->primitives; }
bool Object::is_mesh() const { return data_->is_mesh; }
const TriangleMesh& Object::mesh() const {
  if (!data_->is_mesh) {
    throw std::logic_error("Object::mesh(): '" + data_->name + "' is not a mesh object");
  }
  return data_->mesh;
}
const TriangleMesh& Object::surface() const { return data_->mesh; }
const MassProperties& Object::mass_properties() const { return data_->mass_properties; }
double Object::density() const { return data_->density; }
double Object::mass() const { return data_->mass_properties.mass; }
const std::string& Object::material() const { return data_->material; }
double Object::max_radius() const { return data_->max_radius; }
bool Object::watertight() const { return data_->watertight; }
const Vector3d& Object::bbox_min() const { return data_->bbox_min; }
const Vector3d& Object::bbox_max() const { return data_->bbox_max; }
const Isometry3d& Object::X_FileO() const { return data_->X_FileO; }
const std::filesystem::path& Object::source() const { return data_->source; }
const std::vector<std::string>& Object::warnings() const { return data_->warnings; }

}  // namespace graspx::objects
