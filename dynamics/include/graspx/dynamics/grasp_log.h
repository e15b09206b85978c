#pragma once
/// @file
/// The log of a dynamic grasp execution: per control step the data of the
/// seed's Fig. 12 (joint angles, tactile forces, controller outputs, x2-x4,
/// grasp force). SI units: s, rad, N, N m.
#include <string>
#include <vector>

#include <Eigen/Core>

namespace graspx::dynamics {

/// One row of the log, one per control step.
struct GraspLogRow {
  double t = 0.0;                       ///< s since the start of the execution
  int phase = 0;                        ///< 0 approach (and retract), 1 closing and settle, 2 lift
  double grasp_force = 0.0;             ///< f2_act, the controlled total grasp force (N)
  double grasp_force_des = 0.0;         ///< f2_des (N)
  double x2 = 0.0, x3 = 0.0, x4 = 0.0;  ///< controller variables x = T q (rad)
  Eigen::VectorXd joints;               ///< joint angles (rad)
  Eigen::VectorXd dof_torques;          ///< controller outputs per DOF, without gravity (N m)
  Eigen::VectorXd tactile;              ///< filtered normal force per controller sensor (N)
};

/// A log of an execution.
struct GraspLog {
  std::vector<std::string> joint_names;
  std::vector<std::string> dof_names;
  std::vector<std::string> sensor_names;
  std::vector<GraspLogRow> rows;
  /// Writes a CSV file: t, phase, grasp_force, grasp_force_des, x2, x3, x4,
  /// one column per joint (q_<joint>), per DOF torque (tau_<dof>) and per
  /// tactile sensor (force_<sensor>).
  /// Written atomically (core::WriteFileAtomically: complete or not there).
  /// @throws core::InputError "--log: <path>: ..." when it cannot be written.
  void WriteCsv(const std::string& path) const;
};

}  // namespace graspx::dynamics
