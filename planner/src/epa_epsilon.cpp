// Exact epsilon-L1 by an expanding inner polytope (EPA), following
// shared/reference/epsilon-fast.md; see docs/quality.md.
//
// P grows from a 7-simplex of input wrenches that holds the origin (found by a
// phase-1 LP on a dense tableau) by inserting, at each step, the support point
// along the normal of P's facet nearest the origin. P always lies inside the
// GWS, so at the stop  L <= epsilon <= U  with L the popped facet's smallest
// vertex distance along its normal and U the smallest support value queried.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <queue>
#include <stdexcept>
#include <string>
#include <vector>

#include "graspx/planner/quality.h"
#include "linear6.h"
#include "sub_ridge_table.h"

namespace graspx::planner {
namespace {

using internal::SubRidgeTable;

constexpr double kVisibleTol = 1e-13;  // x scale
constexpr double kStopRel = 1e-12;
constexpr double kStopAbs = 1e-15;  // x scale
constexpr double kFlatTol = 1e-12;  // x scale
constexpr double kLpTol = 1e-10;
constexpr double kAuditTol = 1e-9;  // x scale
constexpr double kClosureTol = 1e-12;
constexpr int kMaxIds = 65535;  // packed 16-bit vertex ids
constexpr size_t kMaxFacets = 4'000'000;

using internal::Dot6;

// ---------------------------------------------------------------- LP phase 1
// Finds lambda >= 0, sum lambda = 1, sum lambda w = 0 on a dense 7-row tableau
// (Dantzig's rule, then Bland's after 50 pivots). Returns false when
// infeasible; otherwise `basis` gets the basic wrench columns (at most 7,
// affinely independent).
bool PhaseOne(const std::vector<double>& W, int n, double inv_scale, std::vector<int>* basis) {
  const int rows = 7;
  const int cols = n + rows;   // lambdas, then artificials
  const int width = cols + 1;  // + rhs
  std::vector<double> T(static_cast<size_t>(rows + 1) * width, 0.0);
  auto at = [&](int r, int c) -> double& { return T[static_cast<size_t>(r) * width + c]; };
  for (int i = 0; i < n; ++i) {
    for (int r = 0; r < 6; ++r) at(r, i) = W[i * 6 + r] * inv_scale;
    at(6, i) = 1.0;
  }
  for (int r = 0; r < rows; ++r) at(r, n + r) = 1.0;
  at(6, cols) = 1.0;
  // Objective row (reduced costs of minimising the sum of artificials).
  for (int c = 0; c <= cols; ++c) {
    if (c >= n && c < cols) continue;
    double s = 0.0;
    for (int r = 0; r < rows; ++r) s += at(r, c);
    at(rows, c) = -s;
  }
  std::vector<int> basic(rows);
  for (int r = 0; r < rows; ++r) basic[r] = n + r;
  const double piv_tol = 1e-12;
  for (int iter = 0; iter < 50 * (n + rows) + 100; ++iter) {
    int enter = -1;
    if (iter < 50) {
      double best = -piv_tol;
      for (int c = 0; c < n; ++c) {
        if (at(rows, c) < best) {
          best = at(rows, c);
          enter = c;
        }
      }
    } else {
      for (int c = 0; c < n; ++c) {
        if (at(rows, c) < -piv_tol) {
          enter = c;
          break;
        }
      }
    }
    if (enter < 0) break;
    int leave = -1;
    double best_ratio = std::numeric_limits<double>::infinity();
    for (int r = 0; r < rows; ++r) {
      const double a = at(r, enter);
      if (a > piv_tol) {
        const double ratio = at(r, cols) / a;
        if (ratio < best_ratio - 1e-15 ||
            (ratio <= best_ratio + 1e-15 && leave >= 0 && basic[r] < basic[leave])) {
          best_ratio = ratio;
          leave = r;
        }
      }
    }
    if (leave < 0) break;  // unbounded cannot happen (objective >= 0); be safe
    const double inv = 1.0 / at(leave, enter);
    for (int c = 0; c <= cols; ++c) at(leave, c) *= inv;
    for (int r = 0; r <= rows; ++r) {
      if (r == leave) continue;
      const double f = at(r, enter);
      if (f == 0.0) continue;
      for (int c = 0; c <= cols; ++c) at(r, c) -= f * at(leave, c);
    }
    basic[leave] = enter;
  }
  double infeas = 0.0;
  for (int r = 0; r < rows; ++r) {
    if (basic[r] >= n) infeas += std::max(0.0, at(r, cols));
  }
  if (infeas > kLpTol) return false;
  basis->clear();
  for (int r = 0; r < rows; ++r) {
    if (basic[r] < n) basis->push_back(basic[r]);
  }
  std::sort(basis->begin(), basis->end());
  return true;
}

// ------------------------------------------------------------------- EPA
struct Facet {
  double u[6];  // outward unit normal
  double d;     // plane: u.x = d (signed distance of the plane from the origin)
  int v[6];     // vertex ids (wrench indices)
  int nb[6];    // nb[i]: facet across the ridge without v[i]
  uint32_t gen;
  bool alive;
  bool exact;
};

struct HeapEntry {
  double d;
  int id;
  uint32_t gen;
  bool operator>(const HeapEntry& o) const { return d > o.d || (d == o.d && id > o.id); }
};

struct Horizon {
  int g;       // visible facet
  int i;       // index in g of the vertex not in the ridge
  int h;       // non-visible neighbour
  int slot_h;  // index in h of the neighbour pointer to g
  double e_g, e_h;
};

struct SubRidge {
  uint64_t key;
  int facet;
  int j;
  bool operator<(const SubRidge& o) const {
    return key < o.key || (key == o.key && facet < o.facet);
  }
};

enum class Outcome { kDone, kNotClosed, kAuditFail };

class Epa {
 public:
  Epa(const std::vector<double>& W, int n, double scale)
      : W_(W), n_(n), scale_(scale), in_p_(n, 0) {
    facets_.reserve(1024);
    vis_stamp_.reserve(1024);
    nvis_stamp_.reserve(1024);
    excess_.reserve(1024);
    ridges_.reserve(512);
  }

  // Solves (V - c).a = 1 for the facet's vertices; false if singular or
  // inaccurate.
  bool ExactPlane(Facet* f) const {
    double M[6][7];
    for (int r = 0; r < 6; ++r) {
      const double* v = &W_[f->v[r] * 6];
      for (int c = 0; c < 6; ++c) M[r][c] = v[c] - c_[c];
      M[r][6] = 1.0;
    }
    double a[6];
    if (!internal::SolveLinear6(M, 1e-300, a)) return false;
    const double na = std::sqrt(Dot6(a, a));
    if (!std::isfinite(na) || !(na > 0.0)) return false;
    double u[6];
    for (int c = 0; c < 6; ++c) u[c] = a[c] / na;
    const double d = 1.0 / na + Dot6(u, c_);
    // Accuracy check: every vertex on the plane.
    for (int r = 0; r < 6; ++r) {
      if (!(std::abs(Dot6(u, &W_[f->v[r] * 6]) - d) <= 1e-11 * scale_)) return false;
    }
    std::copy(u, u + 6, f->u);
    f->d = d;
    return true;
  }

  int NewFacet() {
    int id;
    if (!free_.empty()) {
      id = free_.back();
      free_.pop_back();
      facets_[id].gen++;
    } else {
      id = static_cast<int>(facets_.size());
      facets_.push_back(Facet{});
      facets_.back().gen = 0;
      vis_stamp_.push_back(0);
      nvis_stamp_.push_back(0);
      excess_.push_back(0.0);
    }
    facets_[id].alive = true;
    facets_[id].exact = false;
    ++created_;
    return id;
  }

  void Push(int id) { heap_.push(HeapEntry{facets_[id].d, id, facets_[id].gen}); }

  // Builds P0 from 7 affinely independent vertices.
  bool Init(const int (&simplex)[7]) {
    for (int c = 0; c < 6; ++c) {
      double s = 0.0;
      for (int k = 0; k < 7; ++k) s += W_[simplex[k] * 6 + c];
      c_[c] = s / 7.0;
    }
    for (int j = 0; j < 7; ++j) NewFacet();
    for (int j = 0; j < 7; ++j) {
      Facet& f = facets_[j];
      int t = 0;
      for (int k = 0; k < 7; ++k) {
        if (k == j) continue;
        f.v[t] = simplex[k];
        f.nb[t] = k;  // across the ridge without vertex k: facet k
        ++t;
      }
      if (!ExactPlane(&f)) return false;
      f.exact = true;
      Push(j);
    }
    for (int k = 0; k < 7; ++k) in_p_[simplex[k]] = 1;
    return true;
  }

  Outcome Run() {
    while (true) {
      if (heap_.empty()) return Outcome::kAuditFail;
      const HeapEntry e = heap_.top();
      heap_.pop();
      Facet& f = facets_[e.id];
      if (!f.alive || f.gen != e.gen) continue;
      if (!f.exact) {
        f.exact = true;
        Facet trial = f;
        if (ExactPlane(&trial)) {
          std::copy(trial.u, trial.u + 6, f.u);
          f.d = trial.d;
          if (f.d > e.d) {  // distance grew: re-queue
            Push(e.id);
            continue;
          }
        }
      }
      double L = std::numeric_limits<double>::infinity();
      for (int r = 0; r < 6; ++r) L = std::min(L, Dot6(f.u, &W_[f.v[r] * 6]));
      // Support query.
      double h = -std::numeric_limits<double>::infinity();
      int p = -1;
      for (int i = 0; i < n_; ++i) {
        const double s = Dot6(f.u, &W_[i * 6]);
        if (s > h) {
          h = s;
          p = i;
        }
      }
      U_ = std::min(U_, h);
      if (h <= kClosureTol) return Outcome::kNotClosed;
      if (h - L <= kStopRel * L + kStopAbs * scale_) {
        L_ = L;
        return Outcome::kDone;
      }
      if (in_p_[p]) {
        if (h - L <= kAuditTol * scale_) {
          L_ = L;
          return Outcome::kDone;
        }
        return Outcome::kAuditFail;
      }
      if (!Insert(e.id, p)) return Outcome::kAuditFail;
      ++iterations_;
      if (facets_.size() > kMaxFacets) return Outcome::kAuditFail;
    }
  }

  bool Insert(int f0, int p) {
    const double* wp = &W_[p * 6];
    const double tau = kVisibleTol * scale_;
    ++stamp_;
    visible_.clear();
    horizon_.clear();
    visible_.push_back(f0);
    vis_stamp_[f0] = stamp_;
    excess_[f0] = Dot6(facets_[f0].u, wp) - facets_[f0].d;
    for (size_t q = 0; q < visible_.size(); ++q) {
      const int g = visible_[q];
      for (int i = 0; i < 6; ++i) {
        const int h = facets_[g].nb[i];
        if (vis_stamp_[h] == stamp_) continue;
        if (nvis_stamp_[h] != stamp_) {
          const double eh = Dot6(facets_[h].u, wp) - facets_[h].d;
          excess_[h] = eh;
          if (eh > tau) {
            vis_stamp_[h] = stamp_;
            visible_.push_back(h);
            continue;
          }
          nvis_stamp_[h] = stamp_;
        }
        int slot = -1;
        for (int s = 0; s < 6; ++s) {
          if (facets_[h].nb[s] == g) slot = s;
        }
        if (slot < 0) return false;
        horizon_.push_back(Horizon{g, i, h, slot, excess_[g], excess_[h]});
      }
    }
    if (horizon_.empty()) return false;
    // Build the cone. New facet F: v[0..4] = ridge (g's vertices without v[i]),
    // v[5] = p; nb[5] = h.
    new_.clear();
    ridges_.clear();
    // Allocate new facets before freeing visible ones: horizon data reads them.
    for (const Horizon& hz : horizon_) {
      const int F = NewFacet();
      new_.push_back(F);
      const Facet& g = facets_[hz.g];
      const Facet& H = facets_[hz.h];
      Facet& nf = facets_[F];
      int t = 0;
      for (int k = 0; k < 6; ++k) {
        if (k != hz.i) nf.v[t++] = g.v[k];
      }
      nf.v[5] = p;
      nf.nb[5] = hz.h;
      // Pencil plane through the ridge and p: a = e_g u_h - e_h u_g.
      double a[6];
      for (int c = 0; c < 6; ++c) a[c] = hz.e_g * H.u[c] - hz.e_h * g.u[c];
      const double b = hz.e_g * H.d - hz.e_h * g.d;
      const double na = std::sqrt(Dot6(a, a));
      if (!(na > 0.0) || !std::isfinite(na)) return false;
      for (int c = 0; c < 6; ++c) nf.u[c] = a[c] / na;
      nf.d = b / na;
      // Sub-ridges containing p: ridge without v[j], j = 0..4.
      for (int j = 0; j < 5; ++j) {
        uint16_t ids[4];
        int s = 0;
        for (int k = 0; k < 5; ++k) {
          if (k != j) ids[s++] = static_cast<uint16_t>(nf.v[k]);
        }
        std::sort(ids, ids + 4);
        const uint64_t key = (uint64_t{ids[0]} << 48) | (uint64_t{ids[1]} << 32) |
                             (uint64_t{ids[2]} << 16) | uint64_t{ids[3]};
        ridges_.push_back(SubRidge{key, F, j});
      }
    }
    for (size_t k = 0; k < horizon_.size(); ++k) {
      facets_[horizon_[k].h].nb[horizon_[k].slot_h] = new_[k];
    }
    for (int g : visible_) {
      facets_[g].alive = false;
      free_.push_back(g);
    }
    // Pair sub-ridges: each must appear exactly twice.
    ridge_table_.Begin(ridges_.size());
    const double audit = kAuditTol * scale_;
    for (int r = 0; r < static_cast<int>(ridges_.size()); ++r) {
      const int o = ridge_table_.Add(ridges_[r].key, r);
      if (o == SubRidgeTable::kThird) return false;
      if (o == SubRidgeTable::kFirst) continue;
      const SubRidge& ra = ridges_[o];
      const SubRidge& rb = ridges_[r];
      Facet& A = facets_[ra.facet];
      Facet& B = facets_[rb.facet];
      A.nb[ra.j] = rb.facet;
      B.nb[rb.j] = ra.facet;
      // Convexity of the new ridge.
      if (Dot6(A.u, &W_[B.v[rb.j] * 6]) - A.d > audit) return false;
      if (Dot6(B.u, &W_[A.v[ra.j] * 6]) - B.d > audit) return false;
    }
    if (ridge_table_.unpaired() != 0) return false;
    for (size_t k = 0; k < horizon_.size(); ++k) {
      const Facet& F = facets_[new_[k]];
      const Facet& H = facets_[horizon_[k].h];
      if (Dot6(F.u, &W_[H.v[horizon_[k].slot_h] * 6]) - F.d > audit) return false;
      Push(new_[k]);
    }
    in_p_[p] = 1;
    return true;
  }

  double L() const { return L_; }
  double U() const { return U_; }
  int iterations() const { return iterations_; }
  int created() const { return created_; }

 private:
  const std::vector<double>& W_;
  int n_;
  double scale_;
  double c_[6] = {0, 0, 0, 0, 0, 0};
  std::vector<char> in_p_;
  std::vector<Facet> facets_;
  std::vector<int> free_;
  std::vector<uint32_t> vis_stamp_, nvis_stamp_;
  std::vector<double> excess_;
  uint32_t stamp_ = 0;
  std::priority_queue<HeapEntry, std::vector<HeapEntry>, std::greater<HeapEntry>> heap_;
  std::vector<int> visible_, new_;
  std::vector<Horizon> horizon_;
  std::vector<SubRidge> ridges_;
  SubRidgeTable ridge_table_;
  double L_ = 0.0;
  double U_ = std::numeric_limits<double>::infinity();
  int iterations_ = 0;
  int created_ = 0;
};

// Extends the LP basis to 7 affinely independent wrenches, each time adding the
// one farthest from the current affine hull. False when the input is flat.
bool CompleteSimplex(const std::vector<double>& W, int n, double scale,
                     const std::vector<int>& basis, int (&simplex)[7]) {
  std::vector<int> chosen;
  double Q[6][6];  // orthonormal directions of the affine hull
  int dim = 0;
  const double flat = kFlatTol * scale;
  auto residual = [&](int idx, double* r) {
    return internal::Residual6(&W[idx * 6], &W[chosen[0] * 6], Q, dim, r);
  };
  auto add = [&](int idx) -> bool {
    if (chosen.empty()) {
      chosen.push_back(idx);
      return true;
    }
    double r[6];
    const double nr = residual(idx, r);
    if (!(nr > flat)) return false;
    for (int c = 0; c < 6; ++c) Q[dim][c] = r[c] / nr;
    ++dim;
    chosen.push_back(idx);
    return true;
  };
  for (int b : basis) add(b);
  if (chosen.empty()) add(0);
  while (chosen.size() < 7) {
    double best = -1.0;
    int best_i = -1;
    for (int i = 0; i < n; ++i) {
      double r[6];
      const double d = residual(i, r);
      if (d > best) {
        best = d;
        best_i = i;
      }
    }
    if (best_i < 0 || !add(best_i)) return false;
  }
  for (int k = 0; k < 7; ++k) simplex[k] = chosen[k];
  return true;
}

}  // namespace

EpsilonFastResult EpsilonL1Fast(const std::vector<Vector6d>& wrenches) {
  EpsilonFastResult result;
  for (size_t i = 0; i < wrenches.size(); ++i) {
    if (!wrenches[i].allFinite()) {
      throw std::invalid_argument("wrenches[" + std::to_string(i) + "]: not finite");
    }
  }
  // 1. Deduplicate exact repeats, keeping first occurrences in input order.
  const int n_in = static_cast<int>(wrenches.size());
  std::vector<int> order(n_in);
  std::iota(order.begin(), order.end(), 0);
  auto lex_less = [&](int a, int b) {
    for (int c = 0; c < 6; ++c) {
      if (wrenches[a][c] != wrenches[b][c]) return wrenches[a][c] < wrenches[b][c];
    }
    return a < b;
  };
  std::sort(order.begin(), order.end(), lex_less);
  std::vector<char> keep(n_in, 1);
  for (int k = 1; k < n_in; ++k) {
    if (wrenches[order[k]] == wrenches[order[k - 1]]) keep[order[k]] = 0;
  }
  std::vector<double> W;
  W.reserve(static_cast<size_t>(n_in) * 6);
  double scale = 0.0;
  for (int i = 0; i < n_in; ++i) {
    if (!keep[i]) continue;
    for (int c = 0; c < 6; ++c) W.push_back(wrenches[i][c]);
    scale = std::max(scale, wrenches[i].norm());
  }
  const int n = static_cast<int>(W.size() / 6);
  if (n < 7 || !(scale > 0.0)) return result;
  if (n > kMaxIds) {  // beyond packed ids: the reference answers
    const QhullResult q = QhullMetrics(wrenches, false);
    result.force_closure = q.force_closure;
    result.epsilon_l1 = q.epsilon_l1;
    result.upper_bound = q.epsilon_l1;
    result.fallback = true;
    return result;
  }
  // 2. LP phase 1.
  std::vector<int> basis;
  if (!PhaseOne(W, n, 1.0 / scale, &basis)) return result;
  // 3. Completion to P0.
  int simplex[7];
  if (!CompleteSimplex(W, n, scale, basis, simplex)) return result;
  // 4. Loop.
  Epa epa(W, n, scale);
  Outcome outcome = epa.Init(simplex) ? epa.Run() : Outcome::kAuditFail;
  result.iterations = epa.iterations();
  result.facets_created = epa.created();
  result.upper_bound = std::isfinite(epa.U()) ? epa.U() : 0.0;
  if (outcome == Outcome::kAuditFail && !(epa.U() > kClosureTol)) outcome = Outcome::kNotClosed;
  switch (outcome) {
    case Outcome::kNotClosed:
      break;
    case Outcome::kDone:
      if (epa.L() > kClosureTol) {
        result.force_closure = true;
        result.epsilon_l1 = epa.L();
      }
      break;
    case Outcome::kAuditFail: {
      const QhullResult q = QhullMetrics(wrenches, false);
      result.force_closure = q.force_closure;
      result.epsilon_l1 = q.epsilon_l1;
      result.fallback = true;
      break;
    }
  }
  return result;
}

}  // namespace graspx::planner
