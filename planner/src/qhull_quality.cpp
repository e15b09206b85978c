// Reference wrench-space metrics from a full 6-D hull (libqhull_r, reentrant).
//
// Options: "qhull Qt" (default merging of qhull in 6-D, i.e. C-0 and Qx, then
// triangulated output). Qhull's own errors are trapped by qh_new_qhull's
// setjmp. Flat or singular input gives the defined zero result. A wide-merge
// or topology error (qhull's sanity checks after merging nearly coplanar
// facets: the many coplanar wrenches of parallel contacts on a box face
// trigger them, e.g. a Barrett wrap of the rice box) is retried once with
// "Q12" (allow wide merges), which then gives the hull; only if that fails
// too is the result zero. Without the retry such a closed grasp (epsilon
// 0.0857, tests/planner/quality_test.cpp) came out as "not closed". Nothing
// is printed: qhull's error stream is /dev/null, its output stream unused.
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include "graspx/planner/quality.h"

namespace graspx::planner {

QhullResult QhullMetrics(const std::vector<Vector6d>& wrenches, bool compute_volume) {
  QhullResult result;
  for (size_t i = 0; i < wrenches.size(); ++i) {
    if (!wrenches[i].allFinite()) {
      throw std::invalid_argument("wrenches[" + std::to_string(i) + "]: not finite");
    }
  }
  if (wrenches.size() < 7) return result;
  std::vector<coordT> points(wrenches.size() * 6);
  for (size_t i = 0; i < wrenches.size(); ++i) {
    for (int j = 0; j < 6; ++j) points[i * 6 + j] = wrenches[i][j];
  }
  FILE* devnull = std::fopen("/dev/null", "w");
  if (devnull == nullptr) throw std::runtime_error("qhull: cannot open /dev/null");
  qhT qh_storage;
  qhT* qh = &qh_storage;
  qh_zero(qh, devnull);
  char options[] = "qhull Qt";
  int exitcode = qh_new_qhull(qh, 6, static_cast<int>(wrenches.size()), points.data(), False,
                              options, nullptr, devnull);
  if (exitcode == qh_ERRprec || exitcode == qh_ERRtopology || exitcode == qh_ERRwide) {
    qh_freeqhull(qh, !qh_ALL);
    int curlong = 0, totlong = 0;
    qh_memfreeshort(qh, &curlong, &totlong);
    qh_zero(qh, devnull);
    char wide_options[] = "qhull Qt Q12";
    exitcode = qh_new_qhull(qh, 6, static_cast<int>(wrenches.size()), points.data(), False,
                            wide_options, nullptr, devnull);
  }
  if (exitcode == 0) {
    double min_dist = std::numeric_limits<double>::infinity();
    int count = 0;
    facetT* facet;
    FORALLfacets {
      // Outward normal, plane normal.x + offset = 0: distance of the origin
      // from the plane on the inner side is -offset.
      const double d = -facet->offset;
      if (d < min_dist) min_dist = d;
      ++count;
    }
    result.facets = count;
    if (count > 0 && min_dist > 1e-12) {
      result.force_closure = true;
      result.epsilon_l1 = min_dist;
    }
    if (compute_volume) {
      // qh_getarea runs inside qhull's error trap.
      if (setjmp(qh->errexit) == 0) {
        qh->NOerrexit = False;
        qh_getarea(qh, qh->facet_list);
        result.volume_l1 = std::isfinite(qh->totvol) && qh->totvol > 0 ? qh->totvol : 0.0;
      }
      qh->NOerrexit = True;
    }
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  std::fclose(devnull);
  return result;
}

}  // namespace graspx::planner
