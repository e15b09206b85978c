// Commands `objects` (list the built-in objects) and `object-info` (geometry
// and mass properties of one object).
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

Runner SetupObjects(CLI::App& app) {
  auto json_flag = std::make_shared<bool>(false);
  AddJsonFlag(app, json_flag.get());
  return [json_flag]() {
    const experience::ObjectList list = experience::ListObjects();
    if (*json_flag) {
      PrintJson(experience::ToJson(list));
      return 0;
    }
    std::printf("%-16s %s\n", "object", "models");
    for (const auto& [name, models] : list.objects) {
      std::string text;
      for (const auto& m : models) text += (text.empty() ? "" : ", ") + m;
      std::printf("%-16s %s\n", name.c_str(), text.c_str());
    }
    return 0;
  };
}

void PrintObjectInfo(const objects::Object& o) {
  const objects::MassProperties& mp = o.mass_properties();
  const Eigen::Vector3d& c = mp.p_OScm;
  std::printf("name            %s\n", o.name().c_str());
  std::printf("model           %s\n", o.model().c_str());
  std::printf("material        %s\n", o.material().c_str());
  std::printf("triangles       %zu\n", o.surface().triangles.size());
  std::printf("primitives      %zu\n", o.primitives().size());
  std::printf("volume          %.6g m^3\n", mp.volume);
  std::printf("mass            %.6g kg\n", mp.mass);
  std::printf("density         %.6g kg/m^3\n", o.density());
  std::printf("center_of_mass  %.6f %.6f %.6f m\n", c.x(), c.y(), c.z());
  std::printf("inertia (COM)   %.4e %.4e %.4e kg m^2 (diagonal)\n", mp.I_SScm_O(0, 0),
              mp.I_SScm_O(1, 1), mp.I_SScm_O(2, 2));
  std::printf("max_radius      %.6f m\n", o.max_radius());
  std::printf("watertight      %s\n", o.watertight() ? "yes" : "no");
  std::printf("bbox_min        %.6f %.6f %.6f m\n", o.bbox_min().x(), o.bbox_min().y(),
              o.bbox_min().z());
  std::printf("bbox_max        %.6f %.6f %.6f m\n", o.bbox_max().x(), o.bbox_max().y(),
              o.bbox_max().z());
}

Runner SetupObjectInfo(CLI::App& app) {
  struct Options {
    experience::ObjectArg object;
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  AddObjectFlags(app, &opt->object, true, "model: full (default) or primitive");
  AddJsonFlag(app, &opt->json);
  return [opt]() {
    const experience::ObjectDescription d = experience::DescribeObject(opt->object, CliReporter());
    if (opt->json) {
      PrintJson(experience::ToJson(d));
    } else {
      PrintObjectInfo(d.object);
    }
    return 0;
  };
}

}  // namespace

GRASPX_REGISTER_COMMAND("objects", "list the built-in objects and their models", SetupObjects);
GRASPX_REGISTER_COMMAND("object-info", "geometry and mass properties of an object",
                        SetupObjectInfo);

}  // namespace graspx::cli
