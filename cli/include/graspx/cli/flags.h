#pragma once
/// @file
/// The flags several commands share, each defined once (name, help text,
/// default), and the parsing of comma-separated numbers.
#include <string>
#include <vector>

#include "graspx/experience/inputs.h"
#include "graspx/experience/reporter.h"

namespace CLI {
class App;
}

namespace graspx::cli {

/// --object, --model, --units (`required`: --object must be given).
void AddObjectFlags(CLI::App& app, experience::ObjectArg* object, bool required,
                    const std::string& model_help = "object model: full (default) or primitive");
/// --hand.
void AddHandFlag(CLI::App& app, std::string* hand, bool required);
/// --grasp (`help` names what else it accepts, e.g. 'all').
void AddGraspFlag(CLI::App& app, std::string* grasp, bool required,
                  const std::string& help = "grasp type of the hand (see graspx hands)");
/// --db.
void AddDbFlag(CLI::App& app, std::string* db, const std::string& help);
/// --json.
void AddJsonFlag(CLI::App& app, bool* json, const std::string& help = "print JSON");
/// --threads (0: all cores).
void AddThreadsFlag(CLI::App& app, int* threads);
/// --controller (with --dynamic: graspx or seed).
void AddControllerFlag(CLI::App& app, std::string* controller);

/// --step SECONDS (with --dynamic: the simulation and control step).
void AddStepFlag(CLI::App& app, double* step);
/// --tolerance (contact tolerance, m) and --cone-edges.
void AddContactFlags(CLI::App& app, double* tolerance, int* cone_edges);

/// Parses "a,b,c" into exactly `count` finite numbers (or, when
/// `optional_extra` is true, count or count + 1 numbers).
/// @throws core::InputError naming `flag` and the value at fault.
std::vector<double> ParseNumbers(const std::string& flag, const std::string& text, int count,
                                 bool optional_extra = false);
/// Parses a comma-separated list of any length (>= 1) of finite numbers.
std::vector<double> ParseNumberList(const std::string& flag, const std::string& text);

/// Warnings as `graspx: warning: ...`; with `progress`, a progress bar on
/// stderr (when it is a terminal).
experience::Reporter CliReporter(bool progress = false);

}  // namespace graspx::cli
