#include "graspx/experience/catalog.h"

#include "graspx/experience/json_fields.h"
#include "graspx/hands/library.h"
#include "graspx/objects/library.h"

namespace graspx::experience {

using nlohmann::json;

ObjectList ListObjects() {
  ObjectList list;
  for (const std::string& name : objects::BuiltinObjectNames()) {
    list.objects.emplace_back(name, objects::BuiltinModels(name));
  }
  return list;
}

json ToJson(const ObjectList& list) {
  json doc;
  doc["objects"] = json::array();
  for (const auto& [name, models] : list.objects) {
    doc["objects"].push_back({{"name", name}, {"models", models}});
  }
  return doc;
}

ObjectDescription DescribeObject(const ObjectArg& arg, const Reporter& reporter) {
  return {LoadObject(arg, reporter)};
}

json ToJson(const ObjectDescription& description) {
  const objects::Object& o = description.object;
  const objects::MassProperties& mp = o.mass_properties();
  json doc;
  doc["name"] = o.name();
  doc["model"] = o.model();
  doc["triangles"] = o.surface().triangles.size();
  doc["volume"] = mp.volume;
  doc["mass"] = mp.mass;
  doc["density"] = o.density();
  doc["material"] = o.material();
  doc["center_of_mass"] = Vec3Json(mp.p_OScm);
  json inertia = json::array();
  for (int r = 0; r < 3; ++r) inertia.push_back(Vec3Json(mp.I_SScm_O.row(r).transpose()));
  doc["inertia"] = inertia;
  doc["max_radius"] = o.max_radius();
  doc["watertight"] = o.watertight();
  doc["bbox_min"] = Vec3Json(o.bbox_min());
  doc["bbox_max"] = Vec3Json(o.bbox_max());
  doc["is_mesh"] = o.is_mesh();
  doc["primitives"] = o.primitives().size();
  doc["source_offset"] = Vec3Json(o.X_FileO().translation());
  doc["warnings"] = o.warnings();
  return doc;
}

HandList ListHands(const std::string& hand) {
  HandList list;
  if (hand.empty()) {
    for (const std::string& name : hands::BuiltinHandNames()) {
      list.hands.push_back(hands::BuiltinHand(name));
    }
  } else {
    list.hands.push_back(hands::LoadHand(hand));
  }
  return list;
}

namespace {

json HandJson(const hands::HandModel& hand) {
  json h;
  h["name"] = hand.name();
  h["dofs"] = hand.num_dofs();
  json dofs = json::array();
  for (const hands::Dof& dof : hand.dofs()) {
    json joints = json::array();
    for (const hands::Coupling& k : dof.joints)
      joints.push_back(
          {{"joint", hand.joint(k.joint).name}, {"ratio", k.ratio}, {"offset", k.offset}});
    dofs.push_back({{"name", dof.name},
                    {"lower", dof.lower},
                    {"upper", dof.upper},
                    {"breakaway", dof.breakaway},
                    {"joints", joints}});
  }
  h["dof_names"] = json::array();
  for (const hands::Dof& dof : hand.dofs()) h["dof_names"].push_back(dof.name);
  h["dof_details"] = dofs;
  h["num_joints"] = hand.num_joints();
  h["num_links"] = hand.num_links();
  h["links"] = json::array();
  for (const hands::Link& link : hand.links()) h["links"].push_back(link.name);
  h["joints"] = json::array();
  for (const hands::Joint& joint : hand.joints())
    h["joints"].push_back({{"name", joint.name},
                           {"parent", hand.link(joint.parent_link).name},
                           {"child", hand.link(joint.child_link).name},
                           {"lower", joint.lower},
                           {"upper", joint.upper}});
  h["tactile_links"] = json::array();
  for (int l : hand.tactile_links()) h["tactile_links"].push_back(hand.link(l).name);
  h["grasp_types"] = json::array();
  for (const hands::GraspType& g : hand.grasp_types())
    h["grasp_types"].push_back(
        {{"name", g.name}, {"kind", hands::KindName(g.kind)}, {"description", g.description}});
  return h;
}

json MappingJson(const hands::MappedGrasp& m) {
  return {
      {"human", m.human}, {"hand", m.hand}, {"grasp", m.grasp}, {"kind", hands::KindName(m.kind)}};
}

}  // namespace

json ToJson(const HandList& list) {
  json doc;
  doc["hands"] = json::array();
  for (const hands::HandModel& hand : list.hands) doc["hands"].push_back(HandJson(hand));
  return doc;
}

MapResult MapGrasps(const MapRequest& request) {
  MapResult result;
  if (request.human.empty()) {
    result.humans = hands::HumanGraspNames();
  } else {
    result.humans.push_back(hands::CanonicalHumanGrasp(request.human));
  }
  const HandList hands = ListHands(request.hand);
  for (const std::string& human : result.humans) {
    for (const hands::HandModel& hand : hands.hands) {
      result.rows.push_back(hands::MapHumanGrasp(human, hand));
    }
  }
  return result;
}

json ToJson(const MapResult& result) {
  if (result.rows.size() == 1) return MappingJson(result.rows[0]);
  json doc;
  if (result.humans.size() == 1) doc["human"] = result.humans[0];
  doc["mappings"] = json::array();
  for (const hands::MappedGrasp& m : result.rows) doc["mappings"].push_back(MappingJson(m));
  return doc;
}

}  // namespace graspx::experience
