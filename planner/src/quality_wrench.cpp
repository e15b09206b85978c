// Grasp wrench construction (quality.md) and metric dispatch.
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

#include "graspx/planner/quality.h"

namespace graspx::planner {
namespace {

bool Finite3(const Eigen::Vector3d& v) { return v.allFinite(); }

std::string Field(size_t i, const char* name) {
  return "contacts[" + std::to_string(i) + "]." + name;
}

constexpr double kMaxLeverArm = 1e4;  // m, contact to torque center

}  // namespace

std::vector<Vector6d> ContactWrenches(const std::vector<Contact>& contacts,
                                      const WrenchSpaceParams& params) {
  const int m = params.cone_edges;
  if (m < 3) {
    throw std::invalid_argument("cone_edges: must be at least 3, got " + std::to_string(m));
  }
  if (!Finite3(params.p_OCenter)) throw std::invalid_argument("center: not finite");
  if (!std::isfinite(params.torque_scale) || !(params.torque_scale > 0.0)) {
    throw std::invalid_argument("torque_scale: must be finite and > 0");
  }
  const double inv_R = 1.0 / params.torque_scale;
  std::vector<Vector6d> wrenches;
  wrenches.reserve(contacts.size() * static_cast<size_t>(m));
  for (size_t i = 0; i < contacts.size(); ++i) {
    const Contact& c = contacts[i];
    if (!Finite3(c.p_OC)) throw std::invalid_argument(Field(i, "position") + ": not finite");
    if (!Finite3(c.n_OC)) throw std::invalid_argument(Field(i, "normal") + ": not finite");
    // stableNorm: a finite normal such as (-1e308, 1e308, 0) has a finite
    // length, which norm() overflows to inf (and then divides to zero).
    const double nn = c.n_OC.stableNorm();
    if (!(nn > 0.0)) throw std::invalid_argument(Field(i, "normal") + ": zero vector");
    if (!std::isfinite(c.mu) || c.mu < 0.0) {
      throw std::invalid_argument(Field(i, "mu") + ": must be finite and >= 0, got " +
                                  std::to_string(c.mu));
    }
    const Eigen::Vector3d n = c.n_OC / nn;
    // Tangent basis: the axis with the smallest |n.e|, first on ties.
    int axis = 0;
    for (int a = 1; a < 3; ++a) {
      if (std::abs(n[a]) < std::abs(n[axis])) axis = a;
    }
    const Eigen::Vector3d e = Eigen::Vector3d::Unit(axis);
    const Eigen::Vector3d t1 = (e - e.dot(n) * n).normalized();
    const Eigen::Vector3d t2 = n.cross(t1);
    const Eigen::Vector3d r = c.p_OC - params.p_OCenter;
    // Objects are at most 1 km across (objects::Object); a lever arm beyond
    // 10 km is a unit or input error, and near 1e154 m its torques overflow.
    if (!(r.norm() <= kMaxLeverArm)) {
      throw std::invalid_argument(Field(i, "position") + ": " + std::to_string(r.norm()) +
                                  " m from the center; at most 10 km");
    }
    for (int k = 0; k < m; ++k) {
      const double angle = 2.0 * M_PI * k / m;
      const Eigen::Vector3d f = n + c.mu * (std::cos(angle) * t1 + std::sin(angle) * t2);
      Vector6d w;
      w.head<3>() = f;
      w.tail<3>() = r.cross(f) * inv_R;
      wrenches.push_back(w);
    }
  }
  return wrenches;
}

QualityResult EvaluateQuality(const std::vector<Vector6d>& wrenches, Metrics metrics,
                              Method method) {
  for (size_t i = 0; i < wrenches.size(); ++i) {
    if (!wrenches[i].allFinite()) {
      throw std::invalid_argument("wrenches[" + std::to_string(i) + "]: not finite");
    }
  }
  const bool want_eps = (static_cast<int>(metrics) & 1) != 0;
  const bool want_vol = (static_cast<int>(metrics) & 2) != 0;
  QualityResult r;
  r.has_epsilon = want_eps;
  r.has_volume = want_vol;
  r.method = method;
  if (method == Method::kQhull) {
    // The reference: one full hull answers everything.
    const QhullResult q = QhullMetrics(wrenches, want_vol);
    r.force_closure = q.force_closure;
    r.epsilon_l1 = want_eps ? q.epsilon_l1 : 0.0;
    r.volume_l1 = want_vol ? q.volume_l1 : 0.0;
    r.facets = q.facets;
    return r;
  }
  // Closure is always reported, so the expanding polytope runs even for the
  // volume alone (a small fraction of the volume's cost).
  const EpsilonFastResult f = EpsilonL1Fast(wrenches);
  r.force_closure = f.force_closure;
  r.epsilon_l1 = want_eps ? f.epsilon_l1 : 0.0;
  r.iterations = f.iterations;
  r.facets = f.facets_created;
  r.fallback = f.fallback;
  if (f.fallback) r.method = Method::kQhull;
  if (want_vol) {
    const VolumeFastResult v = VolumeL1Fast(wrenches);
    r.volume_l1 = v.volume_l1;
    r.fallback = r.fallback || v.fallback;
  }
  return r;
}

QualityResult EvaluateGrasp(const std::vector<Contact>& contacts, const WrenchSpaceParams& params,
                            Metrics metrics, Method method) {
  return EvaluateQuality(ContactWrenches(contacts, params), metrics, method);
}

}  // namespace graspx::planner
