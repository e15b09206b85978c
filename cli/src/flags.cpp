#include "graspx/cli/flags.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include <CLI/CLI.hpp>

#include "graspx/cli/command.h"
#include "graspx/core/input_error.h"

namespace graspx::cli {

using core::InputError;

void AddObjectFlags(CLI::App& app, experience::ObjectArg* object, bool required,
                    const std::string& model_help) {
  auto* o = app.add_option("--object", object->object,
                           "built-in name, mesh file or object description JSON");
  if (required) o->required();
  app.add_option("--model", object->model, model_help);
  app.add_option("--units", object->units, "units of a mesh file: m (default) or mm");
}

void AddHandFlag(CLI::App& app, std::string* hand, bool required) {
  auto* o = app.add_option("--hand", *hand, "hand: barrett or robonaut (or a .hand.json)");
  if (required) o->required();
}

void AddGraspFlag(CLI::App& app, std::string* grasp, bool required, const std::string& help) {
  auto* o = app.add_option("--grasp", *grasp, help);
  if (required) o->required();
}

void AddDbFlag(CLI::App& app, std::string* db, const std::string& help) {
  app.add_option("--db", *db, help)->required();
}

void AddJsonFlag(CLI::App& app, bool* json, const std::string& help) {
  app.add_flag("--json", *json, help);
}

void AddThreadsFlag(CLI::App& app, int* threads) {
  app.add_option("--threads", *threads, "worker threads (default: all cores)");
}

void AddControllerFlag(CLI::App& app, std::string* controller) {
  app.add_option("--controller", *controller,
                 "with --dynamic: control law, graspx (default: the seed's law with graspx's "
                 "documented additions) or seed (the seed's pure P law)");
}

void AddStepFlag(CLI::App& app, double* step) {
  app.add_option("--step", *step,
                 "with --dynamic: simulation and control step (s) in [0.0001, 0.01], default "
                 "0.001; 0.0025 (GraspIt!'s) runs 2.5x faster, less accurately "
                 "(docs/dynamics.md)");
}

void AddContactFlags(CLI::App& app, double* tolerance, int* cone_edges) {
  app.add_option("--tolerance", *tolerance, "contact tolerance (m), default 1e-4");
  app.add_option("--cone-edges", *cone_edges, "friction pyramid edges, default 8");
}

std::vector<double> ParseNumbers(const std::string& flag, const std::string& text, int count,
                                 bool optional_extra) {
  std::vector<double> values;
  std::stringstream ss(text);
  std::string token;
  while (std::getline(ss, token, ',')) {
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(token, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    while (used < token.size() && std::isspace(static_cast<unsigned char>(token[used]))) ++used;
    if (token.empty() || used != token.size() || !std::isfinite(v)) {
      throw InputError(flag + " '" + text + "': '" + token + "' is not a finite number");
    }
    values.push_back(v);
  }
  if (!text.empty() && text.back() == ',') values.push_back(NAN);  // trailing comma
  const int n = static_cast<int>(values.size());
  if (count >= 0 && n != count && !(optional_extra && n == count + 1)) {
    throw InputError(flag + " '" + text + "': expected " + std::to_string(count) +
                     (optional_extra ? " or " + std::to_string(count + 1) : "") +
                     " comma-separated numbers");
  }
  for (double v : values) {
    if (!std::isfinite(v)) throw InputError(flag + " '" + text + "': empty value");
  }
  return values;
}

std::vector<double> ParseNumberList(const std::string& flag, const std::string& text) {
  if (text.empty()) throw InputError(flag + ": empty list");
  return ParseNumbers(flag, text, -1);
}

namespace {

void DrawProgress(const experience::Progress& p) {
  const int width = 30;
  const double frac = p.total > 0 ? static_cast<double>(p.done) / p.total : 1.0;
  const int filled = static_cast<int>(frac * width);
  const double rate = p.seconds > 0 ? p.done / p.seconds : 0.0;
  const double left = rate > 0 ? (p.total - p.done) / rate : 0.0;
  std::fprintf(stderr, "\r%-28s [%s%s] %5.1f%% %lld/%lld %7.0f grasps/s  %5.1fs left ",
               p.label.c_str(), std::string(filled, '#').c_str(),
               std::string(width - filled, ' ').c_str(), 100 * frac, p.done, p.total, rate, left);
  if (p.done >= p.total) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

}  // namespace

experience::Reporter CliReporter(bool progress) {
  experience::Reporter r;
  r.warn = [](const std::string& message) { Warn(message); };
  if (progress && StderrIsTerminal()) r.progress = DrawProgress;
  return r;
}

}  // namespace graspx::cli
