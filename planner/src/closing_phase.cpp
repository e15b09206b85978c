// The closing: every closing DOF moves towards its upper limit in common
// (fictitious) time until the links it moves are stopped by contact with any
// body or by joint limits (sim_phases.h, docs/planner.md).
#include <algorithm>
#include <cmath>
#include <limits>

#include "sim_phases.h"

namespace graspx::planner::internal {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// The first least of n times (a tournament tree, leaves in order): the
/// same time and position as a scan `if (t[i] < least)` in order, for times
/// that are not NaN (TimeStep's are quotients of a non-negative max and a
/// positive rate). Update is O(log n).
struct LeastTime {
  std::vector<double> time;  // per node; node 1 is the root, leaves from `leaves`
  std::vector<int> index;    // per node: the position of its least time (-1: padding)
  int leaves = 0;

  void Build(const std::vector<std::size_t>& items, const std::vector<double>& t) {
    const int n = static_cast<int>(items.size());
    leaves = 1;
    while (leaves < n) leaves *= 2;
    time.assign(2 * leaves, kInf);
    index.assign(2 * leaves, -1);
    for (int i = 0; i < n; ++i) {
      time[leaves + i] = t[items[i]];
      index[leaves + i] = i;
    }
    for (int k = leaves - 1; k >= 1; --k) Pull(k);
  }
  void Update(int position, double t) {
    int k = leaves + position;
    time[k] = t;
    for (k /= 2; k >= 1; k /= 2) Pull(k);
  }

 private:
  /// The left child (earlier positions) wins ties; padding is +inf at the end.
  void Pull(int k) {
    const int c = time[2 * k + 1] < time[2 * k] ? 2 * k + 1 : 2 * k;
    time[k] = time[c];
    index[k] = index[c];
  }
};

/// The scratch state of the closing loop.
class Closing {
 public:
  Closing(const SimModel& m, const hands::GraspType& grasp, SimState* s)
      : m_(m), hand_(m.hand), grasp_(grasp), s_(*s), tol_(m.options.contact_tolerance) {
    const int n_dofs = hand_.num_dofs();
    active_.assign(n_dofs, false);
    for (int k = 0; k < n_dofs; ++k)
      active_[k] = grasp.closing_speed(k) > 0 && s_.dofs(k) < hand_.dof(k).upper;
    blocked_.assign(hand_.num_links(), false);
    moving_.assign(hand_.num_links(), false);
    has_geometry_.assign(hand_.num_links(), false);
    for (int l = 0; l < hand_.num_links(); ++l) has_geometry_[l] = !m.links[l].convex.empty();
    joint_rate_.assign(hand_.num_joints(), 0.0);
    link_rate_.assign(hand_.num_links(), 0.0);
    object_gap_.assign(hand_.num_links(), LazyGap{});
    pair_gap_.assign(m.self_pairs.size(), LazyGap{});
    lowest_z_.assign(hand_.num_links(), 0.0);
    lowest_z_pose_.assign(hand_.num_links(), -1);
    link_time_.assign(hand_.num_links(), 0.0);
    pair_time_.assign(m.self_pairs.size(), 0.0);
  }

  void Run() {
    for (int iter = 0; iter < 20000; ++iter) {
      s_.Update(m_);
      pose_ = iter;
      StopAtJointLimits();
      UpdateRates();
      if (!AnyActive()) break;
      BlockTouchingLinks();
      UpdateRates();
      if (!AnyActive()) break;
      Advance(TimeStep());
    }
    s_.Update(m_);
  }

 private:
  bool AnyActive() const {
    return std::any_of(active_.begin(), active_.end(), [](char a) { return a != 0; });
  }

  bool Held(int k, std::size_t c) const {
    const auto& dof = hand_.dof(k);
    return dof.breakaway && c == 0 && std::isfinite(s_.broke(k));
  }

  /// Rigid couplings stop when one of their joints reaches its limit; a
  /// breakaway proximal joint at its stop is held instead.
  void StopAtJointLimits() {
    for (int k = 0; k < hand_.num_dofs(); ++k) {
      if (!active_[k]) continue;
      const auto& dof = hand_.dof(k);
      if (s_.dofs(k) >= dof.upper - 1e-12) {
        active_[k] = false;
        continue;
      }
      for (std::size_t c = 0; c < dof.joints.size(); ++c) {
        const int j = dof.joints[c].joint;
        if (Held(k, c)) continue;
        if (dof.joints[c].ratio > 0 && s_.q(j) >= hand_.joint(j).upper - 1e-12) {
          if (dof.breakaway && c == 0) {
            s_.broke(k) = s_.dofs(k);
          } else {
            active_[k] = false;
          }
        }
      }
    }
  }

  void UpdateRates() {
    for (int j = 0; j < hand_.num_joints(); ++j) {
      const int k = hand_.dof_of_joint(j);
      const int c = hand_.coupling_of_joint(j);
      const auto& coupling = hand_.dof(k).joints[c];
      double rate = 0.0;
      if (active_[k] && !Held(k, c)) rate = std::abs(coupling.ratio) * grasp_.closing_speed(k);
      // A joint already at its upper limit no longer moves this way.
      if (rate > 0 && coupling.ratio > 0 && s_.q(j) >= hand_.joint(j).upper - 1e-12) rate = 0.0;
      joint_rate_[j] = rate;
    }
    for (int l = 0; l < hand_.num_links(); ++l) {
      double r = 0.0;
      for (int j : m_.link_ancestors[l]) r += joint_rate_[j] * m_.rho[j][l];
      link_rate_[l] = r;
      moving_[l] = r > 0 && !blocked_[l] && has_geometry_[l];
    }
  }

  /// LowestZ of link l at the current poses, computed once per pose.
  double LowestZ(int l) {
    if (lowest_z_pose_[l] != pose_) {
      lowest_z_[l] = m_.LowestZ(l, s_.ShapePoses(m_, l));
      lowest_z_pose_[l] = pose_;
    }
    return lowest_z_[l];
  }

  /// The link moves (a positive rate), is not blocked and has shapes.
  bool Moving(int l) const { return moving_[l] != 0; }

  /// Stops what a blocked link stops: every DOF moving it, except that a
  /// breakaway DOF whose proximal link (and not a distal one) is blocked
  /// only holds its proximal joint.
  void Block(int l) {
    if (blocked_[l]) return;
    blocked_[l] = true;
    moving_[l] = 0;
    for (int j : m_.link_ancestors[l]) {
      const int k = hand_.dof_of_joint(j);
      if (!active_[k]) continue;
      const auto& dof = hand_.dof(k);
      if (dof.breakaway && dof.joints.size() > 1) {
        bool distal_moves_link = false;
        for (std::size_t c = 1; c < dof.joints.size(); ++c) {
          if (m_.downstream[dof.joints[c].joint][l]) distal_moves_link = true;
        }
        if (!distal_moves_link) {
          if (!std::isfinite(s_.broke(k))) s_.broke(k) = s_.dofs(k);
          continue;
        }
      }
      active_[k] = false;
    }
  }

  void RefreshObject(int l) {
    // object_gap_[l].moved bounds the motion of the link's points since its
    // last refresh (infinite before the first one of the closing).
    object_gap_[l] = {m_.ObjectDistance(l, s_.ShapePoses(m_, l), &s_.queries, &s_.last_queries[l],
                                        object_gap_[l].moved)
                          .distance,
                      0.0, true};
  }
  void RefreshPair(std::size_t p) {
    const LinkPair& pair = m_.self_pairs[p];
    pair_gap_[p] = {
        m_.PairDistance(pair, s_.ShapePoses(m_, pair.a), s_.ShapePoses(m_, pair.b), &s_.queries),
        0.0, true};
  }
  double PairRate(std::size_t p) const {
    const LinkPair& pair = m_.self_pairs[p];
    return link_rate_[pair.a] + link_rate_[pair.b];
  }

  /// A moving link within the tolerance of the object, the table or a link
  /// it may collide with is blocked (both links of a touching pair).
  void BlockTouchingLinks() {
    for (int l = 0; l < hand_.num_links(); ++l) {
      if (!Moving(l)) continue;
      LazyGap& g = object_gap_[l];
      if (!g.fresh && g.bound() < tol_) RefreshObject(l);
      if ((g.fresh && g.dist < tol_) || (m_.options.table && LowestZ(l) < tol_)) {
        Block(l);
      }
    }
    for (std::size_t p = 0; p < pair_gap_.size(); ++p) {
      const LinkPair& pair = m_.self_pairs[p];
      if (!Moving(pair.a) && !Moving(pair.b)) continue;
      LazyGap& g = pair_gap_[p];
      if (!g.fresh && g.bound() < tol_) RefreshPair(p);
      if (g.fresh && g.dist < tol_) {
        Block(pair.a);
        Block(pair.b);
      }
    }
  }

  /// The time after which moving link l could have come within half the
  /// tolerance of the object or the table.
  double LinkTime(int l) {
    double gap = object_gap_[l].bound();
    if (m_.options.table) gap = std::min(gap, LowestZ(l));
    return std::max(0.0, gap - 0.5 * tol_) / link_rate_[l];
  }
  /// The same for the links of self-collision pair p.
  double PairTime(std::size_t p) const {
    return std::max(0.0, pair_gap_[p].bound() - 0.5 * tol_) / PairRate(p);
  }

  /// The largest common time step after which no moving link can have come
  /// closer than half the tolerance to anything, refreshing the most
  /// constraining gap until it is certified fresh. The constraints' times
  /// are computed once; a refresh changes only its own.
  double TimeStep() {
    double dt = kInf;
    for (int k = 0; k < hand_.num_dofs(); ++k) {
      if (active_[k])
        dt = std::min(dt, (hand_.dof(k).upper - s_.dofs(k)) / grasp_.closing_speed(k));
    }
    for (int j = 0; j < hand_.num_joints(); ++j) {
      const int k = hand_.dof_of_joint(j);
      const double ratio = hand_.dof(k).joints[hand_.coupling_of_joint(j)].ratio;
      if (joint_rate_[j] > 0 && ratio > 0) {
        dt = std::min(dt, std::max(0.0, hand_.joint(j).upper - s_.q(j)) / joint_rate_[j] + 1e-12);
      }
    }
    // `cap` bounds every link time below for the whole step: a fresh link's
    // time is final, a stale one stays at most its table time (LinkTime is
    // monotone in its gap). The least link time never exceeds it, so a pair
    // whose time is at least `cap` is never refreshed nor returned, and the
    // tournament leaves it out (the same first least pair: ties keep their
    // order).
    double cap = dt;
    moving_links_.clear();
    for (int l = 0; l < hand_.num_links(); ++l) {
      if (!Moving(l)) continue;
      moving_links_.push_back(l);
      link_time_[l] = LinkTime(l);
      if (object_gap_[l].fresh) {
        cap = std::min(cap, link_time_[l]);
      } else if (m_.options.table) {
        cap = std::min(cap, std::max(0.0, LowestZ(l) - 0.5 * tol_) / link_rate_[l]);
      }
    }
    moving_pairs_.clear();
    for (std::size_t p = 0; p < pair_gap_.size(); ++p) {
      const LinkPair& pair = m_.self_pairs[p];
      if (!Moving(pair.a) && !Moving(pair.b)) continue;
      pair_time_[p] = PairTime(p);
      if (pair_time_[p] < cap) moving_pairs_.push_back(p);
    }
    // The most constraining link and pair below dt (the first of equal
    // times); a refresh changes one time, so only its own kind is scanned
    // again. The pairs' least time below the links' least is the least time
    // of the pairs' own scan from dt (the same first pair, the same value).
    double link_min = 0.0, pair_min = 0.0;
    int link_arg = -1, pair_arg = -1;
    int pair_position = -1;  // pair_arg's position in moving_pairs_
    auto scan_links = [&] {
      link_min = dt;
      link_arg = -1;
      for (int l : moving_links_) {
        if (link_time_[l] < link_min) {
          link_min = link_time_[l];
          link_arg = l;
        }
      }
    };
    // The pairs' least time comes from a tournament over moving_pairs_ (in
    // order), updated along one path per refresh.
    auto scan_pairs = [&] {
      const int i = pair_tree_.index[1];
      pair_min = dt;
      pair_arg = -1;
      if (i >= 0 && pair_tree_.time[1] < dt) {
        pair_min = pair_tree_.time[1];
        pair_arg = static_cast<int>(moving_pairs_[i]);
        pair_position = i;
      }
    };
    pair_tree_.Build(moving_pairs_, pair_time_);
    scan_links();
    scan_pairs();
    for (;;) {
      const bool pair_first = pair_arg >= 0 && pair_min < link_min;
      if (!pair_first && link_arg >= 0 && !object_gap_[link_arg].fresh) {
        RefreshObject(link_arg);
        link_time_[link_arg] = LinkTime(link_arg);
        scan_links();
      } else if (pair_first && !pair_gap_[pair_arg].fresh) {
        RefreshPair(pair_arg);
        pair_time_[pair_arg] = PairTime(pair_arg);
        pair_tree_.Update(pair_position, pair_time_[pair_arg]);
        scan_pairs();
      } else {
        return pair_first ? pair_min : link_min;
      }
    }
  }

  void Advance(double dt) {
    for (int k = 0; k < hand_.num_dofs(); ++k) {
      if (active_[k])
        s_.dofs(k) = std::min(hand_.dof(k).upper, s_.dofs(k) + grasp_.closing_speed(k) * dt);
    }
    for (int l = 0; l < hand_.num_links(); ++l) {
      if (link_rate_[l] > 0) {
        object_gap_[l].moved += link_rate_[l] * dt;
        object_gap_[l].fresh = false;
      }
    }
    for (std::size_t p = 0; p < pair_gap_.size(); ++p) {
      const double rate = PairRate(p);
      if (rate > 0) {
        pair_gap_[p].moved += rate * dt;
        pair_gap_[p].fresh = false;
      }
    }
  }

  const SimModel& m_;
  const hands::HandModel& hand_;
  const hands::GraspType& grasp_;
  SimState& s_;
  const double tol_;
  // Flags as char, not std::vector<bool>: Moving() runs for every link and
  // pair several times per iteration.
  std::vector<char> active_;  // per DOF
  std::vector<char> blocked_;
  std::vector<char> has_geometry_;  // per link: it has collision shapes
  std::vector<char> moving_;        // per link: Moving(), kept by UpdateRates and Block
  std::vector<double> joint_rate_, link_rate_;
  std::vector<LazyGap> object_gap_;
  std::vector<LazyGap> pair_gap_;
  int pose_ = -1;                   // the closing iteration whose poses s_.X_OL holds
  std::vector<double> lowest_z_;    // per link: LowestZ at lowest_z_pose_
  std::vector<int> lowest_z_pose_;  // per link
  std::vector<double> link_time_;   // per moving link: LinkTime
  std::vector<double> pair_time_;   // per moving pair: PairTime
  std::vector<int> moving_links_;   // TimeStep's constraints
  std::vector<std::size_t> moving_pairs_;
  LeastTime pair_tree_;  // over pair_time_ of moving_pairs_
};

}  // namespace

void Close(const SimModel& model, const hands::GraspType& grasp, SimState* state) {
  Closing(model, grasp, state).Run();
}

}  // namespace graspx::planner::internal
