#pragma once
// Ranking and testing a query's candidates: read the force-closure rows of
// every search, rank them best first, and offer them in that order to the
// scene checkers until enough are applicable.
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "graspx/database/experience_db.h"
#include "graspx/experience/reporter.h"
#include "graspx/planner/scene.h"
#include "query_search.h"

namespace graspx::experience::internal {

/// A read candidate with what the output needs.
struct Candidate {
  int search = -1;
  database::GraspSummary record;
  double metric = 0.0;  ///< NaN (NULL) ranks last
};

/// Best first: larger robustness (with `robust`), then larger metric, NaN or
/// absent last; ties by hand, grasp and grid key.
bool Better(const Candidate& a, const Candidate& b, bool robust);

/// How the candidates are read and tested.
struct RankOptions {
  std::string object, model, mode;  ///< the target's rows
  std::string metric;               ///< "epsilon_l1" or "volume_l1"
  bool robust = false;              ///< rank by stored robustness first
  int top = 5;
  bool all = false;
};

struct Ranking {
  std::vector<Candidate> candidates;     ///< in the order tested
  std::vector<Eigen::VectorXd> q_final;  ///< joints of each tested candidate
  planner::Selection selection;          ///< indices into candidates
};

/// Reads, ranks and tests the candidates of `searches`; checker h belongs to
/// hands[h]. With one search ranked by its metric the database's order is
/// the ranking: rows are tested as they are read and reading stops once
/// `top` applicable ones are found.
Ranking RankAndSelect(const database::ExperienceDb& db, const std::vector<Search>& searches,
                      const std::vector<hands::HandModel>& hands,
                      const std::vector<std::unique_ptr<planner::SceneChecker>>& checkers,
                      const RankOptions& options, const Reporter& reporter);

}  // namespace graspx::experience::internal
