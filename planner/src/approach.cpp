#include "graspx/planner/approach.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "graspx/core/input_error.h"

namespace graspx::planner {

ApproachGrid ApproachGrid::Default(bool precision) {
  ApproachGrid grid;
  grid.n_retract = precision ? 6 : 1;
  grid.precision = precision;
  return grid;
}

namespace {

/// Largest grid Parse accepts: a sweep is held in memory as a list of
/// approaches (docs/reliability.md, resource limits).
constexpr long long kMaxApproaches = 10'000'000;

}  // namespace

ApproachGrid ApproachGrid::Parse(const std::string& spec, bool precision) {
  std::vector<int> parts;
  std::string token;
  std::stringstream ss(spec);
  while (std::getline(ss, token, 'x')) {
    if (token.empty() || token.size() > 4 ||
        token.find_first_not_of("0123456789") != std::string::npos) {
      throw core::InputError("--grid '" + spec +
                             "': expected AxBxC or AxBxCxD with positive integers");
    }
    parts.push_back(std::stoi(token));
  }
  if (!spec.empty() && spec.back() == 'x') parts.clear();
  if (parts.size() != 3 && parts.size() != 4) {
    throw core::InputError("--grid '" + spec +
                           "': expected AxBxC or AxBxCxD with positive integers");
  }
  for (int n : parts) {
    if (n < 1 || n > 1000) {
      throw core::InputError("--grid '" + spec + "': every count must be in 1..1000");
    }
  }
  ApproachGrid grid = Default(precision);
  grid.n_theta = parts[0];
  grid.n_phi = parts[1];
  grid.n_psi = parts[2];
  if (parts.size() == 4 && precision) grid.n_retract = parts[3];
  // The product of four counts up to 1000 overflows int (size()); and a sweep
  // is held in memory as a list of approaches: bound it.
  const long long total = static_cast<long long>(grid.n_theta) * grid.n_phi * grid.n_psi *
                          static_cast<long long>(grid.n_retract);
  if (total > kMaxApproaches) {
    throw core::InputError("--grid '" + spec + "': " + std::to_string(total) +
                           " approaches; a sweep has at most " + std::to_string(kMaxApproaches));
  }
  return grid;
}

std::string ApproachGrid::ToString() const {
  std::ostringstream os;
  os << n_theta << 'x' << n_phi << 'x' << n_psi;
  if (precision) os << 'x' << n_retract;
  return os.str();
}

Approach ApproachGrid::at(int i_theta, int i_phi, int i_psi, int i_retract) const {
  if (i_theta < 0 || i_theta >= n_theta || i_phi < 0 || i_phi >= n_phi || i_psi < 0 ||
      i_psi >= n_psi || i_retract < 0 || i_retract >= n_retract) {
    throw std::out_of_range("ApproachGrid::at: grid index out of range");
  }
  Approach a;
  a.i_theta = i_theta;
  a.i_phi = i_phi;
  a.i_psi = i_psi;
  a.i_retract = i_retract;
  a.theta = n_theta == 1 ? 0.0 : i_theta * M_PI / (n_theta - 1);
  a.phi = i_phi * 2.0 * M_PI / n_phi;
  a.psi = i_psi * 2.0 * M_PI / n_psi;
  a.retract = precision ? retract_min + i_retract * retract_step : 0.0;
  return a;
}

Approach ApproachGrid::at(int index) const {
  if (index < 0 || index >= size()) throw std::out_of_range("ApproachGrid::at: index out of range");
  const int i_retract = index % n_retract;
  index /= n_retract;
  const int i_psi = index % n_psi;
  index /= n_psi;
  const int i_phi = index % n_phi;
  const int i_theta = index / n_phi;
  return at(i_theta, i_phi, i_psi, i_retract);
}

std::vector<Approach> ApproachGrid::All() const {
  std::vector<Approach> all;
  all.reserve(size());
  for (int i = 0; i < size(); ++i) all.push_back(at(i));
  return all;
}

Eigen::Vector3d ApproachDirection(double theta, double phi) {
  return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
}

Eigen::Matrix3d ApproachRotation(double theta, double phi, double psi) {
  return (Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(theta + M_PI, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()))
      .toRotationMatrix();
}

Eigen::Isometry3d PalmPose(const Approach& approach, const Eigen::Vector3d& p_OCentre,
                           double standoff) {
  Eigen::Isometry3d X_OP = Eigen::Isometry3d::Identity();
  X_OP.linear() = ApproachRotation(approach.theta, approach.phi, approach.psi);
  X_OP.translation() = p_OCentre + standoff * ApproachDirection(approach.theta, approach.phi);
  return X_OP;
}

}  // namespace graspx::planner
