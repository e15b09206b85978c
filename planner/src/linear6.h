#pragma once
// Dense 6-D linear algebra shared by the two exact wrench-space hulls
// (epa_epsilon.cpp: epsilon by an expanding polytope; hull_volume.cpp:
// volume by beneath-beyond). Inline, and in one fixed order of operations:
// both hulls' results are reproducible bit for bit.

#include <cmath>
#include <utility>

namespace graspx::planner::internal {

inline double Dot6(const double* a, const double* b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3] + a[4] * b[4] + a[5] * b[5];
}

/// The component r of p - o orthogonal to the orthonormal rows Q[0..dim)
/// (Gram-Schmidt, re-orthogonalised once); returns |r|.
inline double Residual6(const double* p, const double* o, const double (*Q)[6], int dim,
                        double* r) {
  for (int c = 0; c < 6; ++c) r[c] = p[c] - o[c];
  for (int pass = 0; pass < 2; ++pass) {
    for (int k = 0; k < dim; ++k) {
      const double t = Dot6(r, Q[k]);
      for (int c = 0; c < 6; ++c) r[c] -= t * Q[k][c];
    }
  }
  return std::sqrt(Dot6(r, r));
}

/// Solves the 6 x 6 system M[:, 0..5] a = M[:, 6] by Gaussian elimination
/// with partial pivoting, overwriting M. False when a pivot's magnitude is
/// not above `pivot_floor` (singular or nearly so), a is then unset.
inline bool SolveLinear6(double (&M)[6][7], double pivot_floor, double (&a)[6]) {
  for (int k = 0; k < 6; ++k) {
    int piv = k;
    double best = std::abs(M[k][k]);
    for (int r = k + 1; r < 6; ++r) {
      if (std::abs(M[r][k]) > best) {
        best = std::abs(M[r][k]);
        piv = r;
      }
    }
    if (!(best > pivot_floor)) return false;
    if (piv != k) {
      for (int c = k; c < 7; ++c) std::swap(M[k][c], M[piv][c]);
    }
    const double inv = 1.0 / M[k][k];
    for (int r = k + 1; r < 6; ++r) {
      const double fr = M[r][k] * inv;
      if (fr == 0.0) continue;  // an exact no-op for finite rows
      for (int c = k; c < 7; ++c) M[r][c] -= fr * M[k][c];
    }
  }
  for (int k = 5; k >= 0; --k) {
    double s = M[k][6];
    for (int c = k + 1; c < 6; ++c) s -= M[k][c] * a[c];
    a[k] = s / M[k][k];
  }
  return true;
}

}  // namespace graspx::planner::internal
