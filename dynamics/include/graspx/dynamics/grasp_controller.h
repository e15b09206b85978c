#pragma once
/// @file
/// The seed's tactile grasp controller (grasping paper, section V; seed
/// section 4.2), a class over explicit state: inputs DOF values and rates
/// (from the joint encoders), filtered tactile pad forces and the pads'
/// levers, and time; output DOF torques. No physics engine: it is tested on
/// synthetic sensor readings against the seed's Eqs. (1)-(8).
///
/// The seed's law (Barrett): q = (q1 spread, q2, q3 the two fingers on one
/// side, q4 the thumb), x = T q with x2 = (q2 + q3)/2 + q4 (closure),
/// x3 = (q2 + q3)/2 - q4 (centring), x4 = q2 - q3 (stability);
/// f_act = T^-T F_act from the pad forces, e = (0, f2_des - f2_act,
/// x3_des - x3, x4_des - x4), f = D e with D = diag(0, kp, 5 kp, kp) and the
/// finger forces F = T^T f. See docs/dynamics.md for the generalisation to
/// any number of fingers (Robonaut) and for every addition of the graspx law.
///
/// Units: rad, rad/s, N (forces and finger forces F), N m (torques), m/rad
/// (levers), s. kp is in N/N for the force error and N/rad for the
/// position errors (the seed designs the hand "as if it was a parallel jaw
/// gripper": a joint angle stands for a finger position).
#include <string>
#include <vector>

#include <Eigen/Core>

#include "graspx/hands/hand_model.h"

namespace graspx::dynamics {

/// A finger of the controller: a tactile pad on a link that the grasp
/// type's closing DOFs move.
struct ControlledFinger {
  std::string name;       ///< the pad's (sensor's) name
  int link = -1;          ///< link carrying the pad
  int sensor = -1;        ///< index of the pad in hand.link(link).sensors
  std::vector<int> dofs;  ///< closing DOFs on the chain from the palm to the link, ascending
  /// The links the closing DOFs move on the chain to the pad, the pad's link
  /// first (Robonaut index: distal, medial, proximal).
  std::vector<int> links;
  bool thumb = false;  ///< the finger that opposes the others (x3 centring)
};

/// The fingers of a grasp type: every pad on a link moved by at least one
/// DOF whose closing speed is positive, in link then sensor order. The thumb
/// is the grasp type's declared one (GraspType::thumb: the Robonaut wrap
/// types) if it is among them; without a declaration, the finger whose pad
/// normal at the preshape (in H) points most against the mean of the other
/// pads' normals, if that dot product is negative (for the Barrett wrap: F3).
std::vector<ControlledFinger> ControlledFingers(const hands::HandModel& hand,
                                                const hands::GraspType& grasp);

/// Whether the fingers are alike, so that equal closure means a centred
/// object (the seed's Barrett): the same number of closing DOFs and links,
/// and, at the preshape, the same distance from the most proximal closing
/// joint to the pad centre (within 1 mm). The Robonaut's thumb and fingers
/// are not.
bool FingersAlike(const hands::HandModel& hand, const hands::GraspType& grasp,
                  const std::vector<ControlledFinger>& fingers);

/// The control law.
enum class ControlLaw {
  kSeed,    ///< the seed's pure P law f = D e, F = T^T f (no feed-forward, integral or damping)
  kGraspx,  ///< the seed's law with graspx's documented additions (docs/dynamics.md)
};
/// "seed" or "graspx".
std::string ControlLawName(ControlLaw law);
/// @throws std::invalid_argument naming `name` unless it is "seed" or "graspx".
ControlLaw ParseControlLaw(const std::string& name);

/// Gains and references of the controller. The graspx additions are
/// ignored by ControlLaw::kSeed.
struct ControllerParams {
  ControlLaw law = ControlLaw::kGraspx;
  double desired_force = 5.0;  ///< final f2_des (N), > 0
  double ramp_time = 1.0;      ///< f2_des, x3_des, x4_des ramp after the first contact (s), > 0
  double kp = 2.0;             ///< gain of D = diag(0, kp, 5 kp, kp)
  double kv = 0.05;            ///< velocity controller before contact (N m s/rad), > 0
  double fade_time = 0.05;     ///< the velocity controller fades out over this time (s), > 0
  double contact_deceleration = 15.0;  ///< encoder contact detection threshold (rad/s^2), > 0
  // graspx additions.
  bool feed_forward = true;     ///< f2 = f2_des + kp e2 (+ integral): the P law's offset removed
  double ki = 10.0;             ///< integral gain on e2 from the first contact (1/s), >= 0
  double integral_limit = 2.0;  ///< |ki * integral| <= integral_limit * desired_force, >= 0
  double kd = 0.004;            ///< joint damping in the grasp phase (N m s/rad), >= 0
  /// f2_act from the sensing side: where only the thumb's pad or only the
  /// other fingers' pads read a force, the thumb balances the others'
  /// unsensed contacts and f2_act is that side's sum (the seed's sum / 2
  /// halves it); both sides sensing: the seed's (sum of F_act) / 2.
  bool side_estimate = true;
  /// The levers at the contacts each finger senses (the Jacobian transpose
  /// at them; a distributed pad locates its contacts) instead of the pad
  /// centre (computed by the caller).
  bool centre_of_pressure = true;
  /// One force loop per finger: from its contact on, finger i's force is
  /// F_i = S_i + kp (S_i - F_act_i) + ki integral(S_i - F_act_i) (capped as
  /// above) plus the seed's position terms, with S_i its share of f2_des by
  /// T^T: f2_des / (number of thumbs) for a thumb, f2_des / (number of other
  /// fingers in contact) for the others; F_act_i the finger's sensed force.
  /// So every finger in contact reaches its share (Barrett: thumb 5 N, two
  /// fingers 2.5 N each) instead of one loop on the sum, which lets a
  /// sensing finger hold the force for one that senses nothing. Off by
  /// default: it held fewer of the best kinematic grasps (docs/dynamics.md).
  bool finger_loops = false;
};

/// What the controller reads in one step.
struct ControllerInput {
  double t = 0.0;             ///< time since the closing started (s)
  Eigen::VectorXd dofs;       ///< DOF values s (rad)
  Eigen::VectorXd dof_rates;  ///< DOF rates (rad/s)
  /// Filtered sensed normal force of every finger (N): its pad's, plus with
  /// the graspx sensing addition the finger's contacts off the pad
  /// (DynamicOptions::link_force).
  Eigen::VectorXd pad_forces;
  /// fingers x DOFs: the rate of each pad along its normal per DOF rate
  /// (m/rad); a finger force F needs the DOF torque lever * F.
  Eigen::MatrixXd levers;
};

/// A viscous term c (rate - target) of a DOF's torque, kept apart so that
/// the simulation can apply it as a velocity motor towards `rate` (rad/s)
/// of at most c |rate - measured rate| (N m): never more than the explicit
/// damper and never past its target, so that it stays stable on light links
/// (explicit damping diverges beyond c dt / I = 2; a Robonaut thumb distal
/// link has I of about 2e-5 kg m^2, so kv = 0.05 at 1 kHz is 2.5).
struct Damper {
  double gain = 0.0;  ///< c (N m s/rad), >= 0
  double rate = 0.0;  ///< the target rate (rad/s)
};

/// What the controller commands in one step.
struct ControllerOutput {
  /// The command per DOF is dof_torques + dampers (gravity feed-forward not
  /// included): dof_torques the finger forces through the levers (N m).
  Eigen::VectorXd dof_torques;
  /// The rate terms per DOF: the velocity controller kv (v_close - rate)
  /// faded out after contact, and the graspx law's damping -kd rate.
  std::vector<Damper> dampers;
  Eigen::VectorXd finger_forces;        ///< F per finger (N), 0 before the first contact
  double x2 = 0.0, x3 = 0.0, x4 = 0.0;  ///< controller variables (rad)
  double f2_act = 0.0;                  ///< measured grasp force [0 1 0 0] T^-T F_act (N)
  double f2_des = 0.0;                  ///< its reference (N), 0 before the first contact
  /// The whole command dof_torques + sum of gain (rate - dof_rates) (N m),
  /// as an explicit torque would be.
  Eigen::VectorXd TotalTorques(const Eigen::VectorXd& dof_rates) const;
};

/// The grasp controller of one execution: a constant model (hand, grasp
/// type, fingers, parameters) and the scratch state of the closing.
class GraspController {
 public:
  /// @throws std::invalid_argument for parameters out of range (named), a
  ///   grasp type of the wrong size, or a finger naming a bad link, pad or DOF.
  GraspController(const hands::HandModel& hand, const hands::GraspType& grasp,
                  std::vector<ControlledFinger> fingers, const ControllerParams& params);

  /// One control step of length dt (s, > 0) ending at in.t. Before a
  /// finger's contact its DOFs are velocity controlled towards the grasp
  /// type's closing speeds; its contact is detected from the encoders (the
  /// closure rate's smoothed derivative below -contact_deceleration once the
  /// finger reached 30 % of its speed, or a stall below 10 % of its speed for
  /// 0.1 s, not at the DOF limit), then its velocity controller fades out
  /// over fade_time while the grasp law takes over.
  /// @throws std::invalid_argument if the input sizes do not match.
  ControllerOutput Update(const ControllerInput& in, double dt);

  const std::vector<ControlledFinger>& fingers() const { return fingers_; }
  const ControllerParams& params() const { return params_; }
  /// Time (s, as in.t) at which finger i's contact was detected, or < 0.
  double contact_time(int finger) const { return state_[finger].t_contact; }

 private:
  struct FingerState {
    double rate_prev = 0.0, accel = 0.0, peak_rate = 0.0, stall_time = 0.0;
    double t_contact = -1.0;
    double rel_start = 0.0;       ///< stability offset at the first contact
    double force_integral = 0.0;  ///< finger_loops: integral of the finger's force error (N s)
  };
  void DetectContacts(const ControllerInput& in, double dt);
  double MeasuredGraspForce(const Eigen::VectorXd& pad_forces) const;
  /// f2 from the force error e2 (N), the reference f2_des (N), step dt (s).
  double ForceCommand(double e2, double f2_des, double dt);
  Eigen::VectorXd FingerForces(const ControllerInput& in, double dt, ControllerOutput* out);
  /// finger_loops: replaces each finger's share of f2 in *F by its own loop.
  void FingerForceLoops(const ControllerInput& in, double f2_des, double f2, double dt,
                        Eigen::VectorXd* F);
  double Closure(int finger, const Eigen::VectorXd& s) const;

  const hands::HandModel& hand_;
  const hands::GraspType& grasp_;
  std::vector<ControlledFinger> fingers_;
  ControllerParams params_;
  std::vector<int> thumbs_, others_;
  std::vector<FingerState> state_;
  double grasp_start_ = -1.0;  // first contact of any finger (s)
  double f_start_ = 0.0;       // f2_act at grasp_start_
  double x3_start_ = 0.0;
  /// The x3 and stability references ramp to 0 (the seed; graspx law: only
  /// for fingers that are alike, FingersAlike) or stay at their start values.
  bool ramp_references_ = true;
  double force_integral_ = 0.0;
};

}  // namespace graspx::dynamics
