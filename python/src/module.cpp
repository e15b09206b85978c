// The Python module `graspx`: the keyword arguments, defaults and docstrings
// of each function (functions.h), and the error translation.
#include <cmath>
#include <exception>
#include <stdexcept>
#include <string>

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "functions.h"
#include "graspx/core/input_error.h"

namespace py = pybind11;
using namespace py::literals;

namespace graspx::python {
namespace {

constexpr double kPi = 3.14159265358979323846;

void DefineCatalog(py::module_& m) {
  m.def("objects", &Objects, "The built-in objects: {'objects': [{'name', 'models'}]}.");
  m.def("hands", &Hands, "hand"_a = py::none(),
        "The built-in hands (or one hand by name or .hand.json) with their DOFs and grasp "
        "types, as `graspx hands --json`.");
  m.def("object_info", &ObjectInfo, "object"_a, "model"_a = "full", "units"_a = "m",
        "Geometry and mass properties of an object (built-in name, mesh file or description "
        "JSON; mesh files in metres unless units='mm'), as `graspx object-info --json`: "
        "volume (m^3), center_of_mass (m, object frame), max_radius (m), bbox ...");
  m.def("map", &Map, "human"_a = py::none(), "hand"_a = py::none(),
        "Human grasp types (Table I) mapped to robot grasp types, as `graspx map --json`.");
}

void DefineSimulate(py::module_& m) {
  m.def(
      "simulate",
      [](const std::filesystem::path& object, const std::string& hand, const std::string& grasp,
         const std::vector<double>& approach, const std::string& model,
         const std::optional<std::vector<double>>& pose, bool dynamic, const std::string& units,
         double tolerance, int cone_edges, bool lift, double force, const OptionalPath& log,
         const OptionalPath& export_path, const std::string& controller,
         const std::optional<std::vector<double>>& pose_error, double step) {
        return Simulate({object, hand, grasp, approach, model, units, pose, pose_error, dynamic,
                         lift, controller, step, tolerance, force, cone_edges, log, export_path});
      },
      "object"_a, "hand"_a, "grasp"_a, "approach"_a, "model"_a = "full", "pose"_a = py::none(),
      "dynamic"_a = false, "units"_a = "m", "tolerance"_a = 1e-4, "cone_edges"_a = 8,
      "lift"_a = false, "force"_a = 5.0, "log"_a = py::none(), "export"_a = py::none(),
      "controller"_a = "graspx", "pose_error"_a = py::none(), "step"_a = dynamics::kDefaultStep,
      "One grasp, as `graspx simulate --json`. approach = (theta, phi, psi[, retract]) in rad "
      "(and m); pose = (x, y, yaw) of the object on the table (m, rad); pose_error = (dx, dy, "
      "yaw): the object lies displaced by this error from where the grasp was planned (one "
      "robustness trial). Contacts are in the "
      "object frame (normals into the object), hand_pose is the palm frame in the world. "
      "dynamic=True runs the Bullet dynamics with the tactile controller (force in N, log: a "
      "CSV file of the controller, lift: the lift test, step: the simulation and control step "
      "in s, 0.0025 is GraspIt!'s, 2.5x faster and less accurate).");
}

void DefineQuality(py::module_& m) {
  m.def("quality", &Quality, "positions"_a, "normals"_a, "mu"_a, "center"_a, "max_radius"_a,
        "cone_edges"_a = 8, "metrics"_a = "both", "method"_a = "fast",
        "Wrench-space quality of one contact set, as `graspx quality --json` (quality.md): "
        "positions and normals N x 3 (object frame, m; normals into the object), mu one "
        "number or one per contact, center the torque reference (m), max_radius the torque "
        "scale (m). metrics: 'both', 'epsilon_l1' or 'volume_l1'.");
}

void DefineBuild(py::module_& m) {
  m.def(
      "build",
      [](const std::filesystem::path& db, const std::filesystem::path& object,
         const std::string& hand, const std::string& grasp, const std::string& model,
         const OptionalText& grid, int threads, const std::string& units, int batch, int chunk,
         double tolerance, int cone_edges, const std::string& metrics, bool dynamic,
         const std::string& controller, double step) {
        return Build({db, object, hand, grasp, model, units, grid, threads, batch, chunk,
                      cone_edges, tolerance, metrics, dynamic, controller, step});
      },
      "db"_a, "object"_a, "hand"_a, "grasp"_a, "model"_a = "full", "grid"_a = py::none(),
      "threads"_a = 0, "units"_a = "m", "batch"_a = 512, "chunk"_a = 0, "tolerance"_a = 1e-4,
      "cone_edges"_a = 8, "metrics"_a = "auto", "dynamic"_a = false, "controller"_a = "graspx",
      "step"_a = dynamics::kDefaultStep,
      "Sweep the approach grid (grid 'AxBxC[xD]', default 9x17x9[x6]) of an object x hand x "
      "grasp type (or 'all') and store every grasp in the database, as `graspx build --json`. "
      "Resumes an interrupted build; threads=0 uses every core.");
}

void DefineQuery(py::module_& m) {
  m.def(
      "query",
      [](const std::filesystem::path& db, py::object scene, int top, const std::string& rank,
         const std::string& metric, const OptionalText& human, const std::string& mode,
         double clearance, bool all, const OptionalPath& export_path) {
        return Query({db, scene, top, rank, metric, mode, human, clearance, all, export_path});
      },
      "db"_a, "scene"_a, "top"_a = 5, "rank"_a = "quality", "metric"_a = "auto",
      "human"_a = py::none(), "mode"_a = "kinematic", "clearance"_a = 1e-4, "all"_a = false,
      "export"_a = py::none(),
      "The best applicable stored grasps of a scene's target, as `graspx query --json`. scene: "
      "a scene file (path) or the scene as a dict (interface.md; object files relative to the "
      "working directory). Poses in the world frame.");
}

void DefineRobustness(py::module_& m) {
  m.def(
      "robustness",
      [](const std::filesystem::path& db, const std::filesystem::path& object,
         const std::string& hand, const std::string& grasp, const std::string& model,
         const OptionalText& execute_model, int top, const std::vector<double>& errors, int trials,
         bool rotations, double rotation_step, double max_rotation, long long seed, int threads,
         bool dynamic, bool lift, bool store, bool details, const std::string& units,
         const OptionalPath& csv, const OptionalPath& svg, const std::string& controller,
         double step) {
        return Robustness({db,      object,        hand,    grasp,         model,
                           units,   execute_model, errors,  top,           trials,
                           threads, rotations,     dynamic, lift,          store,
                           details, controller,    step,    rotation_step, max_rotation,
                           seed,    csv,           svg});
      },
      "db"_a, "object"_a, "hand"_a, "grasp"_a, "model"_a = "full", "execute_model"_a = py::none(),
      "top"_a = 50, "errors"_a = std::vector<double>{0, 0.01, 0.02, 0.03, 0.04}, "trials"_a = 50,
      "rotations"_a = false, "rotation_step"_a = kPi / 180, "max_rotation"_a = kPi, "seed"_a = 1,
      "threads"_a = 0, "dynamic"_a = false, "lift"_a = false, "store"_a = true, "details"_a = false,
      "units"_a = "m", "csv"_a = py::none(), "svg"_a = py::none(), "controller"_a = "graspx",
      "step"_a = dynamics::kDefaultStep,
      "Success rate of the best stored grasps under object pose errors (errors: translation "
      "lengths in m; rotations: each grasp's rotation tolerance in rad), as `graspx robustness "
      "--json`. store=False leaves the database's robustness column alone.");
}

void DefineExport(py::module_& m) {
  m.def(
      "export",
      [](const std::filesystem::path& db, const OptionalText& object, const OptionalText& model,
         const OptionalText& hand, const OptionalText& grasp, const OptionalText& mode,
         bool force_closure_only, bool contacts) {
        return Export({db, object, model, hand, grasp, mode, force_closure_only, contacts});
      },
      "db"_a, "object"_a = py::none(), "model"_a = py::none(), "hand"_a = py::none(),
      "grasp"_a = py::none(), "mode"_a = py::none(), "force_closure_only"_a = false,
      "contacts"_a = true,
      "The database's grasps, as `graspx export --format json`: {'grasps': [...]}.");
}

}  // namespace
}  // namespace graspx::python

PYBIND11_MODULE(graspx, m) {
  m.doc() =
      "graspx: grasp-experience planning. Each function mirrors a command of the graspx "
      "program and returns the document its --json prints. Bad input raises ValueError with "
      "the command's message.";
  m.attr("__version__") = GRASPX_VERSION;
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const graspx::core::InputError& e) {  // user input at fault: exit 2 in the CLI
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const py::builtin_exception&) {
      throw;  // pybind11's own (argument casts): its default translation
    } catch (const std::logic_error& e) {
      // A broken precondition inside graspx is an internal failure (exit 1 in
      // the CLI), not a ValueError (pybind11's default for invalid_argument).
      PyErr_SetString(PyExc_RuntimeError, (std::string("internal: ") + e.what()).c_str());
    }
  });
  graspx::python::DefineCatalog(m);
  graspx::python::DefineSimulate(m);
  graspx::python::DefineQuality(m);
  graspx::python::DefineBuild(m);
  graspx::python::DefineQuery(m);
  graspx::python::DefineRobustness(m);
  graspx::python::DefineExport(m);
}
