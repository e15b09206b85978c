// Command `query`: the best applicable stored grasps of a scene's target
// (interface.md, "Scene file of graspx query"; docs/query.md).
//
// The database is searched for the target's stored force-closure grasps (one
// indexed SELECT per hand x grasp type), the candidates are ranked best first
// (by the grasp type's metric, or by robustness), and tested in that order
// against the scene by planner::SceneChecker until --top applicable ones are
// found (or all with --all).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "graspx/cli/command.h"
#include "graspx/cli/common.h"
#include "graspx/core/input_error.h"
#include "graspx/database/experience_db.h"
#include "graspx/hands/grasp_mapping.h"
#include "graspx/hands/kinematics.h"
#include "graspx/hands/library.h"
#include "graspx/objects/collision.h"
#include "graspx/objects/library.h"
#include "graspx/planner/scene.h"

namespace graspx::cli {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

struct QueryOptions {
  std::string db;
  std::string scene;
  int top = 5;
  std::string rank = "quality";
  std::string metric = "auto";
  std::string human;
  std::string mode = "kinematic";
  std::string export_path;
  double clearance = 1e-4;
  bool all = false;
  bool json = false;
};

/// Scene objects cannot interpenetrate each other or an obstacle: one warning
/// per such pair (FCL's boolean collision, objects/collision.h); the query
/// still runs, on the scene as given.
void WarnOverlaps(const std::string& file, const planner::Scene& scene) {
  const auto& objs = scene.objects;
  auto name = [&](std::size_t i) { return "objects[" + std::to_string(i) + "] " + objs[i].name; };
  for (std::size_t i = 0; i < objs.size(); ++i) {
    for (std::size_t j = i + 1; j < objs.size(); ++j) {
      if (objects::ObjectsIntersect(objs[i].object, objs[i].X_WO, objs[j].object, objs[j].X_WO)) {
        Warn(file + ": " + name(i) + " intersects " + name(j));
      }
    }
    for (std::size_t k = 0; k < scene.boxes.size(); ++k) {
      if (objects::ObjectIntersectsBox(objs[i].object, objs[i].X_WO, scene.boxes[k].size,
                                       scene.boxes[k].X_WB)) {
        Warn(file + ": " + name(i) + " intersects obstacles[" + std::to_string(k) + "]");
      }
    }
  }
}

/// A parsed scene file.
struct SceneFile {
  planner::Scene scene;
  std::vector<std::string> models;  // model of each object (database key)
  std::vector<std::string> stems;   // file objects: the file's stem (build's default name)
  std::optional<std::string> hand;
  std::optional<std::string> grasp;
};

// --- Scene file parsing: every malformed field names itself. ---------------
class SceneParser {
 public:
  explicit SceneParser(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void Fail(const std::string& field, const std::string& what) const {
    throw std::invalid_argument(file_ + ": " + field + ": " + what);
  }
  double Number(const json& v, const std::string& field) const {
    if (!v.is_number()) Fail(field, "expected a number");
    const double x = v.get<double>();
    if (!std::isfinite(x)) Fail(field, "expected a finite number");
    return x;
  }
  std::vector<double> Numbers(const json& v, const std::string& field, std::size_t n) const {
    if (!v.is_array() || v.size() != n) Fail(field, "expected " + std::to_string(n) + " numbers");
    std::vector<double> out;
    for (std::size_t i = 0; i < n; ++i) {
      if (!v[i].is_number() || !std::isfinite(v[i].get<double>())) {
        Fail(field, "expected " + std::to_string(n) + " numbers");
      }
      out.push_back(v[i].get<double>());
    }
    return out;
  }
  std::string String(const json& v, const std::string& field) const {
    if (!v.is_string()) Fail(field, "expected a string");
    const std::string s = v.get<std::string>();
    if (s.empty()) Fail(field, "expected a non-empty string");
    return s;
  }
  void KnownKeys(const json& obj, const std::string& field, std::set<std::string> keys) const {
    for (const auto& [k, v] : obj.items()) {
      if (!keys.count(k)) {
        Warn(file_ + ": " + (field.empty() ? k : field + "." + k) + ": unknown field ignored");
      }
    }
  }

  SceneFile Parse() const {
    std::ifstream f(file_, std::ios::binary);
    if (!f) throw std::invalid_argument(file_ + ": cannot open scene file");
    std::stringstream ss;
    ss << f.rdbuf();
    json doc;
    try {
      doc = json::parse(ss.str());
    } catch (const json::exception& e) {
      throw std::invalid_argument(file_ + ": malformed JSON: " + e.what());
    }
    if (!doc.is_object()) Fail("(top level)", "expected a JSON object");
    KnownKeys(doc, "", {"table", "objects", "target", "hand", "grasp", "obstacles", "robot"});
    SceneFile out;
    auto& scene = out.scene;
    if (doc.contains("table")) {
      const json& t = doc["table"];
      if (!t.is_object()) Fail("table", "expected an object");
      KnownKeys(t, "table", {"height"});
      if (t.contains("height")) scene.table_height = Number(t["height"], "table.height");
    }
    if (!doc.contains("objects")) Fail("objects", "missing");
    const json& objs = doc["objects"];
    if (!objs.is_array() || objs.empty()) Fail("objects", "expected a non-empty list");
    const fs::path dir = fs::path(file_).parent_path();
    std::set<std::string> names;
    for (std::size_t i = 0; i < objs.size(); ++i) {
      const std::string field = "objects[" + std::to_string(i) + "]";
      const json& o = objs[i];
      if (!o.is_object()) Fail(field, "expected an object");
      KnownKeys(o, field, {"name", "file", "model", "pose", "units"});
      if (!o.contains("name")) Fail(field + ".name", "missing");
      const std::string name = String(o["name"], field + ".name");
      if (!names.insert(name).second) Fail(field + ".name", "duplicate object name '" + name + "'");
      std::string model = "full";
      if (o.contains("model")) model = String(o["model"], field + ".model");
      std::string units = "m";
      if (o.contains("units")) units = String(o["units"], field + ".units");
      if (!o.contains("pose")) Fail(field + ".pose", "missing");
      const auto pose = Numbers(o["pose"], field + ".pose", 3);
      std::string stem;
      const objects::Object object = [&]() {
        try {
          if (o.contains("file")) {
            fs::path path = String(o["file"], field + ".file");
            if (path.is_relative() && !dir.empty() && fs::exists(dir / path)) path = dir / path;
            stem = path.stem().string();
            return LoadObjectArg(path.string(), model, units);
          }
          return LoadObjectArg(name, model, units);
        } catch (const core::InputError& e) {
          Fail(field, e.what());
        } catch (const std::invalid_argument& e) {  // mesh loading, until it throws InputError
          Fail(field, e.what());
        }
      }();
      scene.objects.push_back(
          {name, object, planner::PlanarObjectPose(pose[0], pose[1], pose[2], scene.table_height)});
      out.models.push_back(object.model());
      out.stems.push_back(stem);
    }
    if (!doc.contains("target")) Fail("target", "missing");
    const std::string target = String(doc["target"], "target");
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
      if (scene.objects[i].name == target) scene.target = static_cast<int>(i);
    }
    if (scene.target < 0) {
      std::string list;
      for (const auto& o : scene.objects) list += (list.empty() ? "" : ", ") + o.name;
      Fail("target", "unknown target '" + target + "' (scene objects: " + list + ")");
    }
    if (doc.contains("hand")) out.hand = String(doc["hand"], "hand");
    if (doc.contains("grasp")) out.grasp = String(doc["grasp"], "grasp");
    if (doc.contains("obstacles")) {
      const json& obs = doc["obstacles"];
      if (!obs.is_array()) Fail("obstacles", "expected a list");
      for (std::size_t i = 0; i < obs.size(); ++i) {
        const std::string field = "obstacles[" + std::to_string(i) + "]";
        const json& b = obs[i];
        if (!b.is_object()) Fail(field, "expected an object");
        KnownKeys(b, field, {"box", "position", "yaw"});
        if (!b.contains("box")) Fail(field + ".box", "missing");
        if (!b.contains("position")) Fail(field + ".position", "missing");
        const auto size = Numbers(b["box"], field + ".box", 3);
        for (double s : size) {
          if (!(s > 0)) Fail(field + ".box", "sizes must be positive (m)");
        }
        const auto p = Numbers(b["position"], field + ".position", 3);
        const double yaw = b.contains("yaw") ? Number(b["yaw"], field + ".yaw") : 0.0;
        planner::SceneBox box;
        box.size = Eigen::Vector3d(size[0], size[1], size[2]);
        box.X_WB.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        box.X_WB.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
        scene.boxes.push_back(box);
      }
    }
    if (doc.contains("robot")) {
      const json& r = doc["robot"];
      if (!r.is_object()) Fail("robot", "expected an object");
      KnownKeys(r, "robot", {"base", "reach"});
      planner::RobotReach reach;
      if (r.contains("base")) {
        const auto b = Numbers(r["base"], "robot.base", 3);
        reach.p_WBase = Eigen::Vector3d(b[0], b[1], b[2]);
      }
      if (!r.contains("reach")) Fail("robot.reach", "missing");
      reach.reach = Number(r["reach"], "robot.reach");
      if (!(reach.reach > 0)) Fail("robot.reach", "expected a positive length (m)");
      scene.robot = reach;
    }
    WarnOverlaps(file_, scene);
    return out;
  }

 private:
  std::string file_;
};

/// One searched hand x grasp type.
struct Search {
  const hands::HandModel* hand = nullptr;
  const hands::GraspType* grasp = nullptr;
  long long stored = 0;  // rows of the target for this hand x grasp (any status)
  long long force_closure = 0;
  Eigen::VectorXd q_preshape;  // joint positions of the grasp type's preshape
};

/// A loaded candidate with what the output needs.
struct Candidate {
  int search = -1;
  database::GraspSummary record;
  double metric = 0.0;  // NaN (NULL) ranks last
};

double MetricValue(const database::GraspSummary& r, const std::string& metric) {
  return metric == "volume_l1" ? r.volume_l1 : r.epsilon_l1;
}

/// Best first: larger key first, NaN/absent last, ties by hand, grasp and grid key.
bool Better(const Candidate& a, const Candidate& b, bool robust) {
  auto cmp = [](double x, double y) -> int {  // 1 when x ranks before y
    const bool nx = !std::isfinite(x), ny = !std::isfinite(y);
    if (nx != ny) return nx ? -1 : 1;
    if (nx) return 0;
    return x > y ? 1 : (x < y ? -1 : 0);
  };
  if (robust) {
    const double ra = a.record.robustness.value_or(std::nan(""));
    const double rb = b.record.robustness.value_or(std::nan(""));
    if (const int c = cmp(ra, rb); c != 0) return c > 0;
  }
  if (const int c = cmp(a.metric, b.metric); c != 0) return c > 0;
  return a.record.key < b.record.key;
}

geometry::TriangleMesh BoxMesh(const planner::SceneBox& box) {
  geometry::TriangleMesh m;
  const Eigen::Vector3d h = 0.5 * box.size;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d p((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(),
                            (i & 4) ? h.z() : -h.z());
    m.vertices.push_back(box.X_WB * p);
  }
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces) {
    m.triangles.emplace_back(f[0], f[1], f[2]);
    m.triangles.emplace_back(f[0], f[2], f[3]);
  }
  return m;
}

Runner SetupQuery(CLI::App& app) {
  auto opt = std::make_shared<QueryOptions>();
  app.add_option("--db", opt->db, "experience database file")->required();
  app.add_option("--scene", opt->scene, "scene JSON file (interface.md)")->required();
  app.add_option("--top", opt->top, "number of grasps to return (default 5)");
  app.add_option("--rank", opt->rank,
                 "quality (the grasp type's metric, default) or robust (stored robustness "
                 "first, then the metric)");
  app.add_option("--metric", opt->metric,
                 "auto (default: epsilon_l1 for power, volume_l1 for precision grasps; "
                 "epsilon_l1 when both kinds are searched), epsilon_l1 or volume_l1");
  app.add_option("--human", opt->human,
                 "human grasp type (Table I, e.g. \"Power Sphere\") mapped to the hand's type");
  app.add_option("--mode", opt->mode, "stored grasps of this mode: kinematic (default) or dynamic");
  app.add_option("--clearance", opt->clearance,
                 "the hand collides within this distance (m) of an obstacle, default 1e-4");
  app.add_option("--export", opt->export_path,
                 "write the scene with the best grasp as a mesh file (.obj .ply .stl .glb .gltf)");
  app.add_flag("--all", opt->all,
               "test every candidate (exact rejection counts) instead of stopping at --top");
  app.add_flag("--json", opt->json, "print one JSON document");
  return [opt]() {
    if (opt->top < 0 || opt->top > 1000000) throw std::invalid_argument("--top must be >= 0");
    if (opt->rank != "quality" && opt->rank != "robust") {
      throw std::invalid_argument("--rank must be 'quality' or 'robust', got '" + opt->rank + "'");
    }
    if (opt->metric != "auto" && opt->metric != "epsilon_l1" && opt->metric != "volume_l1") {
      throw std::invalid_argument("--metric must be auto, epsilon_l1 or volume_l1, got '" +
                                  opt->metric + "'");
    }
    if (opt->mode != "kinematic" && opt->mode != "dynamic") {
      throw std::invalid_argument("--mode must be 'kinematic' or 'dynamic', got '" + opt->mode +
                                  "'");
    }
    if (!(opt->clearance > 0) || opt->clearance > 0.1) {
      throw std::invalid_argument("--clearance must be in (0, 0.1] m");
    }
    if (!opt->human.empty()) hands::CanonicalHumanGrasp(opt->human);  // names a bad value
    const SceneFile sf = SceneParser(opt->scene).Parse();
    const planner::Scene& scene = sf.scene;
    const planner::SceneObject& target = scene.objects[scene.target];
    const std::string& model = sf.models[scene.target];
    const database::ExperienceDb db =
        database::ExperienceDb::Open(opt->db, database::OpenMode::kReadOnly);

    // The database's name of the target: its scene name, or (for a file
    // whose rows were built under the file's stem) the stem.
    std::string db_object = target.name;
    {
      database::GraspFilter f;
      f.object = db_object;
      f.model = model;
      f.mode = opt->mode;
      const std::string& stem = sf.stems[scene.target];
      if (db.CountGrasps(f) == 0 && !stem.empty() && stem != db_object) {
        f.object = stem;
        if (db.CountGrasps(f) > 0) db_object = stem;
      }
    }

    // Hands and grasp types to search.
    std::vector<hands::HandModel> hand_models;
    if (sf.hand) {
      try {
        hand_models.push_back(hands::LoadHand(*sf.hand));
      } catch (const core::InputError& e) {
        throw std::invalid_argument(opt->scene + ": hand: " + e.what());
      }
    } else {
      for (const auto& name : hands::BuiltinHandNames())
        hand_models.push_back(hands::LoadHand(name));
    }
    std::vector<Search> searches;
    for (const auto& hand : hand_models) {
      std::vector<const hands::GraspType*> types;
      if (!opt->human.empty()) {
        if (sf.grasp) {
          throw std::invalid_argument("--human and the scene's 'grasp' exclude each other");
        }
        const hands::MappedGrasp m = hands::MapHumanGrasp(opt->human, hand);
        types.push_back(&hand.FindGraspType(m.grasp));
      } else if (sf.grasp) {
        try {
          types.push_back(&hand.FindGraspType(*sf.grasp));
        } catch (const core::InputError& e) {
          throw std::invalid_argument(opt->scene + ": grasp: " + e.what());
        }
      } else {
        for (const auto& g : hand.grasp_types()) types.push_back(&g);
      }
      for (const auto* g : types) {
        database::GraspFilter f;
        f.object = db_object;
        f.model = model;
        f.hand = hand.name();
        f.grasp = g->name;
        f.mode = opt->mode;
        Search s{&hand, g, db.CountGrasps(f), 0,
                 hands::JointPositions(hand, hands::ClampDofs(hand, g->preshape))};
        if (s.stored == 0 && !sf.hand) continue;  // autonomous search: only stored pairs
        f.force_closure_only = true;
        s.force_closure = s.stored > 0 ? db.CountGrasps(f) : 0;
        searches.push_back(s);
      }
    }

    // The metric.
    std::string metric = opt->metric;
    if (metric == "auto") {
      std::set<hands::GraspType::Kind> kinds;
      for (const auto& s : searches) kinds.insert(s.grasp->kind);
      metric = kinds.size() == 1 && *kinds.begin() == hands::GraspType::Kind::kPrecision
                   ? "volume_l1"
                   : "epsilon_l1";
    }

    std::vector<std::unique_ptr<planner::SceneChecker>> checkers;
    planner::SweepOptions so;
    so.clearance = opt->clearance;
    for (const auto& hand : hand_models) {
      checkers.push_back(std::make_unique<planner::SceneChecker>(scene, hand, so));
    }
    auto checker_of = [&](const Search& s) {
      for (std::size_t h = 0; h < hand_models.size(); ++h) {
        if (&hand_models[h] == s.hand) return checkers[h].get();
      }
      return checkers.front().get();
    };

    // Candidates: one indexed SELECT per hand x grasp type, best first.
    // Joints are decoded only for the candidates tested.
    std::vector<Candidate> candidates;
    std::vector<Eigen::VectorXd> q_final;
    long long stored = 0, not_force_closure = 0, n_candidates = 0, no_robustness = 0;
    int streams = 0;
    for (const Search& s : searches) {
      stored += s.stored;
      not_force_closure += s.stored - s.force_closure;
      n_candidates += s.force_closure;
      streams += s.force_closure > 0 ? 1 : 0;
    }
    const bool robust = opt->rank == "robust";
    planner::ApplicableSelector selector(opt->top, opt->all);
    auto offer = [&](int i) {
      const Candidate& c = candidates[i];
      const Search& s = searches[c.search];
      planner::StoredGrasp g;
      g.X_OH = c.record.X_OH;
      g.X_OH_pregrasp = c.record.X_OH_pregrasp;
      g.retract = c.record.retract;
      g.q_preshape = s.q_preshape;
      g.q_final = s.q_preshape;
      for (const auto& [name, value] : database::ParseJointsJson(c.record.joints_json)) {
        const int j = s.hand->FindJoint(name);
        if (j >= 0 && std::isfinite(value)) g.q_final(j) = value;
      }
      if (static_cast<int>(q_final.size()) <= i) q_final.resize(i + 1);
      q_final[i] = g.q_final;
      selector.Offer(*checker_of(s), g, i);
    };
    // With one stream ranked by its metric the database's order is the
    // ranking: rows are tested as they are read, and reading stops once
    // --top applicable grasps are found. Otherwise all candidates are read
    // and ranked first.
    const bool stream = streams == 1 && !robust;
    for (std::size_t si = 0; si < searches.size(); ++si) {
      const Search& s = searches[si];
      if (s.force_closure == 0) continue;
      database::GraspFilter f;
      f.object = db_object;
      f.model = model;
      f.hand = s.hand->name();
      f.grasp = s.grasp->name;
      f.mode = opt->mode;
      f.force_closure_only = true;
      f.order_by = metric;
      db.ForEachGraspSummary(f, [&](const database::GraspSummary& r) {
        Candidate c;
        c.search = static_cast<int>(si);
        c.metric = MetricValue(r, metric);
        if (!r.robustness) ++no_robustness;
        c.record = r;
        candidates.push_back(std::move(c));
        if (!stream) return true;
        offer(static_cast<int>(candidates.size()) - 1);
        return !selector.done();
      });
    }
    if (!stream) {
      if (robust && no_robustness > 0) {
        Warn(std::to_string(no_robustness) + " of " + std::to_string(candidates.size()) +
             " candidate grasps have no stored robustness (run graspx robustness); they rank "
             "last");
      }
      std::stable_sort(
          candidates.begin(), candidates.end(),
          [&](const Candidate& a, const Candidate& b) { return Better(a, b, robust); });
      for (int i = 0; i < static_cast<int>(candidates.size()) && !selector.done(); ++i) offer(i);
    }
    const planner::Selection& sel = selector.selection();

    // Output.
    if (stored == 0) {
      Warn("the database has no " + opt->mode + " grasps of '" + db_object + "' (model " + model +
           ")" + (sf.hand ? " with hand " + *sf.hand : std::string()) +
           (sf.grasp ? " and grasp " + *sf.grasp : std::string()));
    }
    const Eigen::Isometry3d& X_WO = target.X_WO;
    json grasps = json::array();
    for (int idx : sel.chosen) {
      const Candidate& c = candidates[idx];
      const Search& s = searches[c.search];
      const auto& r = c.record;
      const auto& X_HP = s.hand->X_HP();
      json g;
      g["hand"] = s.hand->name();
      g["grasp"] = s.grasp->name;
      g["kind"] = hands::KindName(s.grasp->kind);
      g["object"] = r.key.object;
      g["model"] = r.key.model;
      g["theta"] = r.theta;
      g["phi"] = r.phi;
      g["psi"] = r.psi;
      g["retract"] = r.retract;
      g["grid_index"] = {r.key.i_theta, r.key.i_phi, r.key.i_psi, r.key.i_retract};
      g["metric"] = metric;
      g["quality"] = std::isfinite(c.metric) ? json(c.metric) : json(nullptr);
      g["epsilon_l1"] = std::isfinite(r.epsilon_l1) ? json(r.epsilon_l1) : json(nullptr);
      g["volume_l1"] = std::isfinite(r.volume_l1) ? json(r.volume_l1) : json(nullptr);
      g["robustness"] = r.robustness ? json(*r.robustness) : json(nullptr);
      g["hand_pose"] = PoseJson(X_WO * r.X_OH * X_HP);
      g["hand_base_pose"] = PoseJson(X_WO * r.X_OH);
      g["pregrasp_pose"] = PoseJson(X_WO * r.X_OH_pregrasp * X_HP);
      json joints = json::object();
      for (int j = 0; j < s.hand->num_joints(); ++j) {
        joints[s.hand->joint(j).name] = q_final[idx](j);
      }
      g["joints"] = joints;
      grasps.push_back(g);
    }
    json rejected = json::object();
    rejected["not_force_closure"] = not_force_closure;
    rejected["collision"] = sel.collision;
    rejected["out_of_reach"] = sel.out_of_reach;
    json by_obstacle = json::object();
    if (!checkers.empty()) {
      for (int o = 0; o < checkers.front()->num_obstacles(); ++o) {
        by_obstacle[checkers.front()->obstacle_name(o)] =
            o < static_cast<int>(sel.collisions_by_obstacle.size()) ? sel.collisions_by_obstacle[o]
                                                                    : 0;
      }
    }
    json searched = json::array();
    for (const auto& s : searches) {
      searched.push_back({{"hand", s.hand->name()},
                          {"grasp", s.grasp->name},
                          {"kind", hands::KindName(s.grasp->kind)},
                          {"stored", s.stored},
                          {"force_closure", s.force_closure}});
    }
    json doc;
    doc["target"] = target.name;
    doc["object"] = db_object;
    doc["model"] = model;
    doc["metric"] = metric;
    doc["rank"] = opt->rank;
    if (!opt->human.empty()) doc["human"] = hands::CanonicalHumanGrasp(opt->human);
    doc["grasps"] = grasps;
    doc["rejected"] = rejected;
    doc["collisions_by_obstacle"] = by_obstacle;
    doc["stored"] = stored;
    doc["candidates"] = n_candidates;
    doc["considered"] = sel.considered;
    doc["exhaustive"] = opt->all || sel.considered == n_candidates;
    doc["searched"] = searched;
    doc["target_pose"] = PoseJson(X_WO);

    if (!opt->export_path.empty()) {
      geometry::TriangleMesh mesh =
          TableMesh(X_WO.translation().x(), X_WO.translation().y(), scene.table_height);
      for (const auto& o : scene.objects) AppendMesh(&mesh, ObjectMesh(o.object, o.X_WO));
      for (const auto& b : scene.boxes) AppendMesh(&mesh, BoxMesh(b));
      if (!sel.chosen.empty()) {
        const Candidate& c = candidates[sel.chosen.front()];
        AppendMesh(&mesh, HandMesh(*searches[c.search].hand, q_final[sel.chosen.front()],
                                   X_WO * c.record.X_OH));
      } else {
        Warn("no applicable grasp: the exported scene has no hand");
      }
      ExportMesh(mesh, opt->export_path);
      doc["export"] = opt->export_path;
    }

    if (opt->json) {
      PrintJson(doc);
      return 0;
    }
    std::printf("target %s (%s/%s) at (%.3f, %.3f), metric %s, rank %s\n", target.name.c_str(),
                db_object.c_str(), model.c_str(), X_WO.translation().x(), X_WO.translation().y(),
                metric.c_str(), opt->rank.c_str());
    std::printf("stored %lld, candidates (force closure) %lld, considered %lld%s\n", stored,
                n_candidates, sel.considered,
                doc["exhaustive"].get<bool>() ? "" : " (stopped after --top)");
    std::printf("rejected: not_force_closure %lld, collision %lld, out_of_reach %lld\n",
                not_force_closure, sel.collision, sel.out_of_reach);
    if (grasps.empty()) {
      std::printf("no applicable grasp\n");
      return 0;
    }
    std::printf("%-4s %-9s %-18s %7s %7s %7s %7s %-10s %10s  %s\n", "#", "hand", "grasp", "theta",
                "phi", "psi", "retract", "metric", "quality", "palm position (world, m)");
    for (std::size_t i = 0; i < grasps.size(); ++i) {
      const json& g = grasps[i];
      const auto& p = g["hand_pose"]["position"];
      const double q = g["quality"].is_null() ? std::nan("") : g["quality"].get<double>();
      std::printf("%-4zu %-9s %-18s %7.3f %7.3f %7.3f %7.3f %-10s %10.4g  (%.3f, %.3f, %.3f)\n",
                  i + 1, g["hand"].get<std::string>().c_str(),
                  g["grasp"].get<std::string>().c_str(), g["theta"].get<double>(),
                  g["phi"].get<double>(), g["psi"].get<double>(), g["retract"].get<double>(),
                  metric.c_str(), q, p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
    }
    return 0;
  };
}

GRASPX_REGISTER_COMMAND("query", "best applicable stored grasps of a scene's target", SetupQuery);

}  // namespace
}  // namespace graspx::cli
