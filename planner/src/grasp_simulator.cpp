// The kinematic grasp simulator's public face: statuses, the pre-grasp pose
// and the driver of one grasp's phases (sim_phases.h, docs/planner.md).
#include "graspx/planner/grasp_simulator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "graspx/hands/kinematics.h"
#include "sim_model.h"
#include "sim_phases.h"

namespace graspx::planner {

using Eigen::Isometry3d;
using Eigen::Vector3d;
using Eigen::VectorXd;

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

std::string StatusName(GraspStatus status) {
  switch (status) {
    case GraspStatus::kForceClosure:
      return "force_closure";
    case GraspStatus::kNoForceClosure:
      return "no_force_closure";
    case GraspStatus::kNoContact:
      return "no_contact";
    case GraspStatus::kTableCollision:
      return "table_collision";
    case GraspStatus::kUnreachable:
      return "unreachable";
    case GraspStatus::kInitialCollision:
      return "initial_collision";
  }
  return "unknown";
}

const std::vector<GraspStatus>& AllStatuses() {
  static const std::vector<GraspStatus> all = {
      GraspStatus::kForceClosure,   GraspStatus::kNoForceClosure, GraspStatus::kNoContact,
      GraspStatus::kTableCollision, GraspStatus::kUnreachable,    GraspStatus::kInitialCollision};
  return all;
}

GraspSimulator::GraspSimulator(const objects::Object& object, const hands::HandModel& hand,
                               const SimulationOptions& options)
    : data_(std::make_unique<internal::SimModel>(object, hand, options)) {}
GraspSimulator::~GraspSimulator() = default;
GraspSimulator::GraspSimulator(GraspSimulator&&) noexcept = default;
GraspSimulator& GraspSimulator::operator=(GraspSimulator&&) noexcept = default;

const objects::Object& GraspSimulator::object() const { return data_->object; }
const hands::HandModel& GraspSimulator::hand() const { return data_->hand; }
const SimulationOptions& GraspSimulator::options() const { return data_->options; }
const Vector3d& GraspSimulator::approach_centre() const { return data_->centre; }
double GraspSimulator::LinkFriction(int link) const { return data_->link_mu.at(link); }

std::vector<std::pair<int, int>> GraspSimulator::SelfCollisionPairs() const {
  std::vector<std::pair<int, int>> pairs;
  for (const auto& p : data_->self_pairs) pairs.emplace_back(p.a, p.b);
  return pairs;
}

double GraspSimulator::HandObjectDistance(const Isometry3d& X_OH, const VectorXd& joints) const {
  const auto X_OL = data_->LinkPoses(X_OH, joints);
  int queries = 0;
  double best = kInf;
  for (int l = 0; l < data_->hand.num_links(); ++l) {
    best = std::min(best, data_->ObjectDistance(l, X_OL[l], &queries).distance);
  }
  return best;
}

std::vector<GraspContact> GraspSimulator::LinkContacts(int link, const Isometry3d& X_OL,
                                                       double tolerance) const {
  if (link < 0 || link >= data_->hand.num_links())
    throw std::out_of_range("GraspSimulator::LinkContacts: no link " + std::to_string(link));
  if (!X_OL.matrix().allFinite() || !(tolerance > 0) || !std::isfinite(tolerance))
    throw std::invalid_argument("GraspSimulator::LinkContacts: non-finite pose or tolerance <= 0");
  std::vector<GraspContact> out;
  int queries = 0;
  internal::LinkObjectContacts(*data_, link, X_OL, tolerance, &queries, &out);
  return out;
}

double GraspSimulator::LinkObjectDistance(int link, const Isometry3d& X_OL) const {
  if (link < 0 || link >= data_->hand.num_links())
    throw std::out_of_range("GraspSimulator::LinkObjectDistance: no link " + std::to_string(link));
  int queries = 0;
  return data_->ObjectDistance(link, X_OL, &queries).distance;
}

double GraspSimulator::HandLowestPoint(const Isometry3d& X_OH, const VectorXd& joints) const {
  const auto X_OL = data_->LinkPoses(X_OH, joints);
  double z = kInf;
  for (int l = 0; l < data_->hand.num_links(); ++l) z = std::min(z, data_->LowestZ(l, X_OL[l]));
  return z;
}

GraspOutcome GraspSimulator::Simulate(const std::string& grasp_type,
                                      const Approach& approach) const {
  return Simulate(data_->hand.FindGraspType(grasp_type), approach);
}

double GraspSimulator::PreshapeReach(const hands::GraspType& grasp) const {
  return data_->PreshapeReach(grasp);
}

Isometry3d GraspSimulator::PregraspPose(const hands::GraspType& grasp,
                                        const Approach& approach) const {
  const auto& d = *data_;
  const double standoff = d.bound_radius + PreshapeReach(grasp) + d.options.standoff_margin;
  return PalmPose(approach, d.centre, standoff) * d.hand.X_HP().inverse();
}

double GraspSimulator::ApproachTravelLimit(const hands::GraspType& grasp,
                                           const Isometry3d& X_OH_start) const {
  const Isometry3d X_OP = X_OH_start * data_->hand.X_HP();
  const Vector3d dir_O = X_OP.linear().col(2);
  const double to_centre = std::max(0.0, (data_->centre - X_OP.translation()).dot(dir_O));
  return to_centre + data_->bound_radius + PreshapeReach(grasp);
}

GraspOutcome GraspSimulator::Simulate(const hands::GraspType& grasp,
                                      const Approach& approach) const {
  for (double v : {approach.theta, approach.phi, approach.psi, approach.retract}) {
    if (!std::isfinite(v)) throw std::invalid_argument("approach parameters must be finite");
  }
  return SimulateFrom(grasp, PregraspPose(grasp, approach), approach.retract);
}

GraspOutcome GraspSimulator::SimulateFrom(const hands::GraspType& grasp,
                                          const Isometry3d& X_OH_start, double retract) const {
  return SimulateRetracts(grasp, X_OH_start, {retract}).front();
}

namespace {

/// The outcome's record of the state `s` ending with `status`.
GraspOutcome Finished(const internal::SimModel& m, const internal::SimState& s, GraspOutcome out,
                      GraspStatus status) {
  out.status = status;
  out.dofs = s.dofs;
  out.joints = s.q;
  out.X_OH = s.X_OH;
  out.table_contact = internal::TouchesTable(m, s);
  out.distance_queries = s.queries;
  return out;
}

/// Closes the hand from `*s` (after the approach touched and any retract)
/// and rates the object contacts.
GraspOutcome CloseAndRate(const internal::SimModel& m, const hands::GraspType& grasp,
                          internal::SimState* state, GraspOutcome out) {
  internal::SimState& s = *state;
  internal::Close(m, grasp, &s);
  out.contacts = internal::ObjectContacts(m, &s);
  if (out.contacts.empty()) return Finished(m, s, std::move(out), GraspStatus::kNoContact);
  std::vector<Contact> contacts;
  contacts.reserve(out.contacts.size());
  for (const auto& c : out.contacts) contacts.push_back(c.contact);
  WrenchSpaceParams params;
  params.cone_edges = m.options.cone_edges;
  params.p_OCenter = m.object.mass_properties().p_OScm;
  params.torque_scale = m.object.max_radius();
  out.quality =
      EvaluateGrasp(contacts, params,
                    grasp.kind == hands::GraspType::Kind::kPrecision ? m.options.precision_metrics
                                                                     : m.options.power_metrics);
  const GraspStatus status =
      out.quality.force_closure ? GraspStatus::kForceClosure : GraspStatus::kNoForceClosure;
  return Finished(m, s, std::move(out), status);
}

}  // namespace

std::vector<GraspOutcome> GraspSimulator::SimulateRetracts(
    const hands::GraspType& grasp, const Isometry3d& X_OH_start,
    const std::vector<double>& retracts) const {
  const auto& m = *data_;
  const auto& hand = m.hand;
  if (grasp.preshape.size() != hand.num_dofs() || grasp.closing_speed.size() != hand.num_dofs()) {
    throw std::invalid_argument("grasp type '" + grasp.name + "' does not fit hand '" +
                                hand.name() + "'");
  }
  for (double retract : retracts) {
    if (!std::isfinite(retract) || retract < 0) {
      throw std::invalid_argument("retract distance must be finite and >= 0");
    }
  }
  if (!X_OH_start.matrix().allFinite()) throw std::invalid_argument("hand pose must be finite");

  internal::SimState s;
  s.dofs = hands::ClampDofs(hand, grasp.preshape);
  s.broke = VectorXd::Constant(hand.num_dofs(), kInf);
  s.X_OH = X_OH_start;
  s.Update(m);
  GraspOutcome out;
  out.X_OH_pregrasp = X_OH_start;
  // Before the first contact nothing depends on the retract distance.
  auto all = [&](GraspStatus status) {
    return std::vector<GraspOutcome>(retracts.size(), Finished(m, s, out, status));
  };

  // Placement. The wrist may not come from below the table plane (1e-5:
  // theta typed as 1.5708 for pi/2 still counts as horizontal).
  const Vector3d dir_O = (X_OH_start * hand.X_HP()).linear().col(2);
  if (m.options.table && dir_O.z() > 1e-5) return all(GraspStatus::kUnreachable);
  if (internal::TouchesTable(m, s)) return all(GraspStatus::kTableCollision);

  // Approach until the first contact.
  switch (internal::Approach(m, dir_O, ApproachTravelLimit(grasp, X_OH_start), &s,
                             &out.approach_travel)) {
    case internal::ApproachEnd::kInside:
      return all(GraspStatus::kInitialCollision);
    case internal::ApproachEnd::kTable:
      return all(GraspStatus::kTableCollision);
    case internal::ApproachEnd::kPassed:
      return all(GraspStatus::kNoContact);
    case internal::ApproachEnd::kTouched:
      break;
  }

  std::vector<GraspOutcome> outcomes;
  outcomes.reserve(retracts.size());
  internal::SimState from;  // assigned per retract, reusing its vectors' storage
  for (double retract : retracts) {
    from = s;
    GraspOutcome o = out;
    // Precision grasps back off by the retract distance (away from the
    // object and, since the approach never points upwards, from the table).
    if (grasp.kind == hands::GraspType::Kind::kPrecision && retract > 0) {
      from.X_OH.translation() -= retract * dir_O;
      o.approach_travel -= retract;
      from.Update(m);
    }
    outcomes.push_back(CloseAndRate(m, grasp, &from, std::move(o)));
  }
  return outcomes;
}

}  // namespace graspx::planner
