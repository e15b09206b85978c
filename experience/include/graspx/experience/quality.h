#pragma once
/// @file
/// `graspx quality`: wrench-space quality (force closure, epsilon_l1,
/// volume_l1) of contact sets or wrench sets given as JSON (the format and
/// the metric are pinned in shared/reference/quality.md).
///
/// The input is one set, {"contacts": [...], "mu", "center", "torque_scale",
/// "cone_edges"} or {"wrenches": [[6] ...]}, or {"sets": [set, ...]}.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "graspx/core/json_reader.h"
#include "graspx/planner/quality.h"

namespace graspx::experience {

struct QualityRequest {
  std::string metrics = "epsilon_l1,volume_l1";  ///< comma-separated metric names
  std::string method = "fast";                   ///< epsilon_l1 algorithm: fast or qhull
};

struct QualityReport {
  bool batch = false;  ///< the input was {"sets": [...]}
  planner::Metrics metrics = planner::Metrics::kBoth;
  std::vector<std::size_t> wrenches;  ///< number of wrenches of each set
  std::vector<planner::QualityResult> results;
};

/// "epsilon_l1,volume_l1" -> Metrics. @throws core::InputError naming --metrics.
planner::Metrics ParseMetricList(const std::string& text);
/// "fast" or "qhull". @throws core::InputError naming --method.
planner::Method ParseMethod(const std::string& text);

/// The wrenches of every set of `doc` (one set or {"sets": [...]}); every set
/// is validated before anything is computed.
/// @throws core::InputError "<file>: <field>: <what>".
std::vector<std::vector<planner::Vector6d>> ReadWrenchSets(const core::JsonDocument& doc,
                                                           bool* batch);

/// Evaluates the sets of `doc`.
/// @throws core::InputError for a bad request or input.
QualityReport EvaluateQuality(const core::JsonDocument& doc, const QualityRequest& request);
/// Same for a JSON file.
QualityReport EvaluateQuality(const std::filesystem::path& input, const QualityRequest& request);

/// One set: {force_closure, epsilon_l1?, volume_l1?, wrenches, method};
/// a batch: {"results": [...]}.
nlohmann::json ToJson(const QualityReport& report);

}  // namespace graspx::experience
