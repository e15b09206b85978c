#include "graspx/experience/inputs.h"

#include <sched.h>

#include <algorithm>
#include <sstream>
#include <thread>

#include "graspx/core/input_error.h"
#include "graspx/objects/library.h"

namespace graspx::experience {

double UnitsScale(const std::string& units) {
  if (units == "m") return 1.0;
  if (units == "mm") return 0.001;
  throw core::InputError("--units: expected m or mm, got '" + units + "'");
}

objects::Object LoadObject(const ObjectArg& arg, const Reporter& reporter) {
  objects::Object o = objects::LoadObject(arg.object, arg.model, UnitsScale(arg.units));
  for (const auto& w : o.warnings()) reporter.Warn(w);
  return o;
}

dynamics::ControlLaw CheckController(const std::string& controller, bool dynamic) {
  if (controller != "seed" && controller != "graspx") {
    throw core::InputError("--controller '" + controller + "': must be seed or graspx");
  }
  if (controller != "graspx" && !dynamic) throw core::InputError("--controller needs --dynamic");
  return dynamics::ParseControlLaw(controller);
}

void CheckStep(double step, bool dynamic) {
  if (!(step >= 1e-4 && step <= 1e-2)) {
    std::ostringstream text;
    text << step;
    throw core::InputError("--step " + text.str() + ": must be in [0.0001, 0.01] s");
  }
  if (step != dynamics::kDefaultStep && !dynamic) throw core::InputError("--step needs --dynamic");
}

dynamics::DynamicOptions UserDynamicOptions(const std::string& controller, double step,
                                            int cone_edges) {
  dynamics::DynamicOptions dopt;
  dopt.controller = dynamics::ParseControlLaw(controller);
  dopt.step = step;
  dopt.cone_edges = cone_edges;
  return dopt;
}

int ResolveThreads(int threads) {
  if (threads > 0) return threads;
  // The CPUs this process may run on: under mpirun or srun a rank is often
  // bound to some cores of the node (docs/cluster.md).
  cpu_set_t cpus;
  if (sched_getaffinity(0, sizeof(cpus), &cpus) == 0) return std::max(1, CPU_COUNT(&cpus));
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

void CheckThreads(int threads) {
  if (threads < 0 || threads > 1024) {
    throw core::InputError("--threads " + std::to_string(threads) + ": must be in 0..1024");
  }
}

}  // namespace graspx::experience
