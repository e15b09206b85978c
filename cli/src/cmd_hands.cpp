// Commands `hands` (list hands, their DOFs and grasp types) and `map` (human
// grasp -> robot grasp type, the seed's Table I).
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "graspx/cli/command.h"
#include "graspx/hands/grasp_mapping.h"
#include "graspx/hands/hand_model.h"
#include "graspx/hands/library.h"

namespace {

using nlohmann::json;
namespace gh = graspx::hands;

json HandJson(const gh::HandModel& hand) {
  json h;
  h["name"] = hand.name();
  h["dofs"] = hand.num_dofs();
  json dofs = json::array();
  for (const gh::Dof& dof : hand.dofs()) {
    json joints = json::array();
    for (const gh::Coupling& k : dof.joints)
      joints.push_back(
          {{"joint", hand.joint(k.joint).name}, {"ratio", k.ratio}, {"offset", k.offset}});
    dofs.push_back({{"name", dof.name},
                    {"lower", dof.lower},
                    {"upper", dof.upper},
                    {"breakaway", dof.breakaway},
                    {"joints", joints}});
  }
  h["dof_names"] = json::array();
  for (const gh::Dof& dof : hand.dofs()) h["dof_names"].push_back(dof.name);
  h["dof_details"] = dofs;
  h["num_joints"] = hand.num_joints();
  h["num_links"] = hand.num_links();
  h["links"] = json::array();
  for (const gh::Link& link : hand.links()) h["links"].push_back(link.name);
  h["joints"] = json::array();
  for (const gh::Joint& joint : hand.joints())
    h["joints"].push_back({{"name", joint.name},
                           {"parent", hand.link(joint.parent_link).name},
                           {"child", hand.link(joint.child_link).name},
                           {"lower", joint.lower},
                           {"upper", joint.upper}});
  h["tactile_links"] = json::array();
  for (int l : hand.tactile_links()) h["tactile_links"].push_back(hand.link(l).name);
  h["grasp_types"] = json::array();
  for (const gh::GraspType& g : hand.grasp_types())
    h["grasp_types"].push_back(
        {{"name", g.name}, {"kind", gh::KindName(g.kind)}, {"description", g.description}});
  return h;
}

graspx::cli::Runner SetupHands(CLI::App& app) {
  struct Options {
    std::string hand;
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  app.add_option("--hand", opt->hand,
                 "show only this hand (built-in name or path to a .hand.json file)");
  app.add_flag("--json", opt->json, "print JSON");
  return [opt]() {
    json doc;
    doc["hands"] = json::array();
    if (opt->hand.empty()) {
      for (const std::string& name : gh::BuiltinHandNames())
        doc["hands"].push_back(HandJson(gh::BuiltinHand(name)));
    } else {
      doc["hands"].push_back(HandJson(gh::LoadHand(opt->hand)));
    }
    if (opt->json) {
      graspx::cli::PrintJson(doc);
      return 0;
    }
    std::printf("%-10s %4s  %s\n", "hand", "dofs", "grasp types");
    for (const json& h : doc["hands"]) {
      std::string types;
      for (const json& g : h["grasp_types"])
        types += (types.empty() ? "" : ", ") + g["name"].get<std::string>() + " (" +
                 g["kind"].get<std::string>() + ")";
      std::printf("%-10s %4d  %s\n", h["name"].get<std::string>().c_str(), h["dofs"].get<int>(),
                  types.c_str());
    }
    return 0;
  };
}

json MappingJson(const gh::MappedGrasp& m) {
  return {{"human", m.human}, {"hand", m.hand}, {"grasp", m.grasp}, {"kind", gh::KindName(m.kind)}};
}

graspx::cli::Runner SetupMap(CLI::App& app) {
  struct Options {
    std::string human;
    std::string hand;
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  app.add_option("--human", opt->human,
                 "human grasp (Table I name, case-insensitive, e.g. 'Large Diameter' or "
                 "large_diameter); omit for the whole table");
  app.add_option("--hand", opt->hand,
                 "robot hand (built-in name or .hand.json path); omit for both built-in hands");
  app.add_flag("--json", opt->json, "print JSON");
  return [opt]() {
    std::vector<std::string> humans;
    if (opt->human.empty()) {
      humans = gh::HumanGraspNames();
    } else {
      humans.push_back(gh::CanonicalHumanGrasp(opt->human));
    }
    std::vector<const gh::HandModel*> hands;
    gh::HandModel loaded;
    if (opt->hand.empty()) {
      for (const std::string& name : gh::BuiltinHandNames())
        hands.push_back(&gh::BuiltinHand(name));
    } else {
      loaded = gh::LoadHand(opt->hand);
      hands.push_back(&loaded);
    }
    std::vector<gh::MappedGrasp> rows;
    for (const std::string& human : humans)
      for (const gh::HandModel* hand : hands) rows.push_back(gh::MapHumanGrasp(human, *hand));
    if (opt->json) {
      if (rows.size() == 1) {
        graspx::cli::PrintJson(MappingJson(rows[0]));
      } else {
        json doc;
        if (humans.size() == 1) doc["human"] = humans[0];
        doc["mappings"] = json::array();
        for (const gh::MappedGrasp& m : rows) doc["mappings"].push_back(MappingJson(m));
        graspx::cli::PrintJson(doc);
      }
      return 0;
    }
    std::printf("%-20s %-10s %-18s %s\n", "human", "hand", "grasp", "kind");
    for (const gh::MappedGrasp& m : rows)
      std::printf("%-20s %-10s %-18s %s\n", m.human.c_str(), m.hand.c_str(), m.grasp.c_str(),
                  gh::KindName(m.kind).c_str());
    return 0;
  };
}

}  // namespace

GRASPX_REGISTER_COMMAND("hands", "list the robot hands, their DOFs and grasp types", SetupHands);
GRASPX_REGISTER_COMMAND("map", "map a human grasp (Table I) to a robot hand's grasp type",
                        SetupMap);
