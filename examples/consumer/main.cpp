// Uses the installed graspx package: loads a built-in object and hand from
// the installed models, simulates one kinematic grasp and prints its status.
//   graspx_consumer [OBJECT [HAND [GRASP [THETA PHI PSI]]]]
// Defaults: rice_box barrett wrap, from the side (theta = pi/2, phi = pi/2,
// psi = 0). Exit 0 on success, 2 on bad input, 1 on an internal failure.
#include <cstdlib>
#include <iostream>
#include <numbers>
#include <stdexcept>
#include <string>

#include "graspx/core/input_error.h"
#include "graspx/hands/library.h"
#include "graspx/objects/library.h"
#include "graspx/planner/grasp_simulator.h"

int main(int argc, char** argv) {
  const std::string object_name = argc > 1 ? argv[1] : "rice_box";
  const std::string hand_name = argc > 2 ? argv[2] : "barrett";
  const std::string grasp = argc > 3 ? argv[3] : "wrap";
  graspx::planner::Approach approach;
  approach.theta = argc > 4 ? std::atof(argv[4]) : std::numbers::pi / 2;
  approach.phi = argc > 5 ? std::atof(argv[5]) : std::numbers::pi / 2;
  approach.psi = argc > 6 ? std::atof(argv[6]) : 0.0;
  try {
    const graspx::objects::Object object = graspx::objects::LoadObject(object_name);
    const graspx::hands::HandModel hand = graspx::hands::LoadHand(hand_name);
    const graspx::planner::GraspSimulator simulator(object, hand);
    const graspx::planner::GraspOutcome outcome = simulator.Simulate(grasp, approach);
    std::cout << "object " << object.name() << " hand " << hand_name << " grasp " << grasp
              << "\nstatus " << graspx::planner::StatusName(outcome.status) << "\ncontacts "
              << outcome.contacts.size() << "\nepsilon_l1 " << outcome.quality.epsilon_l1 << "\n";
  } catch (const graspx::core::InputError& e) {  // bad input: a name, a file, a value
    std::cerr << "graspx_consumer: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "graspx_consumer: internal error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
