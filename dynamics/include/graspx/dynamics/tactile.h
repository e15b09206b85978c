#pragma once
/// @file
/// Tactile sensing from contact lists: which contacts fall on which pad, the
/// normal force a pad reads, and its first-order low-pass filter. Plain C++
/// over contact lists (no physics engine), so the sensing is tested on
/// synthetic contacts.
///
/// Frames: W world, L link frame, S sensor frame (hands::TactileSensor::X_LS:
/// origin at the patch centre on the link surface, z_S the sensing normal out
/// of the link). SI units: m, N, s.
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "graspx/hands/hand_model.h"

namespace graspx::dynamics {

/// One contact point between a hand link and the object.
struct HandContact {
  int link = -1;                                  ///< hand link index
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  ///< contact point (m, W)
  Eigen::Vector3d n_W =
      Eigen::Vector3d::UnitZ();  ///< unit normal from the link into the object (W)
  double normal_force = 0.0;     ///< N, >= 0
};

/// The region around a pad that senses a contact. A pad on a rounded link
/// also feels a contact just past its edge: without a rim a contact at the
/// Barrett fingertip read 0 N and the force loop ran away.
struct PadRegion {
  double rim = 0.01;           ///< m added to each half extent of the patch
  double depth = 0.012;        ///< m: |z_S| of a sensed point below this
  double min_alignment = 0.3;  ///< |n . z_S| of a sensed contact above this
};

/// Whether a contact at p_S with unit normal n_S (both in the sensor frame S)
/// falls on the pad `sensor` extended by `region`.
bool OnPad(const hands::TactileSensor& sensor, const Eigen::Vector3d& p_S,
           const Eigen::Vector3d& n_S, const PadRegion& region = {});

/// The index (in link.sensors) of the first pad of `link` whose region holds
/// the point p_L (link frame, m): within the patch extended by region.rim
/// and within region.depth of its plane; the normal is not looked at. -1
/// when none does. The pad materials use it with rim 0.
int PadAt(const hands::Link& link, const Eigen::Vector3d& p_L, const PadRegion& region);

/// The normal force (N) pad `sensor` of link `link` reads: the sum over the
/// contacts on that link that fall on the pad (OnPad) of
/// normal_force * |n . z_S|. X_WL is the link's pose.
double PadForce(const hands::TactileSensor& sensor, int link, const Eigen::Isometry3d& X_WL,
                const std::vector<HandContact>& contacts, const PadRegion& region = {});

/// The centre of pressure (W, m) of the contacts pad `sensor` reads (as
/// PadForce, weighted by their sensed force), or the pad centre when it reads
/// nothing: what a distributed tactile sensor locates.
Eigen::Vector3d PadPressureCentre(const hands::TactileSensor& sensor, int link,
                                  const Eigen::Isometry3d& X_WL,
                                  const std::vector<HandContact>& contacts,
                                  const PadRegion& region = {});

/// The contacts a finger senses, each with the normal force it contributes:
/// those that fall on its pad (OnPad; force normal_force * |n . z_S|,
/// normal replaced by the pad's z_S, the direction the pad measures), and
/// the contacts on `links` (the finger's other links, and its pad link off
/// the pad) with their whole normal force. With `links` empty: the pad's
/// only, and their sum is PadForce.
std::vector<HandContact> SensedContacts(const hands::TactileSensor& sensor, int pad_link,
                                        const Eigen::Isometry3d& X_WL,
                                        const std::vector<int>& links,
                                        const std::vector<HandContact>& contacts,
                                        const PadRegion& region = {});

/// First-order low-pass filter F += dt / (tau + dt) (F_raw - F), F(0) = 0.
class LowPassFilter {
 public:
  /// @throws std::invalid_argument unless time_constant >= 0 (s).
  explicit LowPassFilter(double time_constant = 0.0);
  /// Feeds one raw sample taken dt (s, > 0) after the previous one; returns
  /// the filtered value.
  double Update(double raw, double dt);
  double value() const { return value_; }

 private:
  double time_constant_ = 0.0;
  double value_ = 0.0;
};

}  // namespace graspx::dynamics
