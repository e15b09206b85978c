// Command `quality`: wrench-space quality (force closure, epsilon_l1,
// volume_l1) of contact sets or wrench sets read from a JSON file, as pinned in
// shared/reference/quality.md; see experience/quality.h.
#include <cstdio>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "graspx/cli/command.h"
#include "graspx/cli/flags.h"
#include "graspx/experience/quality.h"

namespace graspx::cli {
namespace {

namespace gp = graspx::planner;

void PrintQuality(const experience::QualityReport& report) {
  const bool eps = (static_cast<int>(report.metrics) & 1) != 0;
  const bool vol = (static_cast<int>(report.metrics) & 2) != 0;
  std::printf("%-5s %-8s %-13s", "set", "wrenches", "force_closure");
  if (eps) std::printf(" %-22s", "epsilon_l1");
  if (vol) std::printf(" %-22s", "volume_l1");
  std::printf(" method\n");
  for (size_t i = 0; i < report.results.size(); ++i) {
    const auto& r = report.results[i];
    std::printf("%-5zu %-8zu %-13s", i, report.wrenches[i], r.force_closure ? "yes" : "no");
    if (eps) std::printf(" %-22.15g", r.epsilon_l1);
    if (vol) std::printf(" %-22.15g", r.volume_l1);
    std::printf(" %s\n", r.method == gp::Method::kFast ? "fast" : "qhull");
  }
}

Runner SetupQuality(CLI::App& app) {
  struct Options {
    std::string input;
    experience::QualityRequest request;
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  app.add_option("--input", opt->input,
                 "JSON file: one set (contacts or wrenches form) or {\"sets\": [...]}")
      ->required();
  app.add_option("--metrics", opt->request.metrics,
                 "comma-separated metrics: epsilon_l1, volume_l1 (default both)");
  app.add_option("--method", opt->request.method,
                 "epsilon_l1 algorithm: fast (expanding polytope, default) or qhull (full hull)");
  AddJsonFlag(app, &opt->json, "print one JSON document");
  return [opt]() -> int {
    const experience::QualityReport report =
        experience::EvaluateQuality(std::filesystem::path(opt->input), opt->request);
    if (opt->json) {
      PrintJson(experience::ToJson(report));
    } else {
      PrintQuality(report);
    }
    return 0;
  };
}

}  // namespace

GRASPX_REGISTER_COMMAND("quality",
                        "wrench-space quality (force closure, epsilon_l1, volume_l1) of contact "
                        "or wrench sets from a JSON file",
                        SetupQuality);

}  // namespace graspx::cli
