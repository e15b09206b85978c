// graspx export --db FILE [--format csv|json] [--output FILE]: dump table `grasps`.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "graspx/cli/command.h"
#include "graspx/core/atomic_file.h"
#include "graspx/core/input_error.h"
#include "graspx/database/experience_db.h"
#include "graspx/database/export.h"

namespace {

namespace db = graspx::database;

struct ExportArgs {
  std::string db;
  std::string format;
  std::string output;
  bool json = false;
  std::string object, model, hand, grasp, mode;
  bool force_closure_only = false;
};

std::optional<std::string> Opt(const std::string& s) {
  if (s.empty()) return std::nullopt;
  return s;
}

graspx::cli::Runner SetupExport(CLI::App& app) {
  auto args = std::make_shared<ExportArgs>();
  app.add_option("--db", args->db, "experience database (SQLite file)")->required();
  app.add_option("--format", args->format, "csv (default) or json");
  app.add_option("--output,-o", args->output,
                 "write the export to FILE (atomically) instead of stdout; stdout then gets a "
                 "summary");
  app.add_flag("--json", args->json, "same as --format json");
  app.add_option("--object", args->object, "only grasps of this object");
  app.add_option("--model", args->model, "only grasps of this object model");
  app.add_option("--hand", args->hand, "only grasps of this hand");
  app.add_option("--grasp", args->grasp, "only grasps of this grasp type");
  app.add_option("--mode", args->mode, "only kinematic or dynamic grasps");
  app.add_flag("--force-closure-only", args->force_closure_only, "only force-closure grasps");

  return [args]() -> int {
    db::ExportOptions options;
    options.format = args->format.empty()
                         ? (args->json ? db::ExportFormat::kJson : db::ExportFormat::kCsv)
                         : db::ParseExportFormat(args->format);
    if (args->json && options.format != db::ExportFormat::kJson) {
      throw graspx::core::InputError("--json conflicts with --format " + args->format);
    }
    options.filter.object = Opt(args->object);
    options.filter.model = Opt(args->model);
    options.filter.hand = Opt(args->hand);
    options.filter.grasp = Opt(args->grasp);
    options.filter.mode = Opt(args->mode);
    options.filter.force_closure_only = args->force_closure_only;
    const db::ExperienceDb database = db::ExperienceDb::Open(args->db, db::OpenMode::kReadOnly);

    if (args->output.empty()) {
      try {
        db::ExportGrasps(database, std::cout, options);
      } catch (const std::runtime_error&) {
        if (std::cout) throw;
        // stdout closed early (e.g. `graspx export ... | head`): not an internal error.
        std::cerr << "graspx: error: export: cannot write to stdout (closed pipe?)\n";
        return 1;
      }
      return 0;
    }
    // A failed export leaves no half-written file (and an existing one as it was).
    long long rows = 0;
    try {
      graspx::core::WriteFileAtomically(args->output, [&](std::ostream& out) {
        rows = db::ExportGrasps(database, out, options);
      });
    } catch (const graspx::core::InputError& e) {
      throw e.WithContext("--output");
    }
    const char* format = options.format == db::ExportFormat::kCsv ? "csv" : "json";
    if (args->json) {
      graspx::cli::PrintJson(
          {{"db", args->db}, {"output", args->output}, {"format", format}, {"rows", rows}});
    } else {
      std::cout << "exported " << rows << " grasps from " << args->db << " to " << args->output
                << " (" << format << ")\n";
    }
    return 0;
  };
}

}  // namespace

GRASPX_REGISTER_COMMAND("export", "dump the experience database (table grasps) as CSV or JSON",
                        SetupExport);
