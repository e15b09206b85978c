// Tactile pads: contact-to-pad assignment, pad forces, low-pass filter.
#include "graspx/dynamics/tactile.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace graspx::dynamics {
namespace {

bool InPatch(const hands::TactileSensor& sensor, const Eigen::Vector3d& p_S,
             const PadRegion& region) {
  return std::abs(p_S.x()) <= 0.5 * sensor.size.x() + region.rim &&
         std::abs(p_S.y()) <= 0.5 * sensor.size.y() + region.rim &&
         std::abs(p_S.z()) < region.depth;
}

}  // namespace

bool OnPad(const hands::TactileSensor& sensor, const Eigen::Vector3d& p_S,
           const Eigen::Vector3d& n_S, const PadRegion& region) {
  return InPatch(sensor, p_S, region) && std::abs(n_S.z()) > region.min_alignment;
}

int PadAt(const hands::Link& link, const Eigen::Vector3d& p_L, const PadRegion& region) {
  for (int i = 0; i < static_cast<int>(link.sensors.size()); ++i) {
    const hands::TactileSensor& s = link.sensors[i];
    if (InPatch(s, s.X_LS.inverse() * p_L, region)) return i;
  }
  return -1;
}

double PadForce(const hands::TactileSensor& sensor, int link, const Eigen::Isometry3d& X_WL,
                const std::vector<HandContact>& contacts, const PadRegion& region) {
  const Eigen::Isometry3d X_SW = (X_WL * sensor.X_LS).inverse();
  double force = 0.0;
  for (const HandContact& c : contacts) {
    if (c.link != link) continue;
    const Eigen::Vector3d n_S = X_SW.linear() * c.n_W;
    if (OnPad(sensor, X_SW * c.p_W, n_S, region)) force += c.normal_force * std::abs(n_S.z());
  }
  return force;
}

Eigen::Vector3d PadPressureCentre(const hands::TactileSensor& sensor, int link,
                                  const Eigen::Isometry3d& X_WL,
                                  const std::vector<HandContact>& contacts,
                                  const PadRegion& region) {
  const Eigen::Isometry3d X_WS = X_WL * sensor.X_LS;
  const Eigen::Isometry3d X_SW = X_WS.inverse();
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double force = 0.0;
  for (const HandContact& c : contacts) {
    if (c.link != link) continue;
    const Eigen::Vector3d n_S = X_SW.linear() * c.n_W;
    if (!OnPad(sensor, X_SW * c.p_W, n_S, region)) continue;
    const double f = c.normal_force * std::abs(n_S.z());
    sum += f * c.p_W;
    force += f;
  }
  return force > 1e-9 ? Eigen::Vector3d(sum / force) : X_WS.translation();
}

std::vector<HandContact> SensedContacts(const hands::TactileSensor& sensor, int pad_link,
                                        const Eigen::Isometry3d& X_WL,
                                        const std::vector<int>& links,
                                        const std::vector<HandContact>& contacts,
                                        const PadRegion& region) {
  const Eigen::Isometry3d X_SW = (X_WL * sensor.X_LS).inverse();
  std::vector<HandContact> out;
  for (const HandContact& c : contacts) {
    if (c.link == pad_link) {
      const Eigen::Vector3d n_S = X_SW.linear() * c.n_W;
      if (OnPad(sensor, X_SW * c.p_W, n_S, region)) {
        HandContact s = c;
        s.normal_force = c.normal_force * std::abs(n_S.z());
        s.n_W = (X_WL * sensor.X_LS).linear().col(2);  // what a normal-force pad measures along
        out.push_back(s);
        continue;
      }
    }
    if (std::find(links.begin(), links.end(), c.link) != links.end()) out.push_back(c);
  }
  return out;
}

LowPassFilter::LowPassFilter(double time_constant) : time_constant_(time_constant) {
  if (!(time_constant >= 0) || !std::isfinite(time_constant))
    throw std::invalid_argument("LowPassFilter: time constant must be finite and >= 0 s");
}

double LowPassFilter::Update(double raw, double dt) {
  value_ += dt / (time_constant_ + dt) * (raw - value_);
  return value_;
}

}  // namespace graspx::dynamics
