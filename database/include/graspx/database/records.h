#pragma once
/// @file
/// Plain record types of the grasp-experience database.
///
/// These are value types only: they know nothing of simulation and nothing of
/// SQLite. Frames: O is the object frame (the frame of the object's model, the
/// one `object-info` reports `center_of_mass` in), H the hand base (palm)
/// frame. SI units throughout: metres, radians, seconds.

#include <compare>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace graspx::database {

/// One contact of a grasp, in the object frame O.
struct ContactRecord {
  std::string link;                                ///< hand link that touches the object
  Eigen::Vector3d p_OC = Eigen::Vector3d::Zero();  ///< contact point C in O (m)
  Eigen::Vector3d n_OC =
      Eigen::Vector3d::UnitZ();  ///< unit normal at C in O, pointing into the object
  double mu = 0.0;               ///< Coulomb friction coefficient of the contact
};

/// The identity of a grasp within a build grid: one row of table `grasps` at
/// most per key (the UNIQUE constraint of the schema).
struct GraspKey {
  std::string object;  ///< object name (built-in name or the name given to a mesh file)
  std::string model;   ///< object model, e.g. "full" or "primitive"
  std::string hand;    ///< hand name, e.g. "barrett"
  std::string grasp;   ///< grasp type, e.g. "wrap"
  std::string mode;    ///< "kinematic" or "dynamic"
  int i_theta = 0;     ///< grid index of theta (every index: 0 .. 1023)
  int i_phi = 0;       ///< grid index of phi
  int i_psi = 0;       ///< grid index of psi
  int i_retract = 0;   ///< grid index of the retract distance (0 for power grasps)

  friend auto operator<=>(const GraspKey&, const GraspKey&) = default;
  friend bool operator==(const GraspKey&, const GraspKey&) = default;
};

/// The outcome of one simulated grasp.
struct GraspRecord {
  GraspKey key;
  double theta = 0.0;    ///< approach direction polar angle in O (rad)
  double phi = 0.0;      ///< approach direction azimuth in O (rad)
  double psi = 0.0;      ///< hand roll about the approach direction (rad)
  double retract = 0.0;  ///< precision grasps' retract distance (m); 0 for power grasps
  std::string status;    ///< "force_closure", "no_force_closure", "no_contact", ...
  bool force_closure = false;
  double epsilon_l1 = 0.0;  ///< epsilon quality, L1 grasp wrench space (NaN stored as NULL)
  double volume_l1 = 0.0;   ///< volume quality, L1 grasp wrench space (NaN stored as NULL)
  /// Final hand base pose H in the object frame O.
  Eigen::Isometry3d X_OH = Eigen::Isometry3d::Identity();
  /// Hand pose where the approach starts (standoff), in O.
  Eigen::Isometry3d X_OH_pregrasp = Eigen::Isometry3d::Identity();
  /// Final joint angles (rad, or m for prismatic joints), in the hand's joint order.
  std::vector<std::pair<std::string, double>> joints;
  std::vector<ContactRecord> contacts;  ///< contacts in O
  double sim_seconds = 0.0;             ///< wall-clock compute time of this grasp (s)
  /// Success rate in [0, 1] under pose error, filled later by `robustness`.
  std::optional<double> robustness;
  /// Free-form JSON object text (e.g. dynamic outcome: final grasp force,
  /// object displacement). Empty means none; must otherwise be valid JSON.
  std::string extra_json;
};

/// The retrieval fields of a stored grasp (what a query ranks and tests):
/// no contacts, no extra JSON.
struct GraspSummary {
  GraspKey key;
  double theta = 0.0, phi = 0.0, psi = 0.0;  ///< approach (rad), as in GraspRecord
  double retract = 0.0;                      ///< m
  bool force_closure = false;
  double epsilon_l1 = 0.0;  ///< NaN when NULL
  double volume_l1 = 0.0;   ///< NaN when NULL
  std::optional<double> robustness;
  Eigen::Isometry3d X_OH = Eigen::Isometry3d::Identity();           ///< final hand base pose in O
  Eigen::Isometry3d X_OH_pregrasp = Eigen::Isometry3d::Identity();  ///< approach start in O
  /// Final joint angles (rad, or m for prismatic joints), in the hand's joint order.
  std::vector<std::pair<std::string, double>> joints;
};

/// Metadata of one (object, model, hand, grasp, mode) build: table `builds`.
struct BuildInfo {
  std::string object, model, hand, grasp, mode;
  std::string grid;             ///< e.g. "9x17x9" or "9x17x9x6"
  int cone_edges = 0;           ///< friction-cone linearisation edges
  std::string materials_json;   ///< JSON text (friction coefficients etc.); empty = none
  std::string parameters_json;  ///< JSON text of all build parameters; empty = none
  std::string graspx_version;   ///< version of graspx that ran the build
  double max_radius = 0.0;      ///< object's torque scale (m)
  Eigen::Vector3d center_of_mass = Eigen::Vector3d::Zero();  ///< torque reference in O (m)
  std::string started_at;   ///< ISO-8601 UTC; empty on upsert keeps the stored value
  std::string finished_at;  ///< ISO-8601 UTC; empty while running
  std::string state;        ///< "running", "complete", or "failed" (free text)
  long long expected = 0;   ///< number of grid points of the build (0 = unknown)
};

/// Description of an object (table `objects`), key (name, model).
struct ObjectInfo {
  std::string name;
  std::string model;
  std::string source;            ///< "builtin" or the file it was read from
  std::string content_hash;      ///< hash of the geometry (hex text), to detect changed inputs
  std::string description_json;  ///< free-form JSON text (volume, bbox, ...); empty = none
};

/// Description of a hand (table `hands`), key name.
struct HandInfo {
  std::string name;
  std::string source;        ///< "builtin" or the file it was read from
  std::string content_hash;  ///< hash of the kinematic model (hex text)
  int dofs = 0;
  std::string description_json;  ///< free-form JSON text; empty = none
};

}  // namespace graspx::database
