#include "functions.h"

#include <sstream>
#include <utility>

#include "calls.h"
#include "graspx/core/input_error.h"
#include "graspx/database/experience_db.h"
#include "graspx/database/export.h"
#include "graspx/experience/build.h"
#include "graspx/experience/catalog.h"
#include "graspx/experience/quality.h"
#include "graspx/experience/query.h"
#include "graspx/experience/robustness.h"
#include "graspx/experience/simulate.h"
#include "json_convert.h"

namespace py = pybind11;
using nlohmann::json;

namespace graspx::python {
namespace {

using core::InputError;
using experience::Reporter;

/// An N x 3 array (positions or normals) of the quality set.
json Rows3(py::handle value, const std::string& what) {
  const json rows = FromPython(value, what);
  bool ok = rows.is_array();
  for (const json& r : rows) ok = ok && r.is_array() && r.size() == 3;
  if (!ok) throw InputError(what + ": expected an N x 3 array of numbers, got " + rows.dump());
  return rows;
}

}  // namespace

py::object Objects() {
  return RunReleased([](const Reporter&) { return ToJson(experience::ListObjects()); });
}

py::object Hands(const OptionalText& hand) {
  return RunReleased(
      [&](const Reporter&) { return ToJson(experience::ListHands(hand.value_or(""))); });
}

py::object ObjectInfo(const std::filesystem::path& object, const std::string& model,
                      const std::string& units) {
  const experience::ObjectArg arg{object.string(), model, units};
  return RunReleased([&](const Reporter& r) { return ToJson(experience::DescribeObject(arg, r)); });
}

py::object Map(const OptionalText& human, const OptionalText& hand) {
  const experience::MapRequest request{human.value_or(""), hand.value_or("")};
  return RunReleased([&](const Reporter&) { return ToJson(experience::MapGrasps(request)); });
}

py::object Simulate(const SimulateArgs& a) {
  experience::SimulateRequest q;
  q.object = {a.object.string(), a.model, a.units};
  q.hand = a.hand;
  q.grasp = a.grasp;
  q.approach = Numbers(a.approach, "approach", 3, true);
  if (a.pose) {
    const std::vector<double> p = Numbers(*a.pose, "pose", 3);
    q.pose = {p[0], p[1], p[2]};
  }
  if (a.pose_error) {
    const std::vector<double> e = Numbers(*a.pose_error, "pose_error", 3);
    q.pose_error = {e[0], e[1], e[2]};
  }
  q.tolerance = a.tolerance;
  q.cone_edges = a.cone_edges;
  q.dynamic = a.dynamic;
  q.log_path = PathText(a.log);
  q.lift = a.lift;
  q.force = a.force;
  q.controller = a.controller;
  q.step = a.step;
  q.export_path = PathText(a.export_path);
  return RunReleased([&](const Reporter& r) { return ToJson(experience::Simulate(q, r)); });
}

py::object Quality(py::handle positions, py::handle normals, py::handle mu, py::handle center,
                   double max_radius, int cone_edges, const std::string& metrics,
                   const std::string& method) {
  const json p = Rows3(positions, "positions");
  const json n = Rows3(normals, "normals");
  if (p.size() != n.size()) {
    throw InputError("normals: " + std::to_string(n.size()) + " rows for " +
                     std::to_string(p.size()) + " positions");
  }
  const json m = FromPython(mu, "mu");
  if (m.is_array() && m.size() != p.size()) {
    throw InputError("mu: " + std::to_string(m.size()) + " values for " + std::to_string(p.size()) +
                     " contacts (give one, or one per contact)");
  }
  // The set in the input format of `graspx quality` (quality.md).
  json set = {{"cone_edges", cone_edges},
              {"center", FromPython(center, "center")},
              {"torque_scale", max_radius},
              {"contacts", json::array()}};
  if (!m.is_array()) set["mu"] = m;
  for (std::size_t i = 0; i < p.size(); ++i) {
    json c = {{"position", p[i]}, {"normal", n[i]}};
    if (m.is_array()) c["mu"] = m[i];
    set["contacts"].push_back(std::move(c));
  }
  experience::QualityRequest q;
  q.metrics = metrics == "both" ? "epsilon_l1,volume_l1" : metrics;
  q.method = method;
  const core::JsonDocument doc(std::move(set), "quality");
  return RunReleased([&](const Reporter&) { return ToJson(experience::EvaluateQuality(doc, q)); });
}

py::object Build(const BuildArgs& a) {
  experience::BuildRequest q;
  q.db = a.db.string();
  q.jobs = {{a.object.string(), a.model, a.units, a.hand, a.grasp, a.grid.value_or("")}};
  q.threads = a.threads;
  q.batch = a.batch;
  q.chunk = a.chunk;
  q.tolerance = a.tolerance;
  q.cone_edges = a.cone_edges;
  q.metrics = a.metrics;
  q.dynamic = a.dynamic;
  q.controller = a.controller;
  q.step = a.step;
  return RunReleased([&](const Reporter& r) { return ToJson(experience::RunBuild(q, r)); });
}

py::object Query(const QueryArgs& a) {
  experience::QueryRequest q;
  q.db = a.db.string();
  if (py::isinstance<py::dict>(a.scene)) {
    q.scene_json = FromPython(a.scene, "scene");
  } else {
    q.scene = py::module_::import("os").attr("fspath")(a.scene).cast<std::string>();
  }
  q.top = a.top;
  q.rank = a.rank;
  q.metric = a.metric;
  q.human = a.human.value_or("");
  q.mode = a.mode;
  q.clearance = a.clearance;
  q.all = a.all;
  q.export_path = PathText(a.export_path);
  return RunReleased([&](const Reporter& r) { return ToJson(experience::RunQuery(q, r)); });
}

py::object Robustness(const RobustnessArgs& a) {
  experience::RobustnessRequest q;
  q.db = a.db.string();
  q.object = {a.object.string(), a.model, a.units};
  q.execute_model = a.execute_model.value_or("");
  q.hand = a.hand;
  q.grasp = a.grasp;
  q.top = a.top;
  q.errors = a.errors;
  if (q.errors.empty()) throw InputError("errors: empty list");
  q.trials = a.trials;
  q.rotations = a.rotations;
  q.rotation_step = a.rotation_step;
  q.max_rotation = a.max_rotation;
  q.seed = a.seed;
  q.threads = a.threads;
  q.dynamic = a.dynamic;
  q.lift = a.lift;
  q.controller = a.controller;
  q.step = a.step;
  q.store = a.store;
  q.details = a.details;
  q.csv = PathText(a.csv);
  q.svg = PathText(a.svg);
  return RunReleased([&](const Reporter& r) { return ToJson(experience::RunRobustness(q, r)); });
}

py::object Export(const ExportArgs& a) {
  database::ExportOptions options;
  options.format = database::ExportFormat::kJson;
  options.with_contacts = a.contacts;
  options.filter.object = a.object;
  options.filter.model = a.model;
  options.filter.hand = a.hand;
  options.filter.grasp = a.grasp;
  options.filter.mode = a.mode;
  options.filter.force_closure_only = a.force_closure_only;
  return RunReleased([&](const Reporter&) {
    const auto db = database::ExperienceDb::Open(a.db, database::OpenMode::kReadOnly);
    std::ostringstream out;
    database::ExportGrasps(db, out, options);
    return json::parse(out.str());
  });
}

}  // namespace graspx::python
