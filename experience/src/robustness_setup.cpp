#include "robustness_setup.h"

#include <unistd.h>

#include <cmath>
#include <filesystem>

#include "graspx/core/atomic_file.h"
#include "graspx/core/input_error.h"
#include "graspx/experience/inputs.h"
#include "success_chart.h"

namespace graspx::experience {

using core::InputError;

namespace {

void CheckErrors(const std::vector<double>& errors) {
  if (errors.empty()) throw InputError("--errors: empty list");
  for (double v : errors) {
    if (!std::isfinite(v)) throw InputError("--errors: values must be finite numbers");
    if (v < 0) {
      throw InputError("--errors: error length " + std::to_string(v) + " m is negative");
    }
    if (v > 10) {
      throw InputError("--errors: error length " + std::to_string(v) + " m is larger than 10 m");
    }
  }
}

void CheckOutputPath(const std::string& flag, const std::string& path) {
  if (path.empty()) return;
  try {
    core::CheckWritablePath(path);
  } catch (const InputError& e) {
    throw e.WithContext(flag);
  }
}

}  // namespace

void CheckRobustnessRequest(const RobustnessRequest& r) {
  using internal::Num;
  CheckErrors(r.errors);
  CheckController(r.controller, r.dynamic);
  CheckStep(r.step, r.dynamic);
  if (r.trials < 1 || r.trials > 1000000) {
    throw InputError("--trials " + std::to_string(r.trials) + ": must be in 1..1000000");
  }
  if (r.top < 1 || r.top > 100000) {
    throw InputError("--top " + std::to_string(r.top) + ": must be in 1..100000");
  }
  CheckThreads(r.threads);
  if (r.seed < 0) throw InputError("--seed " + std::to_string(r.seed) + ": must be >= 0");
  if (!(r.max_rotation > 0) || r.max_rotation > kPi + 1e-9) {
    throw InputError("--max-rotation " + Num(r.max_rotation) + ": must be in (0, pi] rad");
  }
  if (!(r.rotation_step > 0) || r.rotation_step > r.max_rotation) {
    throw InputError("--rotation-step " + Num(r.rotation_step) +
                     ": must be in (0, --max-rotation] rad");
  }
  if (r.lift && !r.dynamic) throw InputError("--lift needs --dynamic");
  CheckOutputPath("--csv", r.csv);
  CheckOutputPath("--svg", r.svg);
  if (r.max_rotation / r.rotation_step > 100000) {
    throw InputError("--rotation-step " + Num(r.rotation_step) +
                     ": more than 100000 steps to --max-rotation");
  }
  if (static_cast<double>(r.trials) * r.errors.size() > 1e7) {
    throw InputError("--trials " + std::to_string(r.trials) + " x " +
                     std::to_string(r.errors.size()) +
                     " error levels: more than 10 million trials");
  }
  if (!std::filesystem::exists(r.db)) throw InputError("--db '" + r.db + "': no such file");
}

namespace internal {

bool MayStore(const RobustnessRequest& request, const Reporter& reporter) {
  if (!request.store) return false;
  if (::access(request.db.c_str(), W_OK) == 0) return true;
  reporter.Warn("--db '" + request.db +
                "' is not writable: the grasps' robustness is not stored (--no-store silences "
                "this)");
  return false;
}

std::vector<database::GraspRecord> LoadTestedGrasps(const database::ExperienceDb& db,
                                                    const objects::Object& planned,
                                                    const hands::HandModel& hand,
                                                    const hands::GraspType& grasp, int top) {
  const bool precision = grasp.kind == hands::GraspType::Kind::kPrecision;
  database::GraspFilter filter;
  filter.object = planned.name();
  filter.model = planned.model();
  filter.hand = hand.name();
  filter.grasp = grasp.name;
  filter.mode = "kinematic";
  filter.force_closure_only = true;
  filter.order_by = precision ? "volume_l1" : "epsilon_l1";
  filter.limit = top;
  std::vector<database::GraspRecord> records = db.LoadGrasps(filter);
  if (records.empty()) {
    throw InputError("--db '" + db.path().string() +
                     "': no stored force-closure kinematic grasps for object '" + planned.name() +
                     "' model '" + planned.model() + "', hand '" + hand.name() + "', grasp '" +
                     grasp.name + "' (run graspx build first)");
  }
  return records;
}

planner::SimulationOptions StoredSimulationOptions(const database::ExperienceDb& db,
                                                   const objects::Object& planned,
                                                   const hands::HandModel& hand,
                                                   const hands::GraspType& grasp) {
  planner::SimulationOptions so;
  so.power_metrics = so.precision_metrics = planner::Metrics::kEpsilon;  // closure only
  const auto build =
      db.FindBuild(planned.name(), planned.model(), hand.name(), grasp.name, "kinematic");
  if (!build) return so;
  if (build->cone_edges >= 3) so.cone_edges = build->cone_edges;
  if (build->parameters_json.empty()) return so;
  const nlohmann::json p = nlohmann::json::parse(build->parameters_json, nullptr, false);
  if (p.is_object() && p.contains("contact_tolerance") && p["contact_tolerance"].is_number()) {
    const double tol = p["contact_tolerance"].get<double>();
    if (tol > 0 && tol <= 0.01) so.contact_tolerance = tol;
  }
  return so;
}

}  // namespace internal
}  // namespace graspx::experience
