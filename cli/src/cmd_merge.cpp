// graspx merge --db OUT IN1 IN2 ...: merge experience databases.
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "graspx/cli/command.h"
#include "graspx/database/experience_db.h"

namespace {

namespace db = graspx::database;

struct MergeArgs {
  std::string out;
  std::vector<std::string> inputs;
  bool json = false;
};

graspx::cli::Runner SetupMerge(CLI::App& app) {
  auto args = std::make_shared<MergeArgs>();
  app.add_option("--db", args->out, "output database (created if missing)")->required();
  app.add_option("inputs", args->inputs, "input databases")->required();
  app.add_flag("--json", args->json, "print the summary as JSON");

  return [args]() -> int {
    // Validate every input before touching OUT (which may not exist yet).
    std::vector<std::filesystem::path> inputs;
    std::vector<long long> input_rows;
    for (const auto& in : args->inputs) {
      const db::ExperienceDb src = db::ExperienceDb::Open(in, db::OpenMode::kReadOnly);
      input_rows.push_back(src.CountGrasps());
      inputs.emplace_back(in);
    }
    db::ExperienceDb out = db::ExperienceDb::Open(args->out, db::OpenMode::kReadWrite);
    const long long before = out.CountGrasps();
    const std::vector<int> added = out.MergeFrom(inputs);  // one transaction
    const long long after = out.CountGrasps();
    long long total = 0;
    nlohmann::json per_input = nlohmann::json::array();
    for (size_t i = 0; i < inputs.size(); ++i) {
      total += added[i];
      per_input.push_back(
          {{"file", args->inputs[i]}, {"rows", input_rows[i]}, {"added", added[i]}});
    }
    if (args->json) {
      graspx::cli::PrintJson({{"db", args->out},
                              {"inputs", per_input},
                              {"added", total},
                              {"rows_before", before},
                              {"rows", after}});
    } else {
      std::cout << std::left << std::setw(40) << "input" << std::right << std::setw(10) << "rows"
                << std::setw(10) << "added" << '\n';
      for (size_t i = 0; i < inputs.size(); ++i) {
        std::cout << std::left << std::setw(40) << args->inputs[i] << std::right << std::setw(10)
                  << input_rows[i] << std::setw(10) << added[i] << '\n';
      }
      std::cout << args->out << ": " << before << " -> " << after << " grasps (" << total
                << " added)\n";
    }
    return 0;
  };
}

}  // namespace

GRASPX_REGISTER_COMMAND("merge", "merge experience databases: graspx merge --db OUT IN1 IN2 ...",
                        SetupMerge);
