#pragma once
/// @file
/// The inputs every use case shares: which object (built-in name, mesh file or
/// description, with its model and units) and thread counts.
#include <string>

#include "graspx/dynamics/execute.h"
#include "graspx/dynamics/grasp_controller.h"
#include "graspx/experience/reporter.h"
#include "graspx/objects/object.h"

namespace graspx::experience {

/// An object as a user names it (the CLI's --object, --model, --units).
struct ObjectArg {
  std::string object;          ///< built-in name, mesh file or object description JSON
  std::string model = "full";  ///< "full", "primitive", or a description's model name
  std::string units = "m";     ///< units of a mesh file: "m" or "mm"
};

/// "m" -> 1, "mm" -> 0.001.
/// @throws core::InputError "--units: expected m or mm, got '<units>'".
double UnitsScale(const std::string& units);

/// Loads the object, passing its load warnings to `reporter`.
/// @throws core::InputError naming the unknown name, model or bad file.
objects::Object LoadObject(const ObjectArg& arg, const Reporter& reporter);

/// The dynamic control law of `controller` ("graspx" or "seed"; another than
/// "graspx" needs `dynamic`).
/// @throws core::InputError "--controller '<x>': must be seed or graspx" or
///   "--controller needs --dynamic".
dynamics::ControlLaw CheckController(const std::string& controller, bool dynamic);

/// Checks a dynamic simulation and control step (s): in [1e-4, 1e-2] (10 kHz
/// to 100 Hz; a finer step costs in proportion), and another than
/// dynamics::kDefaultStep needs `dynamic`.
/// @throws core::InputError "--step <x>: must be in [0.0001, 0.01] s" or
///   "--step needs --dynamic".
void CheckStep(double step, bool dynamic);

/// The dynamic execution options every use case starts from: the user's
/// control law (`controller`, "graspx" or "seed", checked by CheckController),
/// step (s, checked by CheckStep) and friction-pyramid edges; the defaults of
/// dynamics::DynamicOptions for the rest.
dynamics::DynamicOptions UserDynamicOptions(const std::string& controller, double step,
                                            int cone_edges);

/// Worker threads for a requested count: `threads` itself when > 0, else the
/// number of cores this process may run on (its CPU affinity, which mpirun
/// and srun may narrow to some cores of the node; at least 1).
int ResolveThreads(int threads);

/// Checks a requested thread count (0 = all cores).
/// @throws core::InputError "--threads <n>: must be in 0..1024".
void CheckThreads(int threads);

}  // namespace graspx::experience
