// The judgement's contacts by GraspIt!'s contact model (see judgement.h and
// docs/dynamics.md, "Judgement").
#include "graspx/dynamics/judgement.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace graspx::dynamics {

using Eigen::Isometry3d;
using Eigen::Vector3d;

namespace {

Isometry3d Shifted(const Isometry3d& X, const Vector3d& u, double s) {
  Isometry3d Y = X;
  Y.translation() += s * u;
  return Y;
}

}  // namespace

double SeparatingShift(const planner::GraspSimulator& sim, int link, const Isometry3d& X_OL,
                       const Vector3d& u_O, double initial_guess, double max_shift,
                       double resolution) {
  if (sim.LinkObjectDistance(link, X_OL) >= 0) return 0.0;
  const double start = std::max(initial_guess, resolution);
  double lo = 0.0, hi = std::min(start, max_shift);
  // Grow the bracket until the shifted link is clear of the object.
  while (sim.LinkObjectDistance(link, Shifted(X_OL, u_O, hi)) < 0) {
    if (hi >= max_shift) return -1.0;
    lo = hi;
    hi = std::min(2 * hi, max_shift);
  }
  while (hi - lo > resolution) {
    const double mid = 0.5 * (lo + hi);
    (sim.LinkObjectDistance(link, Shifted(X_OL, u_O, mid)) < 0 ? lo : hi) = mid;
  }
  return hi;
}

std::vector<planner::GraspContact> RegionContacts(const planner::GraspSimulator& sim,
                                                  const std::vector<Isometry3d>& X_OL,
                                                  const std::vector<LinkInContact>& links,
                                                  double tolerance, std::vector<int>* unseparated) {
  if (!(tolerance > 0) || !std::isfinite(tolerance))
    throw std::invalid_argument("RegionContacts: tolerance must be finite and > 0");
  std::vector<planner::GraspContact> out;
  for (const LinkInContact& c : links) {
    if (c.link < 0 || c.link >= sim.hand().num_links())
      throw std::invalid_argument("RegionContacts: no link " + std::to_string(c.link));
    if (!c.n_O.allFinite() || std::abs(c.n_O.norm() - 1.0) > 1e-6)
      throw std::invalid_argument("RegionContacts: the normal of link " +
                                  sim.hand().link(c.link).name + " is not a unit vector");
    if (!(c.penetration >= 0) || !std::isfinite(c.penetration))
      throw std::invalid_argument("RegionContacts: negative or non-finite penetration");
    const Isometry3d& X = X_OL.at(c.link);
    const Vector3d u_O = -c.n_O;  // out of the object
    const double s = SeparatingShift(sim, c.link, X, u_O, c.penetration);
    if (s < 0) {
      if (unseparated) unseparated->push_back(c.link);
      continue;
    }
    for (planner::GraspContact& gc : sim.LinkContacts(c.link, Shifted(X, u_O, s), s + tolerance)) {
      gc.gap = std::max(0.0, gc.gap - s);
      out.push_back(gc);
    }
  }
  return out;
}

}  // namespace graspx::dynamics
