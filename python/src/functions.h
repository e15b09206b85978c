#pragma once
/// @file
/// The functions of the Python module `graspx`, one per command
/// (interface.md, "Python module graspx"). Each builds the use case's request
/// from its arguments, runs it with the GIL released and returns the
/// command's --json document as Python objects. Units are SI (m, rad, N);
/// frames as the command documents them (contacts in the object frame, poses
/// in the world frame). Bad input throws core::InputError (ValueError in
/// Python) with the command's message.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/pybind11.h>

#include "graspx/dynamics/execute.h"

namespace graspx::python {

using OptionalPath = std::optional<std::filesystem::path>;
using OptionalText = std::optional<std::string>;

pybind11::object Objects();
pybind11::object Hands(const OptionalText& hand);
pybind11::object ObjectInfo(const std::filesystem::path& object, const std::string& model,
                            const std::string& units);
pybind11::object Map(const OptionalText& human, const OptionalText& hand);

struct SimulateArgs {
  std::filesystem::path object;
  std::string hand, grasp;
  std::vector<double> approach;  ///< theta, phi, psi (rad)[, retract (m)]
  std::string model, units;
  std::optional<std::vector<double>> pose;  ///< x, y (m), yaw (rad) on the table
  /// dx, dy (m), yaw (rad): the object's error from where the grasp was planned
  std::optional<std::vector<double>> pose_error;
  bool dynamic = false, lift = false;
  std::string controller = "graspx";
  double step = dynamics::kDefaultStep;  ///< dynamic only: simulation step (s)
  double tolerance = 1e-4, force = 5.0;
  int cone_edges = 8;
  OptionalPath log, export_path;
};
pybind11::object Simulate(const SimulateArgs& args);

/// One contact set: positions and normals N x 3 (object frame, m; normals
/// into the object), mu one number or N, center [3] (m), max_radius (m, the
/// torque scale); metrics "both", "epsilon_l1", "volume_l1" or a list.
pybind11::object Quality(pybind11::handle positions, pybind11::handle normals, pybind11::handle mu,
                         pybind11::handle center, double max_radius, int cone_edges,
                         const std::string& metrics, const std::string& method);

struct BuildArgs {
  std::filesystem::path db, object;
  std::string hand, grasp, model, units;
  OptionalText grid;
  int threads = 0, batch = 512, chunk = 0, cone_edges = 8;
  double tolerance = 1e-4;
  std::string metrics = "auto";
  bool dynamic = false;
  std::string controller = "graspx";
  double step = dynamics::kDefaultStep;  ///< dynamic only: simulation step (s)
};
pybind11::object Build(const BuildArgs& args);

struct QueryArgs {
  std::filesystem::path db;
  pybind11::handle scene;  ///< a path (str, os.PathLike) or a dict
  int top = 5;
  std::string rank, metric, mode;
  OptionalText human;
  double clearance = 1e-4;
  bool all = false;
  OptionalPath export_path;
};
pybind11::object Query(const QueryArgs& args);

struct RobustnessArgs {
  std::filesystem::path db, object;
  std::string hand, grasp, model, units;
  OptionalText execute_model;
  std::vector<double> errors;
  int top = 50, trials = 50, threads = 0;
  bool rotations = false, dynamic = false, lift = false, store = true, details = false;
  std::string controller = "graspx";
  double step = dynamics::kDefaultStep;  ///< dynamic only: simulation step (s)
  double rotation_step = 0, max_rotation = 0;
  long long seed = 1;
  OptionalPath csv, svg;
};
pybind11::object Robustness(const RobustnessArgs& args);

struct ExportArgs {
  std::filesystem::path db;
  OptionalText object, model, hand, grasp, mode;
  bool force_closure_only = false;
  bool contacts = true;
};
/// `graspx export --format json`: {"grasps": [...]}.
pybind11::object Export(const ExportArgs& args);

}  // namespace graspx::python
