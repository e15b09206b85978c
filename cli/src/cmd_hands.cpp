// Commands `hands` (list hands, their DOFs and grasp types) and `map` (human
// grasp -> robot grasp type, the seed's Table I).
#include <cstdio>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "graspx/cli/command.h"
#include "graspx/cli/flags.h"
#include "graspx/experience/catalog.h"

namespace graspx::cli {
namespace {

Runner SetupHands(CLI::App& app) {
  struct Options {
    std::string hand;
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  app.add_option("--hand", opt->hand,
                 "show only this hand (built-in name or path to a .hand.json file)");
  AddJsonFlag(app, &opt->json);
  return [opt]() {
    const experience::HandList list = experience::ListHands(opt->hand);
    if (opt->json) {
      PrintJson(experience::ToJson(list));
      return 0;
    }
    std::printf("%-10s %4s  %s\n", "hand", "dofs", "grasp types");
    for (const hands::HandModel& h : list.hands) {
      std::string types;
      for (const hands::GraspType& g : h.grasp_types())
        types += (types.empty() ? "" : ", ") + g.name + " (" + hands::KindName(g.kind) + ")";
      std::printf("%-10s %4d  %s\n", h.name().c_str(), h.num_dofs(), types.c_str());
    }
    return 0;
  };
}

Runner SetupMap(CLI::App& app) {
  struct Options {
    experience::MapRequest request;
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  app.add_option("--human", opt->request.human,
                 "human grasp (Table I name, case-insensitive, e.g. 'Large Diameter' or "
                 "large_diameter); omit for the whole table");
  app.add_option("--hand", opt->request.hand,
                 "robot hand (built-in name or .hand.json path); omit for both built-in hands");
  AddJsonFlag(app, &opt->json);
  return [opt]() {
    const experience::MapResult result = experience::MapGrasps(opt->request);
    if (opt->json) {
      PrintJson(experience::ToJson(result));
      return 0;
    }
    std::printf("%-20s %-10s %-18s %s\n", "human", "hand", "grasp", "kind");
    for (const hands::MappedGrasp& m : result.rows)
      std::printf("%-20s %-10s %-18s %s\n", m.human.c_str(), m.hand.c_str(), m.grasp.c_str(),
                  hands::KindName(m.kind).c_str());
    return 0;
  };
}

}  // namespace

GRASPX_REGISTER_COMMAND("hands", "list the robot hands, their DOFs and grasp types", SetupHands);
GRASPX_REGISTER_COMMAND("map", "map a human grasp (Table I) to a robot hand's grasp type",
                        SetupMap);

}  // namespace graspx::cli
