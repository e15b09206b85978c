// GraspLog CSV output.
#include <cstdio>
#include <ostream>
#include <string>

#include "graspx/core/atomic_file.h"
#include "graspx/core/input_error.h"
#include "graspx/dynamics/grasp_log.h"

namespace graspx::dynamics {
namespace {

void WriteRows(const GraspLog& log, std::ostream& out) {
  out << "t,phase,grasp_force,grasp_force_des,x2,x3,x4";
  for (const auto& n : log.joint_names) out << ",q_" << n;
  for (const auto& n : log.dof_names) out << ",tau_" << n;
  for (const auto& n : log.sensor_names) out << ",force_" << n;
  out << '\n';
  char buf[64];
  auto num = [&](double v) {
    std::snprintf(buf, sizeof buf, ",%.9g", v);
    out << buf;
  };
  for (const auto& r : log.rows) {
    std::snprintf(buf, sizeof buf, "%.6f,%d", r.t, r.phase);
    out << buf;
    num(r.grasp_force);
    num(r.grasp_force_des);
    num(r.x2);
    num(r.x3);
    num(r.x4);
    for (int i = 0; i < r.joints.size(); ++i) num(r.joints(i));
    for (int i = 0; i < r.dof_torques.size(); ++i) num(r.dof_torques(i));
    for (int i = 0; i < r.tactile.size(); ++i) num(r.tactile(i));
    out << '\n';
  }
}

}  // namespace

void GraspLog::WriteCsv(const std::string& path) const {
  try {
    core::WriteFileAtomically(path, [&](std::ostream& out) { WriteRows(*this, out); });
  } catch (const core::InputError& e) {
    throw e.WithContext("--log");
  }
}

}  // namespace graspx::dynamics
