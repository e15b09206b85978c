#pragma once
/// @file
/// The approach grid of the seed (theta, phi, psi and, for precision grasps,
/// the retract distance d) and the hand placement it defines.
///
/// Frames: O is the object frame (origin on the table plane at the object's
/// footprint centre, z up; the table is the plane z_O = 0). P is the palm
/// frame of the hand (+z_P is the approach direction), H the hand base frame.
///
/// An approach (theta, phi, psi):
///  - u(theta, phi) = (sin theta cos phi, sin theta sin phi, cos theta) is the
///    unit direction from the approach centre c (the object's bounding-box
///    centre) towards the hand: theta = 0 approaches from straight above,
///    theta = pi/2 from the side, theta = pi from below the table.
///  - The palm's approach axis is z_P = -u (the palm faces the object).
///  - psi rolls the hand about its approach axis.
///  - R_OP = Rz(phi) * Ry(theta + pi) * Rz(psi), which maps e_z to -u.
///  - The pre-grasp palm position is p_OP = c + s u, with the standoff s
///    chosen by the simulator so that the preshaped hand starts clear of the
///    object's bounding sphere.
///  - retract (m) is the distance the hand backs off along -z_P after first
///    contact before a precision grasp closes (0 for power grasps).
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace graspx::planner {

/// One approach of the grid. Angles in radians, retract in metres.
struct Approach {
  double theta = 0.0;
  double phi = 0.0;
  double psi = 0.0;
  double retract = 0.0;
  /// Grid indices (for database keys); -1 when the approach is not from a grid.
  int i_theta = -1;
  int i_phi = -1;
  int i_psi = -1;
  int i_retract = -1;
};

/// Sizes and ranges of an approach grid.
///
/// Defaults (the seed's 9 x 17 x 9 [x 6]):
///  - theta: 9 values, theta_i = i * pi / 8, i = 0..8, so [0, pi] inclusive.
///  - phi: 17 values, phi_j = j * 2 pi / 17, j = 0..16, so [0, 2 pi).
///  - psi: 9 values, psi_k = k * 2 pi / 9, k = 0..8, so [0, 2 pi).
///  - retract (precision grasps only): 6 values, d_l = 0.005 + l * 0.005 m,
///    l = 0..5, so 5 mm to 30 mm. Power grasps use one value, 0.
struct ApproachGrid {
  int n_theta = 9;
  int n_phi = 17;
  int n_psi = 9;
  int n_retract = 1;            ///< 1 for power grasps (retract 0); 6 by default for precision
  bool precision = false;       ///< precision grasps retract; power grasps use retract 0
  double retract_min = 0.005;   ///< m (precision grasps)
  double retract_step = 0.005;  ///< m

  /// The seed's default grid for a power (false) or precision (true) grasp:
  /// 1377 or 8262 approaches.
  static ApproachGrid Default(bool precision);
  /// Parses "AxBxC" (power) or "AxBxCxD" (precision), e.g. "9x17x9x6".
  /// A three-part spec for a precision grasp keeps the default 6 retracts; a
  /// power grasp uses only the first three parts of a four-part spec (so one
  /// spec serves `--grasp all`).
  /// @throws core::InputError naming the value ("--grid ...") for malformed specs,
  ///   counts < 1 or > 1000.
  static ApproachGrid Parse(const std::string& spec, bool precision);

  /// Number of approaches.
  int size() const { return n_theta * n_phi * n_psi * n_retract; }
  /// "9x17x9" (power) or "9x17x9x6" (precision).
  std::string ToString() const;
  /// Approach number `index` in [0, size()), ordered with retract fastest,
  /// then psi, phi, theta. @throws std::out_of_range outside that range.
  Approach at(int index) const;
  /// The approach with the given grid indices (each within its range).
  Approach at(int i_theta, int i_phi, int i_psi, int i_retract) const;
  /// All approaches, in index order.
  std::vector<Approach> All() const;
};

/// R_OP of an approach (see the file comment).
Eigen::Matrix3d ApproachRotation(double theta, double phi, double psi);
/// u(theta, phi): unit direction from the approach centre towards the hand, in O.
Eigen::Vector3d ApproachDirection(double theta, double phi);
/// Pose of the palm frame P in O with its origin at `p_OCentre + standoff * u`.
Eigen::Isometry3d PalmPose(const Approach& approach, const Eigen::Vector3d& p_OCentre,
                           double standoff);

}  // namespace graspx::planner
