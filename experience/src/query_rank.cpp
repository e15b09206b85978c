#include "query_rank.h"

#include <algorithm>
#include <cmath>

namespace graspx::experience::internal {
namespace {

double MetricValue(const database::GraspSummary& r, const std::string& metric) {
  return metric == "volume_l1" ? r.volume_l1 : r.epsilon_l1;
}

/// The stored grasp of candidate `c` for the scene checker; its final joints
/// are decoded here, only for the candidates tested.
planner::StoredGrasp ToStoredGrasp(const Candidate& c, const Search& s) {
  planner::StoredGrasp g;
  g.X_OH = c.record.X_OH;
  g.X_OH_pregrasp = c.record.X_OH_pregrasp;
  g.retract = c.record.retract;
  g.q_preshape = s.q_preshape;
  g.q_final = s.q_preshape;
  for (const auto& [name, value] : c.record.joints) {
    const int j = s.hand->FindJoint(name);
    if (j >= 0 && std::isfinite(value)) g.q_final(j) = value;
  }
  return g;
}

}  // namespace

bool Better(const Candidate& a, const Candidate& b, bool robust) {
  auto cmp = [](double x, double y) -> int {  // 1 when x ranks before y
    const bool nx = !std::isfinite(x), ny = !std::isfinite(y);
    if (nx != ny) return nx ? -1 : 1;
    if (nx) return 0;
    return x > y ? 1 : (x < y ? -1 : 0);
  };
  if (robust) {
    const double ra = a.record.robustness.value_or(std::nan(""));
    const double rb = b.record.robustness.value_or(std::nan(""));
    if (const int c = cmp(ra, rb); c != 0) return c > 0;
  }
  if (const int c = cmp(a.metric, b.metric); c != 0) return c > 0;
  return a.record.key < b.record.key;
}

Ranking RankAndSelect(const database::ExperienceDb& db, const std::vector<Search>& searches,
                      const std::vector<hands::HandModel>& hands,
                      const std::vector<std::unique_ptr<planner::SceneChecker>>& checkers,
                      const RankOptions& options, const Reporter& reporter) {
  Ranking out;
  planner::ApplicableSelector selector(options.top, options.all);
  auto checker_of = [&](const Search& s) {
    for (std::size_t h = 0; h < hands.size(); ++h) {
      if (&hands[h] == s.hand) return checkers[h].get();
    }
    return checkers.front().get();
  };
  auto offer = [&](int i) {
    const Candidate& c = out.candidates[i];
    const planner::StoredGrasp g = ToStoredGrasp(c, searches[c.search]);
    if (static_cast<int>(out.q_final.size()) <= i) out.q_final.resize(i + 1);
    out.q_final[i] = g.q_final;
    selector.Offer(*checker_of(searches[c.search]), g, i);
  };
  int streams = 0;
  for (const Search& s : searches) streams += s.force_closure > 0 ? 1 : 0;
  const bool stream = streams == 1 && !options.robust;
  long long no_robustness = 0;
  for (std::size_t si = 0; si < searches.size(); ++si) {
    const Search& s = searches[si];
    if (s.force_closure == 0) continue;
    database::GraspFilter f;
    f.object = options.object;
    f.model = options.model;
    f.hand = s.hand->name();
    f.grasp = s.grasp->name;
    f.mode = options.mode;
    f.force_closure_only = true;
    f.order_by = options.metric;
    db.ForEachGraspSummary(f, [&](const database::GraspSummary& r) {
      if (!r.robustness) ++no_robustness;
      out.candidates.push_back({static_cast<int>(si), r, MetricValue(r, options.metric)});
      if (!stream) return true;
      offer(static_cast<int>(out.candidates.size()) - 1);
      return !selector.done();
    });
  }
  if (!stream) {
    if (options.robust && no_robustness > 0) {
      reporter.Warn(std::to_string(no_robustness) + " of " + std::to_string(out.candidates.size()) +
                    " candidate grasps have no stored robustness (run graspx robustness); they "
                    "rank last");
    }
    std::stable_sort(
        out.candidates.begin(), out.candidates.end(),
        [&](const Candidate& a, const Candidate& b) { return Better(a, b, options.robust); });
    for (int i = 0; i < static_cast<int>(out.candidates.size()) && !selector.done(); ++i) offer(i);
  }
  out.selection = selector.selection();
  return out;
}

}  // namespace graspx::experience::internal
