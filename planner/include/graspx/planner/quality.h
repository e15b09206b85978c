#pragma once
/// @file
/// Grasp wrench space (GWS) quality, exactly as pinned in
/// shared/reference/quality.md: point contacts with a friction pyramid of
/// `cone_edges` edges inscribed in the Coulomb cone, unit normal force per
/// edge, torques about the centre `p_OCenter` divided by `torque_scale`;
/// GWS_L1 = conv{w_ik}. Metrics: force closure, epsilon_l1 (Ferrari-Canny
/// distance from the origin to the GWS boundary) and volume_l1 (6-D volume).
///
/// Two methods:
///  - kQhull: the reference, a full 6-D hull with libqhull_r (reentrant, no
///    global state, nothing written to any file).
///  - kFast: exact epsilon-L1 by an expanding polytope (docs/quality.md,
///    shared/reference/epsilon-fast.md) that never builds the full hull, and
///    exact volume_l1 from an own triangulated incremental hull (about 10-30
///    times faster than qhull); both fall back to qhull on an audit failure.
///
/// Everything here is thread-safe (no globals) and deterministic.
/// Degenerate input (no contacts, flat/repeated wrenches, mu = 0, fewer than
/// 7 affinely independent wrenches) is not an error: it gives
/// force_closure = false, epsilon_l1 = 0, volume_l1 = 0.

#include <string>
#include <vector>

#include <Eigen/Core>

namespace graspx::planner {

using Vector6d = Eigen::Matrix<double, 6, 1>;

/// One point contact, in the object frame O.
struct Contact {
  Eigen::Vector3d p_OC{Eigen::Vector3d::Zero()};   ///< contact point C (m), frame O
  Eigen::Vector3d n_OC{Eigen::Vector3d::UnitZ()};  ///< normal pointing INTO the object, frame O
                                                   ///< (normalised by ContactWrenches)
  double mu{0.5};                                  ///< Coulomb friction coefficient (>= 0)
  std::string link;  ///< optional: the hand link that touches (informative only)
};

/// Parameters of the wrench construction.
struct WrenchSpaceParams {
  int cone_edges = 8;                                  ///< friction pyramid edges m (>= 3)
  Eigen::Vector3d p_OCenter{Eigen::Vector3d::Zero()};  ///< torque reference point c (m), frame O
  double torque_scale = 1.0;                           ///< R (m, > 0): torques are divided by it
};

/// The edge wrenches w_ik = [f_ik; (p_i - c) x f_ik / R] of quality.md, contact
/// by contact, edge k = 0..m-1 within a contact (N*m wrenches, dimensionless).
/// Normals are normalised first. Tangent basis pinned: e = the coordinate axis
/// with the smallest |n.e| (first on ties), t1 = normalize(e - (e.n) n),
/// t2 = n x t1, f_ik = n + mu (cos(2 pi k/m) t1 + sin(2 pi k/m) t2).
/// @throws std::invalid_argument on a non-finite position or one more than
///   10 km from the centre (its torques lose all precision), a zero or
///   non-finite normal, a negative or non-finite mu, cone_edges < 3, a
///   non-finite centre or a torque_scale that is not finite and > 0. The
///   message names the field, e.g. "contacts[1].normal".
std::vector<Vector6d> ContactWrenches(const std::vector<Contact>& contacts,
                                      const WrenchSpaceParams& params);

/// Which metrics to compute (bit mask).
enum class Metrics { kEpsilon = 1, kVolume = 2, kBoth = 3 };

/// Which algorithm computes epsilon_l1.
enum class Method { kFast, kQhull };

/// Result of a quality evaluation (dimensionless).
struct QualityResult {
  bool force_closure = false;  ///< origin strictly inside GWS_L1 (distance > 1e-12)
  double epsilon_l1 = 0.0;     ///< distance origin -> GWS boundary; 0 without closure
  double volume_l1 = 0.0;      ///< 6-D volume of GWS_L1; 0 if degenerate
  bool has_epsilon = false;    ///< epsilon_l1 was computed (Metrics asked for it)
  bool has_volume = false;     ///< volume_l1 was computed
  // Diagnostics (informative, not part of the metric):
  Method method = Method::kFast;  ///< method that produced epsilon_l1 (kQhull after a fallback)
  int iterations = 0;             ///< fast: EPA insertions; qhull: 0
  int facets = 0;                 ///< fast: facets created; qhull: hull facets
  bool fallback = false;          ///< fast: an audit failed and qhull answered (epsilon or volume)
};

/// Evaluates wrenches (any count, each a 6-vector in the same units).
/// With `Metrics::kEpsilon` and `Method::kFast` no full hull is built.
/// Force closure is always reported: by the expanding polytope with kFast
/// (also when only the volume is asked for), by qhull with kQhull.
/// @throws std::invalid_argument if a wrench has a non-finite entry
///   ("wrenches[i]").
QualityResult EvaluateQuality(const std::vector<Vector6d>& wrenches,
                              Metrics metrics = Metrics::kBoth, Method method = Method::kFast);

/// ContactWrenches followed by EvaluateQuality.
/// @throws std::invalid_argument as ContactWrenches does.
QualityResult EvaluateGrasp(const std::vector<Contact>& contacts, const WrenchSpaceParams& params,
                            Metrics metrics = Metrics::kBoth, Method method = Method::kFast);

/// Result of the fast exact epsilon-L1.
struct EpsilonFastResult {
  bool force_closure = false;
  double epsilon_l1 = 0.0;   ///< lower bound L at the stop (exact to 1e-9 eps + 1e-15 s)
  double upper_bound = 0.0;  ///< U: smallest support value queried (>= true epsilon)
  int iterations = 0;        ///< insertions
  int facets_created = 0;
  bool fallback = false;  ///< the audit failed and the qhull reference answered
};

/// Exact epsilon-L1 by the expanding polytope of epsilon-fast.md.
/// @throws std::invalid_argument on a non-finite wrench entry.
EpsilonFastResult EpsilonL1Fast(const std::vector<Vector6d>& wrenches);

/// Result of the fast exact volume.
struct VolumeFastResult {
  double volume_l1 = 0.0;  ///< 6-D volume of GWS_L1 (0 when degenerate)
  int facets = 0;          ///< facets of the final triangulated hull
  int insertions = 0;      ///< points inserted after the initial simplex
  int facets_created = 0;  ///< facets created in all (all attempts)
  int retries = 0;         ///< attempts that failed their audit (a larger perturbation followed)
  bool fallback = false;   ///< every attempt failed and the qhull reference answered
};

/// Exact volume_l1 from a triangulated incremental hull (docs/quality.md):
/// built on a deterministically perturbed copy of the deduplicated wrenches
/// (1e-10 s, s the largest wrench norm) so that every tie is decided
/// consistently, the volume summed over its facets from the exact wrenches.
/// Agrees with the qhull reference to 1e-9 relative (tested). Flat input
/// (thinner than 1e-12 s) and fewer than 7 distinct wrenches give 0.
/// @throws std::invalid_argument on a non-finite wrench entry.
VolumeFastResult VolumeL1Fast(const std::vector<Vector6d>& wrenches);

/// Result of the qhull reference.
struct QhullResult {
  bool force_closure = false;
  double epsilon_l1 = 0.0;
  double volume_l1 = 0.0;
  int facets = 0;  ///< facets of the (triangulated) hull; 0 when degenerate
};

/// Reference: full 6-D hull with libqhull_r ("qhull Qt", plus "FA" for the
/// total volume). Degenerate/flat input (qhull errors) gives the zero result.
/// @throws std::invalid_argument on a non-finite wrench entry.
QhullResult QhullMetrics(const std::vector<Vector6d>& wrenches, bool compute_volume = true);

}  // namespace graspx::planner
