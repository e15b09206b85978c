#include "graspx/experience/scene_mesh.h"

#include <stdexcept>
#include <string>

#include "graspx/core/atomic_file.h"
#include "graspx/core/input_error.h"
#include "graspx/geometry/shape.h"
#include "graspx/hands/kinematics.h"
#include "graspx/objects/mesh.h"

namespace graspx::experience {

void AppendMesh(geometry::TriangleMesh* a, const geometry::TriangleMesh& b) {
  geometry::Append(b, a);
}

geometry::TriangleMesh HandMesh(const hands::HandModel& hand, const Eigen::VectorXd& q,
                                const Eigen::Isometry3d& X_WH) {
  geometry::TriangleMesh mesh;
  const auto X_HL = hands::ForwardKinematics(hand, q);
  for (int l = 0; l < hand.num_links(); ++l) {
    for (const auto& s : hand.link(l).collision) {
      geometry::Append(geometry::Triangulate(geometry::Placed(s, X_WH * X_HL[l]), 24), &mesh);
    }
  }
  return mesh;
}

geometry::TriangleMesh ObjectMesh(const objects::Object& object, const Eigen::Isometry3d& X_WO) {
  geometry::TriangleMesh mesh = object.surface();
  for (auto& v : mesh.vertices) v = X_WO * v;
  return mesh;
}

geometry::TriangleMesh TableMesh(double x, double y, double height) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(x, y, height - 0.01);
  return geometry::Triangulate(geometry::Box(1.2, 1.2, 0.02, X));
}

geometry::TriangleMesh BoxMesh(const planner::SceneBox& box) {
  return geometry::Triangulate(geometry::Box(box.size.x(), box.size.y(), box.size.z(), box.X_WB));
}

void ExportMesh(const geometry::TriangleMesh& mesh, const std::filesystem::path& path) {
  const std::string ext = path.extension().string();
  const std::string flag = "--export '" + path.string() + "'";
  if (ext != ".obj" && ext != ".ply" && ext != ".stl" && ext != ".glb" && ext != ".gltf") {
    throw core::InputError(flag + ": unsupported format (use .obj, .ply, .stl, .glb or .gltf)");
  }
  try {
    core::WriteFileAtomicallyVia(
        path, [&](const std::filesystem::path& temp) { objects::SaveMesh(mesh, temp); });
  } catch (const core::InputError& e) {
    throw core::InputError(flag + ": " + e.what());
  } catch (const std::invalid_argument& e) {  // SaveMesh: the exporter failed
    throw core::InputError(flag + ": " + e.what());
  }
}

}  // namespace graspx::experience
