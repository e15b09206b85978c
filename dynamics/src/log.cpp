// GraspLog CSV output.
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>

#include "graspx/dynamics/grasp_log.h"

namespace graspx::dynamics {

void GraspLog::WriteCsv(const std::string& path) const {
  std::ofstream out(path);
  if (!out) throw std::invalid_argument("--log: cannot write file '" + path + "'");
  out << "t,phase,grasp_force,grasp_force_des,x2,x3,x4";
  for (const auto& n : joint_names) out << ",q_" << n;
  for (const auto& n : dof_names) out << ",tau_" << n;
  for (const auto& n : sensor_names) out << ",force_" << n;
  out << '\n';
  char buf[64];
  auto num = [&](double v) {
    std::snprintf(buf, sizeof buf, ",%.9g", v);
    out << buf;
  };
  for (const auto& r : rows) {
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
  out.flush();
  if (!out) throw std::invalid_argument("--log: error writing file '" + path + "'");
}

}  // namespace graspx::dynamics
