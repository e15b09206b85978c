#include "graspx/objects/library.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <stdexcept>
#include <string_view>

#include "graspx/core/input_error.h"
#include "graspx/core/json_reader.h"

#include "graspx/core/data_dir.h"

namespace graspx::objects {

using geometry::TriangleMesh;
namespace {

namespace fs = std::filesystem;
using core::InputError;
using core::JsonField;

Eigen::Vector3d Vec3(const JsonField& f) {
  const std::vector<double> v = f.Numbers(3);
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

/// One model of a description: its own fields ("models.<model>.<key>")
/// override the top-level ones.
struct ModelView {
  JsonField top;
  std::optional<JsonField> own;

  std::optional<JsonField> Find(std::string_view key) const {
    if (own && own->Has(key)) return own->Get(key);
    return top.Find(key);
  }
  bool Has(std::string_view key) const { return Find(key).has_value(); }
};

/// The model names a description offers ("full" first for multi-model ones).
std::vector<std::string> ModelNames(const JsonField& top) {
  std::vector<std::string> models;
  if (const auto m = top.Find("models")) {
    models = m->Object().Keys();
    // "full" first, then the others in file order (nlohmann sorts keys).
    std::stable_partition(models.begin(), models.end(), [](const auto& n) { return n == "full"; });
  } else {
    models.push_back(top.StringOr("model", "file"));
  }
  return models;
}

ModelView SelectModel(const JsonField& top, const std::string& model, std::string* model_name) {
  const std::vector<std::string> names = ModelNames(top);
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  if (const auto models = top.Find("models")) {
    if (!models->Has(model)) {
      throw InputError(top.source() + ": unknown model '" + model + "' (available: " + list + ")");
    }
    *model_name = model;
    return {top, models->Get(model).Object()};
  }
  if (model != "full" && model != names.front()) {
    throw InputError(top.source() + ": unknown model '" + model + "' (available: " + list + ")");
  }
  *model_name = names.front();
  return {top, std::nullopt};
}

geometry::ShapeKind KindFromName(const JsonField& type) {
  const std::string name = type.String();
  for (geometry::ShapeKind k : geometry::AllShapeKinds()) {
    if (geometry::ToString(k) == name) return k;
  }
  type.Fail("unknown primitive type '" + name +
            "' (expected box, cylinder, sphere, cone, capsule or tube)");
}

/// A primitive's size from "size" [3] (checked per kind).
Eigen::Vector3d SizeVector(const JsonField& j, geometry::ShapeKind kind, double scale) {
  const JsonField size = j.Get("size");
  const Eigen::Vector3d s = scale * Vec3(size);
  for (int i = 0; i < 3; ++i) {
    const bool may_be_zero =
        kind == geometry::ShapeKind::kCone || (kind == geometry::ShapeKind::kCapsule && i == 2);
    if (may_be_zero ? s[i] < 0 : !(s[i] > 0)) {
      size.At(i).Fail("must be " + std::string(may_be_zero ? ">= 0" : "> 0") + ", got " +
                      core::DescribeJson(size.At(i).value()));
    }
  }
  if (kind == geometry::ShapeKind::kSphere && (s.y() != s.x() || s.z() != s.x())) {
    size.Fail("a sphere's size must be (r, r, r)");
  }
  if ((kind == geometry::ShapeKind::kCylinder || kind == geometry::ShapeKind::kCapsule) &&
      s.y() != s.x()) {
    size.Fail("expected (radius, radius, length)");
  }
  if (kind == geometry::ShapeKind::kTube && !(s.y() < s.x())) {
    size.Fail("expected (outer_radius, inner_radius, length) with inner < outer");
  }
  return s;
}

/// A primitive's size from its named fields (radius, length, ...).
Eigen::Vector3d NamedSize(const JsonField& j, geometry::ShapeKind kind, double scale) {
  auto positive = [&](const char* key) { return scale * j.Get(key).PositiveNumber(); };
  switch (kind) {
    case geometry::ShapeKind::kBox:
      j.Get("size");  // "size: missing": a box has full extents [x, y, z]
      break;
    case geometry::ShapeKind::kSphere:
      return Eigen::Vector3d::Constant(positive("radius"));
    case geometry::ShapeKind::kCylinder: {
      const double r = positive("radius");
      return Eigen::Vector3d(r, r, positive("length"));
    }
    case geometry::ShapeKind::kCapsule: {
      const double r = positive("radius");
      return Eigen::Vector3d(r, r, scale * j.Get("length").NonNegativeNumber());
    }
    case geometry::ShapeKind::kCone: {
      const double bottom = scale * j.Get("bottom_radius").NonNegativeNumber();
      const double top = scale * j.Get("top_radius").NonNegativeNumber();
      return Eigen::Vector3d(bottom, top, positive("height"));
    }
    case geometry::ShapeKind::kTube: {
      const double outer = positive("outer_radius");
      const double inner = positive("inner_radius");
      if (!(inner < outer)) j.Get("inner_radius").Fail("must be below outer_radius");
      return Eigen::Vector3d(outer, inner, positive("length"));
    }
  }
  return Eigen::Vector3d::Zero();
}

geometry::Shape ParsePrimitive(const JsonField& j, double scale) {
  j.Object();
  geometry::Shape p;
  p.kind = KindFromName(j.Get("type"));
  p.size = j.Has("size") ? SizeVector(j, p.kind, scale) : NamedSize(j, p.kind, scale);
  if (p.kind == geometry::ShapeKind::kCone && p.size.x() == 0 && p.size.y() == 0) {
    j.Fail("cone radii are both 0");
  }
  Eigen::Vector3d position = Eigen::Vector3d::Zero(), rpy = Eigen::Vector3d::Zero();
  if (const auto f = j.Find("position")) position = scale * Vec3(*f);
  if (const auto f = j.Find("rpy")) rpy = Vec3(*f);
  p.X_FS = Eigen::Isometry3d::Identity();
  p.X_FS.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                     Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                     Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                        .toRotationMatrix();
  p.X_FS.translation() = position;
  return p;
}

core::JsonDocument ReadDescription(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    throw InputError(path.string() + ": object description does not exist");
  }
  core::JsonDocument doc = core::JsonDocument::Load(path);
  doc.root().Object();
  return doc;
}

/// Units of a model: "units" ("m" or "mm") or the caller's scale.
double ModelScale(const ModelView& m, double scale_to_m) {
  const auto units = m.Find("units");
  if (!units) return scale_to_m;
  const std::string u = units->String();
  if (u == "m") return 1.0;
  if (u == "mm") return 0.001;
  units->Fail("expected \"m\" or \"mm\", got \"" + u + "\"");
}

Object::Spec ModelSpec(const ModelView& m, const fs::path& path, const std::string& model) {
  Object::Spec spec;
  const auto name = m.Find("name");
  spec.name = name ? name->String() : path.stem().string();
  spec.model = model;
  spec.source = path;
  if (const auto f = m.Find("density")) spec.density = f->PositiveNumber();
  if (const auto f = m.Find("mass")) spec.mass = f->PositiveNumber();
  if (const auto f = m.Find("material")) spec.material = f->String();
  if (const auto f = m.Find("recentre")) spec.recentre = f->Bool();
  return spec;
}

bool IsSimpleName(const std::string& s) {
  return !s.empty() && s.find('/') == std::string::npos && s.find('.') == std::string::npos;
}

Object LoadMeshObject(const fs::path& path, double scale_to_m, const std::string& model) {
  if (model != "full" && model != "mesh") {
    throw InputError("mesh file '" + path.string() + "': unknown model '" + model +
                     "' (a mesh file has one model: mesh)");
  }
  Object::Spec spec;
  spec.name = path.stem().string();
  spec.model = "mesh";
  spec.source = path;
  MeshLoadReport report;
  TriangleMesh mesh;
  try {
    mesh = LoadMesh(path, scale_to_m, &report);
  } catch (const std::invalid_argument& e) {  // "mesh file '<path>' ...": the file is at fault
    throw InputError(e.what());
  }
  try {
    return Object::FromMesh(mesh, spec, report);
  } catch (const std::invalid_argument& e) {  // not a solid the planner can use
    throw InputError("mesh file '" + path.string() + "': " + e.what());
  }
}

}  // namespace

fs::path BuiltinModelDir() { return core::DataDir() / "objects" / "models"; }

std::vector<std::string> BuiltinObjectNames() {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(BuiltinModelDir(), ec)) {
    if (entry.path().extension() == ".json") names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::vector<std::string> DescriptionModels(const fs::path& path) {
  const core::JsonDocument doc = ReadDescription(path);
  return ModelNames(doc.root());
}

std::vector<std::string> BuiltinModels(const std::string& name) {
  const auto names = BuiltinObjectNames();
  if (!IsSimpleName(name) || std::find(names.begin(), names.end(), name) == names.end()) {
    throw InputError("unknown built-in object '" + name + "'");
  }
  return DescriptionModels(BuiltinModelDir() / (name + ".json"));
}

Object LoadObjectDescription(const fs::path& path, const std::string& model, double scale_to_m) {
  const core::JsonDocument doc = ReadDescription(path);
  std::string model_name;
  const ModelView m = SelectModel(doc.root(), model, &model_name);
  const double scale = ModelScale(m, scale_to_m);
  const Object::Spec spec = ModelSpec(m, path, model_name);
  const auto prims = m.Find("primitives");
  const auto mesh = m.Find("mesh");
  if (prims.has_value() == mesh.has_value()) {
    (m.own ? *m.own : m.top).Fail("exactly one of \"primitives\" and \"mesh\" is required");
  }
  if (mesh) {
    fs::path mesh_path = mesh->String();
    if (mesh_path.is_relative()) mesh_path = path.parent_path() / mesh_path;
    try {
      MeshLoadReport report;
      TriangleMesh loaded = LoadMesh(mesh_path, scale, &report);
      return Object::FromMesh(loaded, spec, report);
    } catch (const std::invalid_argument& e) {  // LoadMesh, FromMesh: the file is at fault
      mesh->Fail(e.what());
    } catch (const InputError& e) {
      throw e.WithContext(mesh->where());
    }
  }
  if (prims->Size() == 0) prims->Fail("expected a non-empty array");
  std::vector<geometry::Shape> primitives;
  for (std::size_t i = 0; i < prims->Size(); ++i) {
    primitives.push_back(ParsePrimitive(prims->At(i), scale));
  }
  try {
    return Object::FromPrimitives(primitives, spec);
  } catch (const std::invalid_argument& e) {
    throw InputError(path.string() + ": " + e.what());
  }
}

Object LoadObject(const std::string& name_or_path, const std::string& model, double scale_to_m) {
  if (!(std::isfinite(scale_to_m) && scale_to_m > 0)) {
    throw std::invalid_argument("LoadObject('" + name_or_path + "'): scale must be finite and > 0");
  }
  if (IsSimpleName(name_or_path)) {
    const fs::path builtin = BuiltinModelDir() / (name_or_path + ".json");
    std::error_code ec;
    if (fs::is_regular_file(builtin, ec)) return LoadObjectDescription(builtin, model, 1.0);
  }
  const fs::path path(name_or_path);
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    std::string names;
    for (const auto& n : BuiltinObjectNames()) names += (names.empty() ? "" : ", ") + n;
    throw InputError("unknown object '" + name_or_path + "': not a built-in object (" + names +
                     ") and no such file");
  }
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (ext == ".json") return LoadObjectDescription(path, model, scale_to_m);
  return LoadMeshObject(path, scale_to_m, model);
}

}  // namespace graspx::objects
