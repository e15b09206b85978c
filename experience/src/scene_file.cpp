#include "graspx/experience/scene_file.h"

#include <set>
#include <stdexcept>

#include "graspx/core/input_error.h"
#include "graspx/experience/inputs.h"
#include "graspx/objects/collision.h"

namespace graspx::experience {
namespace {

namespace fs = std::filesystem;
using core::InputError;
using core::JsonField;

void WarnUnknown(const JsonField& f, const std::vector<std::string_view>& known,
                 const Reporter& reporter) {
  for (const std::string& path : f.UnknownKeys(known)) {
    reporter.Warn(f.source() + ": " + path + ": unknown field ignored");
  }
}

Eigen::Vector3d Vec3(const JsonField& f) {
  const std::vector<double> v = f.Numbers(3);
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

/// objects[i]: loads the object (built-in name or file) at its planar pose.
void ReadObject(const JsonField& o, const fs::path& base_dir, const Reporter& reporter,
                SceneFile* out) {
  o.Object();
  WarnUnknown(o, {"name", "file", "model", "pose", "units"}, reporter);
  const std::string name = o.Get("name").NonEmptyString();
  for (const auto& existing : out->scene.objects) {
    if (existing.name == name) o.Get("name").Fail("duplicate object name '" + name + "'");
  }
  ObjectArg arg{name, "full", "m"};
  if (const auto m = o.Find("model")) arg.model = m->NonEmptyString();
  if (const auto u = o.Find("units")) arg.units = u->NonEmptyString();
  const std::vector<double> pose = o.Get("pose").Numbers(3);
  std::string stem;
  if (const auto file = o.Find("file")) {
    fs::path path = file->NonEmptyString();
    if (path.is_relative() && !base_dir.empty() && fs::exists(base_dir / path)) {
      path = base_dir / path;
    }
    stem = path.stem().string();
    arg.object = path.string();
  }
  objects::Object object = [&]() {
    try {
      return LoadObject(arg, reporter);
    } catch (const InputError& e) {
      throw e.WithContext(o.where());
    }
  }();
  out->models.push_back(object.model());
  out->stems.push_back(stem);
  out->scene.objects.push_back(
      {name, std::move(object),
       planner::PlanarObjectPose(pose[0], pose[1], pose[2], out->scene.table_height)});
}

void ReadTarget(const JsonField& doc, planner::Scene* scene) {
  const JsonField t = doc.Get("target");
  const std::string target = t.NonEmptyString();
  for (std::size_t i = 0; i < scene->objects.size(); ++i) {
    if (scene->objects[i].name == target) scene->target = static_cast<int>(i);
  }
  if (scene->target >= 0) return;
  std::string list;
  for (const auto& o : scene->objects) list += (list.empty() ? "" : ", ") + o.name;
  t.Fail("unknown target '" + target + "' (scene objects: " + list + ")");
}

planner::SceneBox ReadBox(const JsonField& b, const Reporter& reporter) {
  b.Object();
  WarnUnknown(b, {"box", "position", "yaw"}, reporter);
  const JsonField size = b.Get("box");
  const Eigen::Vector3d s = Vec3(size);
  if (!(s.minCoeff() > 0)) size.Fail("sizes must be positive (m)");
  const Eigen::Vector3d p = Vec3(b.Get("position"));
  const double yaw = b.NumberOr("yaw", 0.0);
  planner::SceneBox box;
  box.size = s;
  box.X_WB.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  box.X_WB.translation() = p;
  return box;
}

planner::RobotReach ReadRobot(const JsonField& r, const Reporter& reporter) {
  r.Object();
  WarnUnknown(r, {"base", "reach"}, reporter);
  planner::RobotReach reach;
  if (const auto b = r.Find("base")) reach.p_WBase = Vec3(*b);
  const JsonField length = r.Get("reach");
  reach.reach = length.Number();
  if (!(reach.reach > 0)) length.Fail("expected a positive length (m)");
  return reach;
}

/// Scene objects cannot interpenetrate each other or an obstacle: one warning
/// per such pair (FCL's boolean collision, objects/collision.h); the query
/// still runs, on the scene as given.
void WarnOverlaps(const std::string& file, const planner::Scene& scene, const Reporter& reporter) {
  const auto& objs = scene.objects;
  auto name = [&](std::size_t i) { return "objects[" + std::to_string(i) + "] " + objs[i].name; };
  for (std::size_t i = 0; i < objs.size(); ++i) {
    for (std::size_t j = i + 1; j < objs.size(); ++j) {
      if (objects::ObjectsIntersect(objs[i].object, objs[i].X_WO, objs[j].object, objs[j].X_WO)) {
        reporter.Warn(file + ": " + name(i) + " intersects " + name(j));
      }
    }
    for (std::size_t k = 0; k < scene.boxes.size(); ++k) {
      if (objects::ObjectIntersectsBox(objs[i].object, objs[i].X_WO, scene.boxes[k].size,
                                       scene.boxes[k].X_WB)) {
        reporter.Warn(file + ": " + name(i) + " intersects obstacles[" + std::to_string(k) + "]");
      }
    }
  }
}

}  // namespace

SceneFile ReadScene(const core::JsonDocument& doc, const fs::path& base_dir,
                    const Reporter& reporter) {
  const JsonField root = doc.root().Object();
  WarnUnknown(root, {"table", "objects", "target", "hand", "grasp", "obstacles", "robot"},
              reporter);
  SceneFile out;
  if (const auto t = root.Find("table")) {
    t->Object();
    WarnUnknown(*t, {"height"}, reporter);
    out.scene.table_height = t->NumberOr("height", out.scene.table_height);
  }
  const JsonField objs = root.Get("objects");
  if (!objs.IsArray() || objs.Size() == 0) objs.Fail("expected a non-empty list");
  for (std::size_t i = 0; i < objs.Size(); ++i) ReadObject(objs.At(i), base_dir, reporter, &out);
  ReadTarget(root, &out.scene);
  if (const auto h = root.Find("hand")) out.hand = h->NonEmptyString();
  if (const auto g = root.Find("grasp")) out.grasp = g->NonEmptyString();
  if (const auto obs = root.Find("obstacles")) {
    obs->Array();
    for (std::size_t i = 0; i < obs->Size(); ++i) {
      out.scene.boxes.push_back(ReadBox(obs->At(i), reporter));
    }
  }
  if (const auto r = root.Find("robot")) out.scene.robot = ReadRobot(*r, reporter);
  WarnOverlaps(doc.source(), out.scene, reporter);
  return out;
}

SceneFile ReadSceneFile(const fs::path& path, const Reporter& reporter) {
  return ReadScene(core::JsonDocument::Load(path), path.parent_path(), reporter);
}

}  // namespace graspx::experience
