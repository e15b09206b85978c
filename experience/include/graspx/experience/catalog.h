#pragma once
/// @file
/// The catalogue use cases: `graspx objects`, `object-info`, `hands` and
/// `map`, each a function of a request and a ToJson of its result giving the
/// command's --json document.
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "graspx/experience/inputs.h"
#include "graspx/experience/reporter.h"
#include "graspx/hands/grasp_mapping.h"
#include "graspx/hands/hand_model.h"
#include "graspx/objects/object.h"

namespace graspx::experience {

/// `graspx objects`: built-in object names and their models.
struct ObjectList {
  std::vector<std::pair<std::string, std::vector<std::string>>> objects;
};
ObjectList ListObjects();
/// {"objects": [{"name", "models"}]}.
nlohmann::json ToJson(const ObjectList& list);

/// `graspx object-info`: one loaded object.
struct ObjectDescription {
  objects::Object object;
};
/// @throws core::InputError naming the unknown object, model or bad file.
ObjectDescription DescribeObject(const ObjectArg& arg, const Reporter& reporter = {});
/// name, model, triangles, volume (m^3), mass (kg), density, material,
/// center_of_mass [3] (m, O), inertia [3][3] (kg m^2, about the centre of
/// mass, in O), max_radius (m), watertight, bbox_min/max [3], is_mesh,
/// primitives, source_offset, warnings.
nlohmann::json ToJson(const ObjectDescription& description);

/// `graspx hands`: the built-in hands, or one hand by name or file.
struct HandList {
  std::vector<hands::HandModel> hands;
};
/// @throws core::InputError for an unknown hand or a bad hand file.
HandList ListHands(const std::string& hand = "");
/// {"hands": [{name, dofs, dof_names, dof_details, num_joints, num_links,
/// links, joints, tactile_links, grasp_types: [{name, kind, description}]}]}.
nlohmann::json ToJson(const HandList& list);

/// `graspx map`: human grasp types (Table I) mapped to robot grasp types.
struct MapRequest {
  std::string human;  ///< one human grasp (any spelling), or "" for the whole table
  std::string hand;   ///< one hand (name or file), or "" for the built-in hands
};
struct MapResult {
  std::vector<std::string> humans;       ///< canonical names, in Table I order
  std::vector<hands::MappedGrasp> rows;  ///< human-major
};
/// @throws core::InputError for an unknown human grasp or hand.
MapResult MapGrasps(const MapRequest& request);
/// One row: {human, hand, grasp, kind}; several: {"human"?, "mappings": [...]}.
nlohmann::json ToJson(const MapResult& result);

}  // namespace graspx::experience
