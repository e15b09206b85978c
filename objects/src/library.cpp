#include "graspx/objects/library.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "graspx/core/data_dir.h"

namespace graspx::objects {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// Context for error messages: "file 'F': field: ...".
struct Ctx {
  std::string file;
  [[noreturn]] void Fail(const std::string& field, const std::string& msg) const {
    throw std::invalid_argument("object description '" + file + "': " + field + ": " + msg);
  }
};

double Number(const Ctx& ctx, const json& j, const std::string& field) {
  if (!j.is_number()) ctx.Fail(field, "expected a number, got " + std::string(j.type_name()));
  const double v = j.get<double>();
  if (!std::isfinite(v)) ctx.Fail(field, "not finite");
  return v;
}

double PositiveNumber(const Ctx& ctx, const json& j, const std::string& field) {
  const double v = Number(ctx, j, field);
  if (!(v > 0)) ctx.Fail(field, "must be > 0 (got " + j.dump() + ")");
  return v;
}

std::string String(const Ctx& ctx, const json& j, const std::string& field) {
  if (!j.is_string()) ctx.Fail(field, "expected a string, got " + std::string(j.type_name()));
  return j.get<std::string>();
}

Eigen::Vector3d Vec3(const Ctx& ctx, const json& j, const std::string& field) {
  if (!j.is_array() || j.size() != 3) ctx.Fail(field, "expected an array of 3 numbers");
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) v[i] = Number(ctx, j[i], field + "[" + std::to_string(i) + "]");
  return v;
}

/// Merged view of a model: top-level fields overridden by the model's own.
json MergedModel(const Ctx& ctx, const json& doc, const std::string& model, std::string* prefix) {
  json merged = doc;
  merged.erase("models");
  if (doc.contains("models")) {
    const json& models = doc["models"];
    if (!models.is_object()) ctx.Fail("models", "expected an object {model: {...}}");
    if (!models.contains(model)) {
      std::string names;
      for (const auto& [k, v] : models.items()) names += (names.empty() ? "" : ", ") + k;
      throw std::invalid_argument("object description '" + ctx.file + "': unknown model '" + model +
                                  "' (available: " + names + ")");
    }
    const json& m = models[model];
    if (!m.is_object()) ctx.Fail("models." + model, "expected an object");
    for (const auto& [k, v] : m.items()) merged[k] = v;
    *prefix = "models." + model + ".";
    merged["model"] = model;
  } else {
    const std::string own =
        doc.contains("model") ? String(ctx, doc["model"], "model") : std::string("file");
    if (model != "full" && model != own) {
      throw std::invalid_argument("object description '" + ctx.file + "': unknown model '" + model +
                                  "' (available: " + own + ")");
    }
    merged["model"] = own;
  }
  return merged;
}

Primitive ParsePrimitive(const Ctx& ctx, const json& j, const std::string& field, double scale) {
  if (!j.is_object()) ctx.Fail(field, "expected an object");
  if (!j.contains("type")) ctx.Fail(field + ".type", "missing");
  const std::string type = String(ctx, j["type"], field + ".type");
  PrimitiveKind kind;
  try {
    kind = PrimitiveKindFromString(type);
  } catch (const std::invalid_argument& e) {
    ctx.Fail(field + ".type", e.what());
  }
  auto get = [&](const char* key) {
    if (!j.contains(key)) ctx.Fail(field + "." + key, "missing");
    return scale * PositiveNumber(ctx, j[key], field + "." + key);
  };
  Primitive p;
  p.kind = kind;
  if (j.contains("size")) {
    p.size = scale * Vec3(ctx, j["size"], field + ".size");
    for (int i = 0; i < 3; ++i) {
      const bool may_be_zero =
          kind == PrimitiveKind::kCone || (kind == PrimitiveKind::kCapsule && i == 2);
      if (may_be_zero ? p.size[i] < 0 : !(p.size[i] > 0)) {
        ctx.Fail(field + ".size[" + std::to_string(i) + "]",
                 "must be " + std::string(may_be_zero ? ">= 0" : "> 0") + " (got " +
                     j["size"][i].dump() + ")");
      }
    }
    if (kind == PrimitiveKind::kSphere && (p.size.y() != p.size.x() || p.size.z() != p.size.x())) {
      ctx.Fail(field + ".size", "a sphere's size must be (r, r, r)");
    }
    if ((kind == PrimitiveKind::kCylinder || kind == PrimitiveKind::kCapsule) &&
        p.size.y() != p.size.x()) {
      ctx.Fail(field + ".size", "expected (radius, radius, length)");
    }
  } else {
    switch (kind) {
      case PrimitiveKind::kBox:
        ctx.Fail(field + ".size", "missing (box full extents [x, y, z])");
      case PrimitiveKind::kSphere: {
        const double r = get("radius");
        p.size = Eigen::Vector3d(r, r, r);
        break;
      }
      case PrimitiveKind::kCylinder: {
        const double r = get("radius");
        p.size = Eigen::Vector3d(r, r, get("length"));
        break;
      }
      case PrimitiveKind::kCapsule: {
        const double r = get("radius");
        if (!j.contains("length")) ctx.Fail(field + ".length", "missing");
        const double len = scale * Number(ctx, j["length"], field + ".length");
        if (len < 0) ctx.Fail(field + ".length", "must be >= 0");
        p.size = Eigen::Vector3d(r, r, len);
        break;
      }
      case PrimitiveKind::kCone: {
        for (const char* key : {"bottom_radius", "top_radius"}) {
          if (!j.contains(key)) ctx.Fail(field + "." + key, "missing");
          if (Number(ctx, j[key], field + "." + key) < 0) {
            ctx.Fail(field + "." + key, "must be >= 0");
          }
        }
        p.size = Eigen::Vector3d(scale * j["bottom_radius"].get<double>(),
                                 scale * j["top_radius"].get<double>(), get("height"));
        break;
      }
    }
  }
  if (kind == PrimitiveKind::kCone && p.size.x() == 0 && p.size.y() == 0) {
    ctx.Fail(field, "cone radii are both 0");
  }
  Eigen::Vector3d position = Eigen::Vector3d::Zero(), rpy = Eigen::Vector3d::Zero();
  if (j.contains("position")) position = scale * Vec3(ctx, j["position"], field + ".position");
  if (j.contains("rpy")) rpy = Vec3(ctx, j["rpy"], field + ".rpy");
  p.X_OP = Eigen::Isometry3d::Identity();
  p.X_OP.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                     Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                     Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                        .toRotationMatrix();
  p.X_OP.translation() = position;
  return p;
}

json ReadJson(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    throw std::invalid_argument("object description '" + path.string() + "' does not exist");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument("object description '" + path.string() + "' unreadable");
  std::stringstream ss;
  ss << in.rdbuf();
  try {
    json doc = json::parse(ss.str());
    if (!doc.is_object()) {
      throw std::invalid_argument("object description '" + path.string() +
                                  "': top level must be a JSON object");
    }
    return doc;
  } catch (const json::parse_error& e) {
    throw std::invalid_argument("object description '" + path.string() +
                                "': malformed JSON: " + e.what());
  }
}

bool IsSimpleName(const std::string& s) {
  return !s.empty() && s.find('/') == std::string::npos && s.find('.') == std::string::npos;
}

Object LoadMeshObject(const fs::path& path, double scale_to_m, const std::string& model) {
  if (model != "full" && model != "mesh") {
    throw std::invalid_argument("mesh file '" + path.string() + "': unknown model '" + model +
                                "' (a mesh file has one model: mesh)");
  }
  MeshLoadReport report;
  TriangleMesh mesh = LoadMesh(path, scale_to_m, &report);
  Object::Spec spec;
  spec.name = path.stem().string();
  spec.model = "mesh";
  spec.source = path;
  return Object::FromMesh(mesh, spec, report);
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
  const json doc = ReadJson(path);
  const Ctx ctx{path.string()};
  std::vector<std::string> models;
  if (doc.contains("models")) {
    if (!doc["models"].is_object()) ctx.Fail("models", "expected an object");
    for (const auto& [k, v] : doc["models"].items()) models.push_back(k);
    // "full" first, then the others in file order (nlohmann sorts keys).
    std::stable_partition(models.begin(), models.end(), [](const auto& m) { return m == "full"; });
  } else {
    models.push_back(doc.contains("model") ? String(ctx, doc["model"], "model") : "file");
  }
  return models;
}

std::vector<std::string> BuiltinModels(const std::string& name) {
  const auto names = BuiltinObjectNames();
  if (!IsSimpleName(name) || std::find(names.begin(), names.end(), name) == names.end()) {
    throw std::invalid_argument("unknown built-in object '" + name + "'");
  }
  return DescriptionModels(BuiltinModelDir() / (name + ".json"));
}

Object LoadObjectDescription(const fs::path& path, const std::string& model, double scale_to_m) {
  const Ctx ctx{path.string()};
  const json doc = ReadJson(path);
  std::string prefix;
  const json m = MergedModel(ctx, doc, model, &prefix);
  double scale = scale_to_m;
  if (m.contains("units")) {
    const std::string units = String(ctx, m["units"], prefix + "units");
    if (units == "m") {
      scale = 1.0;
    } else if (units == "mm") {
      scale = 0.001;
    } else {
      ctx.Fail(prefix + "units", "expected \"m\" or \"mm\", got \"" + units + "\"");
    }
  }
  Object::Spec spec;
  spec.name = m.contains("name") ? String(ctx, m["name"], "name") : path.stem().string();
  spec.model = String(ctx, m["model"], prefix + "model");
  spec.source = path;
  if (m.contains("density")) spec.density = PositiveNumber(ctx, m["density"], prefix + "density");
  if (m.contains("mass")) spec.mass = PositiveNumber(ctx, m["mass"], prefix + "mass");
  if (m.contains("material")) spec.material = String(ctx, m["material"], prefix + "material");
  if (m.contains("recentre")) {
    if (!m["recentre"].is_boolean()) ctx.Fail(prefix + "recentre", "expected true or false");
    spec.recentre = m["recentre"].get<bool>();
  }
  const bool has_prims = m.contains("primitives"), has_mesh = m.contains("mesh");
  if (has_prims == has_mesh) {
    ctx.Fail(prefix + "primitives", "exactly one of \"primitives\" and \"mesh\" is required");
  }
  if (has_mesh) {
    fs::path mesh_path = String(ctx, m["mesh"], prefix + "mesh");
    if (mesh_path.is_relative()) mesh_path = path.parent_path() / mesh_path;
    MeshLoadReport report;
    try {
      TriangleMesh mesh = LoadMesh(mesh_path, scale, &report);
      return Object::FromMesh(mesh, spec, report);
    } catch (const std::invalid_argument& e) {
      ctx.Fail(prefix + "mesh", e.what());
    }
  }
  const json& prims = m["primitives"];
  if (!prims.is_array() || prims.empty()) {
    ctx.Fail(prefix + "primitives", "expected a non-empty array");
  }
  std::vector<Primitive> primitives;
  for (std::size_t i = 0; i < prims.size(); ++i) {
    primitives.push_back(
        ParsePrimitive(ctx, prims[i], prefix + "primitives[" + std::to_string(i) + "]", scale));
  }
  try {
    return Object::FromPrimitives(primitives, spec);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("object description '" + path.string() + "': " + e.what());
  }
}

Object LoadObject(const std::string& name_or_path, const std::string& model, double scale_to_m) {
  if (!(std::isfinite(scale_to_m) && scale_to_m > 0)) {
    throw std::invalid_argument("object '" + name_or_path + "': scale must be finite and > 0");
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
    throw std::invalid_argument("unknown object '" + name_or_path + "': not a built-in object (" +
                                names + ") and no such file");
  }
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (ext == ".json") return LoadObjectDescription(path, model, scale_to_m);
  return LoadMeshObject(path, scale_to_m, model);
}

}  // namespace graspx::objects
