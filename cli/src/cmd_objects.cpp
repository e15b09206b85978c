// Commands `objects` (list the built-in objects) and `object-info` (geometry
// and mass properties of one object).
#include <cstdio>
#include <iostream>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "graspx/cli/command.h"
#include "graspx/objects/library.h"
#include "graspx/objects/object.h"

namespace {

using nlohmann::json;
namespace gx = graspx::objects;

json Vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

graspx::cli::Runner SetupObjects(CLI::App& app) {
  auto json_flag = std::make_shared<bool>(false);
  app.add_flag("--json", *json_flag, "print JSON");
  return [json_flag]() {
    json doc;
    doc["objects"] = json::array();
    for (const std::string& name : gx::BuiltinObjectNames()) {
      doc["objects"].push_back({{"name", name}, {"models", gx::BuiltinModels(name)}});
    }
    if (*json_flag) {
      graspx::cli::PrintJson(doc);
    } else {
      std::printf("%-16s %s\n", "object", "models");
      for (const auto& o : doc["objects"]) {
        std::string models;
        for (const auto& m : o["models"])
          models += (models.empty() ? "" : ", ") + m.get<std::string>();
        std::printf("%-16s %s\n", o["name"].get<std::string>().c_str(), models.c_str());
      }
    }
    return 0;
  };
}

graspx::cli::Runner SetupObjectInfo(CLI::App& app) {
  struct Options {
    std::string object;
    std::string model = "full";
    std::string units = "m";
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  app.add_option("--object", opt->object, "built-in name, mesh file or object description JSON")
      ->required();
  app.add_option("--model", opt->model, "model: full (default) or primitive");
  app.add_option("--units", opt->units, "units of a mesh file: m (default) or mm");
  app.add_flag("--json", opt->json, "print JSON");
  return [opt]() {
    double scale = 1.0;
    if (opt->units == "mm") {
      scale = 0.001;
    } else if (opt->units != "m") {
      throw std::invalid_argument("--units: expected m or mm, got '" + opt->units + "'");
    }
    const gx::Object o = gx::LoadObject(opt->object, opt->model, scale);
    for (const std::string& w : o.warnings()) graspx::cli::Warn(w);
    const gx::MassProperties& mp = o.mass_properties();
    json doc;
    doc["name"] = o.name();
    doc["model"] = o.model();
    doc["triangles"] = o.surface().triangles.size();
    doc["volume"] = mp.volume;
    doc["mass"] = mp.mass;
    doc["density"] = o.density();
    doc["material"] = o.material();
    doc["center_of_mass"] = Vec(mp.p_OScm);
    json inertia = json::array();
    for (int r = 0; r < 3; ++r) inertia.push_back(Vec(mp.I_SScm_O.row(r).transpose()));
    doc["inertia"] = inertia;
    doc["max_radius"] = o.max_radius();
    doc["watertight"] = o.watertight();
    doc["bbox_min"] = Vec(o.bbox_min());
    doc["bbox_max"] = Vec(o.bbox_max());
    doc["is_mesh"] = o.is_mesh();
    doc["primitives"] = o.primitives().size();
    doc["source_offset"] = Vec(o.X_FileO().translation());
    doc["warnings"] = o.warnings();
    if (opt->json) {
      graspx::cli::PrintJson(doc);
      return 0;
    }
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
    return 0;
  };
}

}  // namespace

GRASPX_REGISTER_COMMAND("objects", "list the built-in objects and their models", SetupObjects);
GRASPX_REGISTER_COMMAND("object-info", "geometry and mass properties of an object",
                        SetupObjectInfo);
