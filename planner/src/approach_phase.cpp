// The approach: the preshaped hand translates along +z_P until the first
// contact (sim_phases.h).
#include <algorithm>
#include <cstring>
#include <limits>

#include "graspx/hands/kinematics.h"
#include "sim_phases.h"

namespace graspx::planner::internal {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

void SimState::Update(const SimModel& model) {
  const hands::HandModel& hand = model.hand;
  q = hands::JointPositionsWithBreakaway(hand, dofs, broke);
  const int n_links = hand.num_links();
  const bool all =
      !fk.valid || fk.q.size() != q.size() || static_cast<int>(fk.X_HL.size()) != n_links;
  if (all) {
    fk.X_HL = hands::ForwardKinematics(hand, q);
    fk.X_OL.resize(n_links);
    fk.changed.assign(n_links, 1);
  } else {
    hands::UpdateForwardKinematics(hand, q, fk.q, &fk.X_HL, &fk.changed);
  }
  const bool hand_moved = all || std::memcmp(fk.X_OH.data(), X_OH.data(), sizeof(double) * 16) != 0;
  // X_OL[l] keeps its last value when neither X_OH (which Translate moves
  // with it) nor the link's chain changed since the last Update.
  shape_poses_.resize(n_links);
  for (int l = 0; l < n_links; ++l) {
    if (hand_moved || fk.changed[l]) {
      fk.X_OL[l] = X_OH * fk.X_HL[l];
      shape_poses_[l].valid = false;
    }
  }
  fk.q = q;
  fk.X_OH = X_OH;
  fk.valid = true;
  X_OL = fk.X_OL;
  last_queries.resize(X_OL.size());
}

void SimState::Translate(const Vector3d& p_O) {
  X_OH.translation() += p_O;
  for (auto& X : X_OL) X.translation() += p_O;
  for (auto& p : shape_poses_) p.valid = false;
}

ApproachEnd Approach(const SimModel& m, const Vector3d& dir_O, double max_travel, SimState* s,
                     double* travel) {
  const double tol = m.options.contact_tolerance;
  const int n_links = m.hand.num_links();
  // Links without geometry keep an infinite gap.
  std::vector<LazyGap> gap(n_links, LazyGap{kInf, 0.0, false});
  for (int l = 0; l < n_links; ++l) {
    if (m.links[l].convex.empty()) continue;
    gap[l] = {m.ObjectDistance(l, s->ShapePoses(m, l), &s->queries, &s->last_queries[l]).distance,
              0.0, true};
    if (gap[l].dist <= 0) return ApproachEnd::kInside;
  }
  const double table_rate = m.options.table ? std::max(0.0, -dir_O.z()) : 0.0;
  *travel = 0.0;
  for (int iter = 0; iter < 10000; ++iter) {
    // Lazy certified distances: refresh the link with the smallest lower
    // bound until that link's bound is fresh.
    double d_min = kInf;
    for (;;) {
      int arg = -1;
      double lb_min = kInf;
      for (int l = 0; l < n_links; ++l) {
        if (gap[l].bound() < lb_min) {
          lb_min = gap[l].bound();
          arg = l;
        }
      }
      if (arg < 0 || gap[arg].fresh) {
        d_min = lb_min;
        break;
      }
      // Every point of the hand moved by exactly gap[arg].moved since.
      gap[arg] = {m.ObjectDistance(arg, s->ShapePoses(m, arg), &s->queries, &s->last_queries[arg],
                                   gap[arg].moved)
                      .distance,
                  0.0, true};
    }
    if (d_min < tol) return ApproachEnd::kTouched;
    double step = d_min - 0.5 * tol;
    if (table_rate > 0) {
      double z = kInf;
      for (int l = 0; l < n_links; ++l) z = std::min(z, m.LowestZ(l, s->ShapePoses(m, l)));
      if (z < tol) return ApproachEnd::kTable;
      step = std::min(step, (z - 0.5 * tol) / table_rate);
    }
    if (*travel + step > max_travel) return ApproachEnd::kPassed;
    *travel += step;
    s->Translate(step * dir_O);
    for (auto& g : gap) {
      g.moved += step;
      g.fresh = false;
    }
  }
  return ApproachEnd::kPassed;
}

bool TouchesTable(const SimModel& m, const SimState& s) {
  if (!m.options.table) return false;
  for (int l = 0; l < m.hand.num_links(); ++l) {
    if (!m.links[l].convex.empty() && m.LowestZ(l, s.X_OL[l]) < m.options.contact_tolerance)
      return true;
  }
  return false;
}

}  // namespace graspx::planner::internal
