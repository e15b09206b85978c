#include "graspx/cli/common.h"

#include <unistd.h>

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "graspx/cli/command.h"
#include "graspx/geometry/shape.h"
#include "graspx/hands/kinematics.h"
#include "graspx/objects/library.h"

namespace graspx::cli {

std::vector<double> ParseNumbers(const std::string& flag, const std::string& text, int count,
                                 bool optional_extra) {
  std::vector<double> values;
  std::stringstream ss(text);
  std::string token;
  while (std::getline(ss, token, ',')) {
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(token, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    while (used < token.size() && std::isspace(static_cast<unsigned char>(token[used]))) ++used;
    if (token.empty() || used != token.size() || !std::isfinite(v)) {
      throw std::invalid_argument(flag + " '" + text + "': '" + token + "' is not a finite number");
    }
    values.push_back(v);
  }
  if (!text.empty() && text.back() == ',') values.push_back(NAN);  // trailing comma
  const int n = static_cast<int>(values.size());
  if (n != count && !(optional_extra && n == count + 1)) {
    throw std::invalid_argument(flag + " '" + text + "': expected " + std::to_string(count) +
                                (optional_extra ? " or " + std::to_string(count + 1) : "") +
                                " comma-separated numbers");
  }
  for (double v : values) {
    if (!std::isfinite(v)) throw std::invalid_argument(flag + " '" + text + "': empty value");
  }
  return values;
}

double UnitsScale(const std::string& units) {
  if (units == "m") return 1.0;
  if (units == "mm") return 0.001;
  throw std::invalid_argument("--units: expected m or mm, got '" + units + "'");
}

objects::Object LoadObjectArg(const std::string& object, const std::string& model,
                              const std::string& units) {
  objects::Object o = objects::LoadObject(object, model, UnitsScale(units));
  for (const auto& w : o.warnings()) Warn(w);
  return o;
}

Eigen::Isometry3d PlanarPose(double x, double y, double yaw, double table_height) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(x, y, table_height);
  return X;
}

nlohmann::json Vec3Json(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::json PoseJson(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.linear());
  return {{"position", Vec3Json(X.translation())}, {"quaternion", {q.w(), q.x(), q.y(), q.z()}}};
}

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

void ExportMesh(const geometry::TriangleMesh& mesh, const std::filesystem::path& path) {
  const std::string ext = path.extension().string();
  if (ext != ".obj" && ext != ".ply" && ext != ".stl" && ext != ".glb" && ext != ".gltf") {
    throw std::invalid_argument("--export '" + path.string() +
                                "': unsupported format (use .obj, .ply, .stl, .glb or .gltf)");
  }
  // Write into a private temporary folder (an OBJ comes with its .mtl), then
  // move the files into place: a failed export leaves nothing behind.
  const std::filesystem::path parent =
      path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path();
  const std::filesystem::path tmp_dir =
      parent / (".graspx_export_" + std::to_string(::getpid()) + "_" + path.filename().string());
  std::error_code ec;
  try {
    std::filesystem::create_directories(tmp_dir);
    objects::SaveMesh(mesh, tmp_dir / path.filename());
    for (const auto& entry : std::filesystem::directory_iterator(tmp_dir)) {
      std::filesystem::rename(entry.path(), parent / entry.path().filename());
    }
    std::filesystem::remove_all(tmp_dir, ec);
  } catch (const std::exception& e) {
    std::filesystem::remove_all(tmp_dir, ec);
    throw std::invalid_argument("--export '" + path.string() + "': " + e.what());
  }
}

}  // namespace graspx::cli
