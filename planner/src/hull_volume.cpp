// Exact volume_l1 without qhull: a triangulated beneath-beyond hull in the
// Quickhull order, built on a perturbed copy of the wrenches, with the volume
// summed over its facets from the exact wrenches. See docs/quality.md.
//
// Why the perturbation does not cost accuracy: the edge wrenches of a contact
// lie in a 2-D plane and symmetric grasps add more exact coplanarities, so a
// floating-point hull of the exact points meets ties it cannot decide
// consistently (the visible region stops being a ball and the topology
// breaks). On points moved by a deterministic pseudo-random 1e-10 s every
// such tie is resolved one way, as a symbolic perturbation would resolve it.
// The triangulated boundary of the perturbed hull, with its vertices moved
// back to the exact wrenches, is a triangulation of the exact hull's boundary
// (coplanar pieces stay coplanar, slivers get zero volume), so the sum of
// |det(v_0 - c, ..., v_5 - c)| / 6! over its facets, evaluated on the exact
// wrenches, is the exact volume up to rounding.
#include <algorithm>
#include <array>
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

// Perturbation sizes tried in turn (x scale): none first (fewest facets),
// then, after an audit failure, growing ones, each at most kThinFactor x the
// thickness and at least kMinPerturbation x scale.
constexpr double kPerturbations[] = {0.0, 1e-10, 1e-8};
constexpr double kMinPerturbation = 1e-11;
constexpr double kVisibleTol = 1e-14;  // x scale: visibility on the perturbed points
constexpr double kFlatTol = 1e-12;     // x scale: flat input (zero volume)
constexpr double kThinFactor = 1e-4;   // perturbation at most this x the thickness
constexpr double kAuditTol = 1e-12;    // x scale: final convexity audit
// Final volume audit: the inverted (negative) facet terms may sum to at most
// kInvertedRel x the volume + kInvertedAbs x scale^6 (rounding of slivers).
constexpr double kInvertedRel = 1e-10;
constexpr double kInvertedAbs = 1e-16;
constexpr int kMaxIds = 65535;  // packed 16-bit vertex ids
constexpr size_t kMaxFacets = 4'000'000;

using internal::Dot6;

// det of the 6x6 matrix whose rows are rows[0..5] (6 doubles each), by
// Laplace expansion over the 2x2 minors of the row pairs (0,1), (2,3), (4,5):
// no branches, no divisions, about 330 flops.
double Det6(const double* const rows[6]) {
  // The 15 column pairs (i < j), in lexicographic order.
  static constexpr int kI[15] = {0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 3, 3, 4};
  static constexpr int kJ[15] = {1, 2, 3, 4, 5, 2, 3, 4, 5, 3, 4, 5, 4, 5, 5};
  // For pair p of rows (0,1): the 4 complementary columns' 6 pair splits,
  // as indices into the minor tables, and the Laplace sign.
  struct Split {
    int a[6], b[6];
    double sign;
  };
  static constexpr auto kPair = [](int i, int j) {
    return i == 0 ? j - 1 : i == 1 ? j + 3 : i == 2 ? j + 6 : i == 3 ? j + 8 : 14;
  };
  static constexpr auto kSplits = [] {
    std::array<Split, 15> t{};
    for (int p = 0; p < 15; ++p) {
      int q[4], n = 0;
      for (int k = 0; k < 6; ++k) {
        if (k != kI[p] && k != kJ[p]) q[n++] = k;
      }
      // 4x4 determinant by 2x2 minors of its row pairs: +(01)(23) -(02)(13)
      // +(03)(12) +(12)(03) -(13)(02) +(23)(01).
      const int pa[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
      for (int k = 0; k < 6; ++k) {
        t[p].a[k] = kPair(q[pa[k][0]], q[pa[k][1]]);
        t[p].b[k] = kPair(q[pa[5 - k][0]], q[pa[5 - k][1]]);
      }
      t[p].sign = (kI[p] + kJ[p]) % 2 == 1 ? 1.0 : -1.0;
    }
    return t;
  }();
  const double *r0 = rows[0], *r1 = rows[1], *r2 = rows[2], *r3 = rows[3], *r4 = rows[4],
               *r5 = rows[5];
  double m01[15], m23[15], m45[15];
#pragma GCC unroll 15
  for (int p = 0; p < 15; ++p) {
    const int i = kI[p], j = kJ[p];
    m01[p] = r0[i] * r1[j] - r0[j] * r1[i];
    m23[p] = r2[i] * r3[j] - r2[j] * r3[i];
    m45[p] = r4[i] * r5[j] - r4[j] * r5[i];
  }
  double det = 0.0;
#pragma GCC unroll 15
  for (int p = 0; p < 15; ++p) {
    const Split& s = kSplits[p];
    const double m4 = m23[s.a[0]] * m45[s.b[0]] - m23[s.a[1]] * m45[s.b[1]] +
                      m23[s.a[2]] * m45[s.b[2]] + m23[s.a[3]] * m45[s.b[3]] -
                      m23[s.a[4]] * m45[s.b[4]] + m23[s.a[5]] * m45[s.b[5]];
    det += s.sign * m01[p] * m4;
  }
  return det;
}

// Deterministic pseudo-random number in [-1, 1] (splitmix64 of the key).
double Jitter(uint64_t key) {
  uint64_t z = key + 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * (2.0 / 9007199254740992.0) - 1.0;
}

// The 7 affinely most spread points, greedily: the point farthest from the
// mean, then each time the one farthest from the current affine hull.
// Returns the last (7th) distance, a thickness estimate; <= flat: flat input.
double SpreadSimplex(const std::vector<double>& W, int n, int (&simplex)[7]) {
  double mean[6] = {0, 0, 0, 0, 0, 0};
  for (int i = 0; i < n; ++i) {
    for (int c = 0; c < 6; ++c) mean[c] += W[i * 6 + c];
  }
  for (double& m : mean) m /= n;
  int first = 0;
  double far = -1.0;
  for (int i = 0; i < n; ++i) {
    double r[6];
    for (int c = 0; c < 6; ++c) r[c] = W[i * 6 + c] - mean[c];
    const double d = Dot6(r, r);
    if (d > far) {
      far = d;
      first = i;
    }
  }
  simplex[0] = first;
  double Q[6][6];  // orthonormal directions of the current affine hull
  double last = 0.0;
  for (int dim = 0; dim < 6; ++dim) {
    double best = -1.0, best_r[6] = {0, 0, 0, 0, 0, 0};
    int best_i = -1;
    for (int i = 0; i < n; ++i) {
      double r[6];
      const double d = internal::Residual6(&W[i * 6], &W[first * 6], Q, dim, r);
      if (d > best) {
        best = d;
        best_i = i;
        std::copy(r, r + 6, best_r);
      }
    }
    if (!(best > 0.0)) return 0.0;
    for (int c = 0; c < 6; ++c) Q[dim][c] = best_r[c] / best;
    simplex[dim + 1] = best_i;
    last = best;
  }
  return last;
}

// ------------------------------------------------------------------ hull
struct alignas(64) Plane {
  double u[6];  // outward unit normal
  double d;     // u.x = d: distance from the interior point c = 0 (> 0)
  double far;   // excess of the farthest point of the outside set
};

struct Topo {
  int v[6];      // vertex ids, ascending
  int nb[6];     // nb[i]: the facet across the ridge without v[i]
  int8_t ms[6];  // ms[i]: the index of this facet's link in nb[i]'s nb
  bool alive;
  int8_t sign;   // +1 if det(v[0] - c, ..., v[5] - c) > 0 for the outward orientation
  uint32_t gen;  // incremented when the slot is reused (lazy heap deletion)
  int head;      // first point of the outside set (-1: empty)
  int far_pt;    // the farthest point of the outside set
};

struct HeapEntry {
  double far;
  int id;
  uint32_t gen;
  bool operator<(const HeapEntry& o) const { return far < o.far || (far == o.far && id > o.id); }
};

struct Horizon {
  int g;       // visible facet
  int i;       // index in g of the vertex not in the ridge
  int h;       // hidden neighbour
  int slot_h;  // index in h of the link to g
  double e_g, e_h;
};

struct SubRidge {
  uint64_t key;  // the four vertex ids, ascending, 16 bits each
  int facet;
  int slot;  // index in the facet of the vertex opposite the sub-ridge's ridge
};

// Beneath-beyond on the points P (relative to the interior point c = 0),
// each time inserting the point farthest beyond any facet (Quickhull order).
class HullBuilder {
 public:
  HullBuilder(const std::vector<double>& P, int n, double scale)
      : P_(P), n_(n), tau_(kVisibleTol * scale), next_(n, -1), done_(n, 0) {
    // About the peak number of facet slots of hand-like sets (grows if needed).
    const size_t slots = 96 * static_cast<size_t>(n) + 64;
    planes_.reserve(slots);
    topo_.reserve(slots);
    vis_.reserve(slots);
    nvis_.reserve(slots);
    excess_.reserve(slots);
  }

  bool Init(const int (&simplex)[7]);
  bool Run();
  bool Audit(double tol) const;

  // Sum over the final facets of the outward-oriented det of their vertices
  // taken from E (the exact points relative to c), divided by 6!. Signed, so
  // that the zero-volume slivers and flat folds left by ties cancel. With c
  // inside a convex boundary every term is >= 0; *inverted* gets the sum of
  // the negative terms (rounding noise of slivers, or a surface that is not
  // the hull's boundary, e.g. a near-flat hull with inaccurate facet planes).
  double Volume(const std::vector<double>& E, int* facets, double* inverted) const {
    double sum = 0.0, negative = 0.0;
    int count = 0;
    for (const Topo& t : topo_) {
      if (!t.alive) continue;
      const double* rows[6];
      for (int r = 0; r < 6; ++r) rows[r] = &E[t.v[r] * 6];
      const double term = t.sign * Det6(rows);
      sum += term;
      negative += std::min(term, 0.0);
      ++count;
    }
    *facets = count;
    *inverted = -negative / 720.0;
    return sum / 720.0;
  }

  int insertions() const { return insertions_; }
  int created() const { return created_; }

 private:
  double Excess(int f, const double* x) const { return Dot6(planes_[f].u, x) - planes_[f].d; }

  int NewFacet() {
    int id;
    if (!free_.empty()) {
      id = free_.back();
      free_.pop_back();
      topo_[id].gen++;
    } else {
      id = static_cast<int>(topo_.size());
      planes_.emplace_back();
      topo_.emplace_back();
      topo_.back().gen = 0;
      vis_.push_back(0);
      nvis_.push_back(0);
      excess_.push_back(0.0);
    }
    Topo& t = topo_[id];
    t.alive = true;
    t.head = -1;
    t.far_pt = -1;
    planes_[id].far = 0.0;
    ++created_;
    return id;
  }

  bool SolvePlane(int f);

  void AddOutside(int f, int q, double e) {
    Topo& t = topo_[f];
    next_[q] = t.head;
    t.head = q;
    if (t.far_pt < 0 || e > planes_[f].far) {
      t.far_pt = q;
      planes_[f].far = e;
    }
  }

  void PushIfPending(int f) {
    if (topo_[f].head >= 0) heap_.push(HeapEntry{planes_[f].far, f, topo_[f].gen});
  }

  // From f, moves to the neighbour that p lies farthest beyond while that
  // increases: the search for the visible region then starts well inside it,
  // not on a facet that p sees only marginally.
  int Climb(int f, const double* wp) const {
    double e = Excess(f, wp);
    while (true) {
      int next = -1;
      for (int i = 0; i < 6; ++i) {
        const int h = topo_[f].nb[i];
        const double eh = Excess(h, wp);
        if (eh > e) {
          e = eh;
          next = h;
        }
      }
      if (next < 0) return f;
      f = next;
    }
  }

  bool FindVisible(int f0, const double* wp);
  bool BuildCone(int p);
  bool PairSubRidges();
  void Repartition(int f_owner);

  const std::vector<double>& P_;
  int n_;
  double tau_;
  std::vector<int> next_;   // outside-set links
  std::vector<char> done_;  // inserted (or in the initial simplex)
  std::vector<Plane> planes_;
  std::vector<Topo> topo_;
  std::vector<int> free_;
  std::vector<uint32_t> vis_, nvis_;
  std::vector<double> excess_;
  uint32_t stamp_ = 0;
  std::priority_queue<HeapEntry> heap_;
  std::vector<int> visible_, new_;
  std::vector<Horizon> horizon_;
  std::vector<SubRidge> ridges_;
  SubRidgeTable ridge_table_;
  int insertions_ = 0;
  int created_ = 0;
};

// Plane through the facet's six vertices from V a = 1 (c = 0 is inside).
bool HullBuilder::SolvePlane(int f) {
  double M[6][7];
  for (int r = 0; r < 6; ++r) {
    const double* v = &P_[topo_[f].v[r] * 6];
    for (int c = 0; c < 6; ++c) M[r][c] = v[c];
    M[r][6] = 1.0;
  }
  double a[6];
  if (!internal::SolveLinear6(M, 0.0, a)) return false;
  const double na = std::sqrt(Dot6(a, a));
  if (!std::isfinite(na) || !(na > 0.0)) return false;
  for (int c = 0; c < 6; ++c) planes_[f].u[c] = a[c] / na;
  planes_[f].d = 1.0 / na;
  return true;
}

// The initial simplex (c = 0 strictly inside it) and the first partition of
// the other points, each to the facet it lies farthest beyond.
bool HullBuilder::Init(const int (&simplex)[7]) {
  int s[7];
  std::copy(simplex, simplex + 7, s);
  std::sort(s, s + 7);
  for (int j = 0; j < 7; ++j) NewFacet();
  for (int j = 0; j < 7; ++j) {  // facet j: every vertex but s[j]
    Topo& t = topo_[j];
    int k = 0;
    for (int m = 0; m < 7; ++m) {
      if (m == j) continue;
      t.v[k] = s[m];
      t.nb[k] = m;  // across the ridge without s[m]: facet m, whose link back is at j (or j-1)
      t.ms[k] = static_cast<int8_t>(j < m ? j : j - 1);
      ++k;
    }
    if (!SolvePlane(j)) return false;
    const double* rows[6];
    for (int r = 0; r < 6; ++r) rows[r] = &P_[t.v[r] * 6];
    t.sign = Det6(rows) > 0.0 ? 1 : -1;
  }
  for (int m = 0; m < 7; ++m) done_[s[m]] = 1;
  for (int q = 0; q < n_; ++q) {
    if (done_[q]) continue;
    int best = -1;
    double best_e = tau_;
    for (int j = 0; j < 7; ++j) {
      const double e = Excess(j, &P_[q * 6]);
      if (e > best_e) {
        best_e = e;
        best = j;
      }
    }
    if (best >= 0) AddOutside(best, q, best_e);
  }
  for (int j = 0; j < 7; ++j) PushIfPending(j);
  return true;
}

// Inserts the farthest outside point until none is left. False on a
// topological failure (the caller retries or falls back).
bool HullBuilder::Run() {
  while (!heap_.empty()) {
    const HeapEntry top = heap_.top();
    heap_.pop();
    const Topo& t = topo_[top.id];
    if (!t.alive || t.gen != top.gen || t.head < 0) continue;
    const int p = t.far_pt;
    const double* wp = &P_[p * 6];
    if (!FindVisible(Climb(top.id, wp), wp) || !BuildCone(p) || !PairSubRidges()) return false;
    done_[p] = 1;
    Repartition(top.id);
    ++insertions_;
    if (topo_.size() > kMaxFacets) return false;
  }
  return true;
}

// Visible region: breadth-first from f0 over the facets p lies beyond by more
// than tau; records the horizon ridges (visible/hidden pairs).
bool HullBuilder::FindVisible(int f0, const double* wp) {
  ++stamp_;
  visible_.clear();
  horizon_.clear();
  excess_[f0] = Excess(f0, wp);
  if (!(excess_[f0] > tau_)) return false;
  visible_.push_back(f0);
  vis_[f0] = stamp_;
  for (size_t q = 0; q < visible_.size(); ++q) {
    const int g = visible_[q];
    for (int i = 0; i < 6; ++i) {
      const int h = topo_[g].nb[i];
      if (vis_[h] == stamp_) continue;
      if (nvis_[h] != stamp_) {
        const double eh = Excess(h, wp);
        excess_[h] = eh;
        if (eh > tau_) {
          vis_[h] = stamp_;
          visible_.push_back(h);
          continue;
        }
        nvis_[h] = stamp_;
      }
      horizon_.push_back(Horizon{g, i, h, topo_[g].ms[i], excess_[g], excess_[h]});
    }
  }
  return !horizon_.empty();
}

// Cones the horizon ridges to p: each new facet is its ridge (ascending) with
// p inserted in order; across the ridge lies the hidden facet.
bool HullBuilder::BuildCone(int p) {
  new_.clear();
  ridges_.clear();
  for (const Horizon& hz : horizon_) {
    const int F = NewFacet();
    new_.push_back(F);
    const Topo& g = topo_[hz.g];
    uint64_t r[5];
    for (int k = 0, t = 0; k < 6; ++k) {
      if (k != hz.i) r[t++] = static_cast<uint64_t>(g.v[k]);
    }
    Topo& nf = topo_[F];
    int pos = 0;
    while (pos < 5 && static_cast<int>(r[pos]) < p) ++pos;
    for (int k = 0, m = 0; k < 6; ++k) nf.v[k] = k == pos ? p : static_cast<int>(r[m++]);
    nf.nb[pos] = hz.h;
    nf.ms[pos] = static_cast<int8_t>(hz.slot_h);
    // Orientation: F must induce on the ridge the orientation g induced (so
    // that it stays compatible with h); moving the apex from slot i to slot
    // pos permutes the rows by a cycle of parity i + pos.
    nf.sign = static_cast<int8_t>((hz.i + pos) % 2 == 0 ? g.sign : -g.sign);
    topo_[hz.h].nb[hz.slot_h] = F;
    topo_[hz.h].ms[hz.slot_h] = static_cast<int8_t>(pos);
    // Pencil plane through the ridge and p, a positive mix of the two normals.
    // A hidden facet that p lies beyond by at most tau counts as passing
    // through p (e_h = 0): the new facet is then coplanar with it, never
    // tilted past it.
    const Plane& G = planes_[hz.g];
    const Plane& H = planes_[hz.h];
    const double e_h = std::min(hz.e_h, 0.0);
    double a[6];
    for (int c = 0; c < 6; ++c) a[c] = hz.e_g * H.u[c] - e_h * G.u[c];
    const double na = std::sqrt(Dot6(a, a));
    if (!(na > 0.0) || !std::isfinite(na)) return false;
    const double inv = 1.0 / na;
    Plane& np = planes_[F];
    for (int c = 0; c < 6; ++c) np.u[c] = a[c] * inv;
    np.d = (hz.e_g * H.d - e_h * G.d) * inv;
    // Sub-ridges through p: the ridge without r[j], keyed by the other four.
    const uint64_t key[5] = {
        r[1] << 48 | r[2] << 32 | r[3] << 16 | r[4], r[0] << 48 | r[2] << 32 | r[3] << 16 | r[4],
        r[0] << 48 | r[1] << 32 | r[3] << 16 | r[4], r[0] << 48 | r[1] << 32 | r[2] << 16 | r[4],
        r[0] << 48 | r[1] << 32 | r[2] << 16 | r[3]};
    for (int j = 0; j < 5; ++j) ridges_.push_back(SubRidge{key[j], F, j < pos ? j : j + 1});
  }
  return true;
}

// Links the new facets across their sub-ridges through p (each must occur
// exactly twice) with an open-addressing hash whose slots are invalidated by
// an epoch stamp, not cleared.
bool HullBuilder::PairSubRidges() {
  ridge_table_.Begin(ridges_.size());
  for (int r = 0; r < static_cast<int>(ridges_.size()); ++r) {
    const int o = ridge_table_.Add(ridges_[r].key, r);
    if (o == SubRidgeTable::kThird) return false;  // the region is not a ball
    if (o == SubRidgeTable::kFirst) continue;
    const SubRidge& a = ridges_[o];
    const SubRidge& b = ridges_[r];
    topo_[a.facet].nb[a.slot] = b.facet;
    topo_[a.facet].ms[a.slot] = static_cast<int8_t>(b.slot);
    topo_[b.facet].nb[b.slot] = a.facet;
    topo_[b.facet].ms[b.slot] = static_cast<int8_t>(a.slot);
  }
  return ridge_table_.unpaired() == 0;
}

// Deletes the visible facets and hands their outside points to the first new
// facet each lies beyond (by the Quickhull lemma no older facet can be the
// only one); points beyond none are inside the hull.
void HullBuilder::Repartition(int f_owner) {
  for (int g : visible_) {
    for (int q = topo_[g].head; q >= 0;) {
      const int next = next_[q];
      if (!done_[q]) {
        const double* wq = &P_[q * 6];
        for (int F : new_) {
          const double e = Excess(F, wq);
          if (e > tau_) {
            AddOutside(F, q, e);
            break;
          }
        }
      }
      q = next;
    }
    topo_[g].alive = false;
    topo_[g].head = -1;
    free_.push_back(g);
  }
  if (topo_[f_owner].alive) {  // the climb left the owner: drop p from its set
    Topo& t = topo_[f_owner];
    int q = t.head;
    t.head = -1;
    t.far_pt = -1;
    while (q >= 0) {
      const int next = next_[q];
      if (!done_[q]) AddOutside(f_owner, q, Excess(f_owner, &P_[q * 6]));
      q = next;
    }
    PushIfPending(f_owner);
  }
  for (int F : new_) PushIfPending(F);
}

// Every ridge links both ways and is convex to tol on the perturbed points.
bool HullBuilder::Audit(double tol) const {
  for (int f = 0; f < static_cast<int>(topo_.size()); ++f) {
    const Topo& t = topo_[f];
    if (!t.alive) continue;
    for (int j = 0; j < 6; ++j) {
      const Topo& o = topo_[t.nb[j]];
      const int s = t.ms[j];
      if (!o.alive || o.nb[s] != f || o.ms[s] != j) return false;
      if (Excess(f, &P_[o.v[s] * 6]) > tol) return false;
    }
  }
  return true;
}

// Exact repeats removed (mu = 0 gives m copies per contact), first occurrences
// kept in input order; returns the largest wrench norm.
double Deduplicate(const std::vector<Vector6d>& wrenches, std::vector<double>* E) {
  const int n_in = static_cast<int>(wrenches.size());
  std::vector<int> order(n_in);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    for (int c = 0; c < 6; ++c) {
      if (wrenches[a][c] != wrenches[b][c]) return wrenches[a][c] < wrenches[b][c];
    }
    return a < b;
  });
  std::vector<char> keep(n_in, 1);
  for (int k = 1; k < n_in; ++k) {
    if (wrenches[order[k]] == wrenches[order[k - 1]]) keep[order[k]] = 0;
  }
  E->clear();
  E->reserve(static_cast<size_t>(n_in) * 6);
  double scale = 0.0;
  for (int i = 0; i < n_in; ++i) {
    if (!keep[i]) continue;
    for (int c = 0; c < 6; ++c) E->push_back(wrenches[i][c]);
    scale = std::max(scale, wrenches[i].norm());
  }
  return scale;
}

}  // namespace

VolumeFastResult VolumeL1Fast(const std::vector<Vector6d>& wrenches) {
  VolumeFastResult result;
  for (size_t i = 0; i < wrenches.size(); ++i) {
    if (!wrenches[i].allFinite()) {
      throw std::invalid_argument("wrenches[" + std::to_string(i) + "]: not finite");
    }
  }
  std::vector<double> E;
  const double scale = Deduplicate(wrenches, &E);
  const int n = static_cast<int>(E.size() / 6);
  if (n < 7 || !(scale > 0.0)) return result;
  int simplex[7];
  const double thickness = SpreadSimplex(E, n, simplex);
  if (!(thickness > kFlatTol * scale)) return result;  // flat: zero volume
  // Centre c: the centroid of the initial simplex, strictly inside every hull.
  double c[6] = {0, 0, 0, 0, 0, 0};
  for (int k = 0; k < 7; ++k) {
    for (int j = 0; j < 6; ++j) c[j] += E[simplex[k] * 6 + j] / 7.0;
  }
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < 6; ++j) E[i * 6 + j] -= c[j];
  }
  // A tie the first perturbation leaves undecidable is retried with a larger
  // one (never beyond a small fraction of the thickness), then qhull answers.
  std::vector<double> P(E.size());
  for (const double size : kPerturbations) {
    const double delta = std::min(size * scale, kThinFactor * thickness);
    if (n > kMaxIds || (size > 0.0 && delta < kMinPerturbation * scale)) break;
    for (size_t k = 0; k < E.size(); ++k) P[k] = size > 0.0 ? E[k] + delta * Jitter(k) : E[k];
    HullBuilder hull(P, n, scale);
    const bool ok = hull.Init(simplex) && hull.Run() && hull.Audit(kAuditTol * scale);
    result.insertions += hull.insertions();
    result.facets_created += hull.created();
    if (ok) {
      double inverted = 0.0;
      const double volume = hull.Volume(E, &result.facets, &inverted);
      if (inverted <= kInvertedRel * volume + kInvertedAbs * std::pow(scale, 6)) {
        result.volume_l1 = std::max(volume, 0.0);
        return result;
      }
    }
    ++result.retries;
  }
  result.volume_l1 = QhullMetrics(wrenches, true).volume_l1;
  result.fallback = true;
  return result;
}

}  // namespace graspx::planner
