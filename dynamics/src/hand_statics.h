#pragma once
// Statics of the hand from its kinematics (no physics engine): the gravity
// feed-forward and the levers that turn finger forces into DOF torques.
// Frames: W world (gravity g_W), L link frames (poses X_WL), S sensor frames.
// SI units: m, kg, N, N m.
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "graspx/dynamics/grasp_controller.h"
#include "graspx/dynamics/tactile.h"
#include "graspx/hands/hand_model.h"
#include "hand_drive.h"

namespace graspx::dynamics {

/// downstream[j][l]: link l moves with joint j (j is on l's chain to the root).
std::vector<std::vector<bool>> DownstreamLinks(const hands::HandModel& hand);

/// The gravity feed-forward per DOF (N m, as a DOF torque): for every moving
/// DOF, minus the torque of gravity g_W (m/s^2) about its driving joint
/// (DrivingCoupling) of every link downstream of that joint, times the
/// driving joint's ratio. The further coupled joints are held by their
/// coupling motors. X_WL: the link poses.
Eigen::VectorXd GravityCompensation(const hands::HandModel& hand, const MovingParts& moving,
                                    const BreakawayState& breakaway,
                                    const std::vector<std::vector<bool>>& downstream,
                                    const std::vector<Eigen::Isometry3d>& X_WL,
                                    const Eigen::Vector3d& g_W);

/// The lever of every finger's pad per DOF (m/rad, a fingers x DOFs matrix):
/// the rate at which the pad centre moves along its sensing normal z_S per
/// unit DOF rate, sum over the DOF's driving joints upstream of the pad of
/// ratio * z_S . (a_W x (p_WS - p_WJ)) (after breakaway only the distal
/// joint). A finger force F (N) then needs the DOF torque lever * F (N m):
/// the Jacobian transpose. Entries of DOFs not in finger.dofs are 0.
Eigen::MatrixXd PadLevers(const hands::HandModel& hand,
                          const std::vector<ControlledFinger>& fingers,
                          const BreakawayState& breakaway,
                          const std::vector<std::vector<bool>>& downstream,
                          const std::vector<Eigen::Isometry3d>& X_WL,
                          const std::vector<Eigen::Vector3d>* p_W_pads = nullptr);

/// As PadLevers, with each finger's lever the force-weighted mean over the
/// contacts it senses (sensed[i]: link, point, normal into the object,
/// normal force as the weight) of ratio * n_W . (a_W x (p_W - p_WJ)) over
/// the finger's driving joints upstream of the contact's link: the
/// Jacobian transpose at the contacts that carry the finger's force (a
/// finger touching with its proximal link gets no lever from its distal
/// DOF). A finger sensing nothing gets PadLevers' lever at its pad centre.
Eigen::MatrixXd SensedContactLevers(const hands::HandModel& hand,
                                    const std::vector<ControlledFinger>& fingers,
                                    const BreakawayState& breakaway,
                                    const std::vector<std::vector<bool>>& downstream,
                                    const std::vector<Eigen::Isometry3d>& X_WL,
                                    const std::vector<std::vector<HandContact>>& sensed);

}  // namespace graspx::dynamics
