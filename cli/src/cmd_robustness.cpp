// Command `robustness`: success rate of the best stored grasps of an object x
// hand x grasp type under simulated pose-estimation errors (the seed's
// section VII-B), optionally with each grasp's rotation error tolerance
// (Table II). Conventions: graspx/planner/robustness.h and docs/robustness.md.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "graspx/cli/command.h"
#include "graspx/cli/common.h"
#include "graspx/database/experience_db.h"
#include "graspx/dynamics/execute.h"
#include "graspx/hands/library.h"
#include "graspx/planner/grasp_simulator.h"
#include "graspx/planner/robustness.h"

namespace graspx::cli {
namespace {

using nlohmann::json;

constexpr double kPi = 3.14159265358979323846;

struct RobustnessArgs {
  std::string db;
  std::string object;
  std::string model = "full";
  std::string execute_model;
  std::string units = "m";
  std::string hand;
  std::string grasp;
  int top = 50;
  std::string errors = "0,0.01,0.02,0.03,0.04";
  int trials = 50;
  bool rotations = false;
  double rotation_step = kPi / 180;
  double max_rotation = kPi;
  long long seed = 1;
  int threads = 0;
  std::string csv;
  std::string svg;
  bool no_store = false;
  bool dynamic = false;
  std::string controller = "graspx";
  bool lift = false;
  bool details = false;
  bool json = false;
};

/// "a,b,c" -> numbers; every value finite and >= 0 (metres).
std::vector<double> ParseErrors(const std::string& text) {
  if (text.empty()) throw std::invalid_argument("--errors: empty list");
  std::vector<double> values;
  std::stringstream ss(text);
  std::string token;
  int count = 0;
  while (std::getline(ss, token, ',')) ++count;
  if (!text.empty() && text.back() == ',') ++count;  // trailing empty value
  values = ParseNumbers("--errors", text, count);
  for (double v : values) {
    if (v < 0) {
      throw std::invalid_argument("--errors '" + text + "': error length " + std::to_string(v) +
                                  " m is negative");
    }
    if (v > 10) {
      throw std::invalid_argument("--errors '" + text + "': error length " + std::to_string(v) +
                                  " m is larger than 10 m");
    }
  }
  return values;
}

/// Writes `text` to `path` through a temporary file in the same directory and
/// a rename, so the file is either complete or untouched.
void WriteFileAtomically(const std::string& flag, const std::filesystem::path& path,
                         const std::string& text) {
  const std::filesystem::path dir = path.parent_path().empty() ? "." : path.parent_path();
  if (!std::filesystem::is_directory(dir)) {
    throw std::invalid_argument(flag + " '" + path.string() + "': directory '" + dir.string() +
                                "' does not exist");
  }
  if (std::filesystem::is_directory(path)) {
    throw std::invalid_argument(flag + " '" + path.string() + "' is a directory");
  }
  const std::filesystem::path tmp =
      dir / (".graspx_tmp_" + std::to_string(::getpid()) + "_" + path.filename().string());
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw std::invalid_argument(flag + " '" + path.string() + "': cannot write");
    f << text;
    f.flush();
    if (!f) {
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      throw std::invalid_argument(flag + " '" + path.string() + "': write failed");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw std::invalid_argument(flag + " '" + path.string() + "': cannot rename into place");
  }
}

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.10g", v);
  return buf;
}

std::string XmlEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

/// One line of the chart: success rate per error level.
struct Series {
  std::string label;
  std::vector<planner::LevelResult> levels;
};

/// A self-contained SVG line chart of success rate (0..1) against the
/// translation error (m), one polyline with markers per series.
std::string SuccessRateSvg(const std::string& title, const std::vector<Series>& series) {
  const double W = 560, H = 360, left = 64, right = 24, top = 40, bottom = 56;
  const double pw = W - left - right, ph = H - top - bottom;
  double x_max = 0;
  for (const auto& s : series) {
    for (const auto& l : s.levels) x_max = std::max(x_max, l.error);
  }
  // A "nice" axis end: 1, 2 or 5 times a power of ten, at least the largest error.
  double x_end = 0.01;
  if (x_max > 0) {
    const double p = std::pow(10.0, std::floor(std::log10(x_max)));
    for (double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
      if (m * p >= x_max * (1 - 1e-12)) {
        x_end = m * p;
        break;
      }
    }
  }
  auto X = [&](double e) { return left + pw * e / x_end; };
  auto Y = [&](double r) { return top + ph * (1.0 - r); };
  static const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd"};
  std::ostringstream o;
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H
    << "\" viewBox=\"0 0 " << W << " " << H << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
    << "<rect x=\"0\" y=\"0\" width=\"" << W << "\" height=\"" << H << "\" fill=\"white\"/>\n"
    << "<text x=\"" << W / 2 << "\" y=\"22\" text-anchor=\"middle\" font-size=\"14\">"
    << XmlEscape(title) << "</text>\n";
  // Grid lines and tick labels.
  for (int i = 0; i <= 4; ++i) {
    const double r = i / 4.0;
    o << "<line x1=\"" << left << "\" y1=\"" << Y(r) << "\" x2=\"" << left + pw << "\" y2=\""
      << Y(r) << "\" stroke=\"#dddddd\"/>\n"
      << "<text x=\"" << left - 6 << "\" y=\"" << Y(r) + 4 << "\" text-anchor=\"end\">" << Num(r)
      << "</text>\n";
  }
  for (int i = 0; i <= 5; ++i) {
    const double e = x_end * i / 5.0;
    o << "<line x1=\"" << X(e) << "\" y1=\"" << top << "\" x2=\"" << X(e) << "\" y2=\"" << top + ph
      << "\" stroke=\"#eeeeee\"/>\n"
      << "<text x=\"" << X(e) << "\" y=\"" << top + ph + 16 << "\" text-anchor=\"middle\">"
      << Num(std::round(e * 1e6) / 1e6) << "</text>\n";
  }
  // Axes and labels.
  o << "<line x1=\"" << left << "\" y1=\"" << top + ph << "\" x2=\"" << left + pw << "\" y2=\""
    << top + ph << "\" stroke=\"black\"/>\n"
    << "<line x1=\"" << left << "\" y1=\"" << top << "\" x2=\"" << left << "\" y2=\"" << top + ph
    << "\" stroke=\"black\"/>\n"
    << "<text x=\"" << left + pw / 2 << "\" y=\"" << H - 14
    << "\" text-anchor=\"middle\">translation error of the object pose (m)</text>\n"
    << "<text x=\"16\" y=\"" << top + ph / 2
    << "\" text-anchor=\"middle\" transform=\"rotate(-90 16 " << top + ph / 2
    << ")\">success rate (force closure)</text>\n";
  for (std::size_t s = 0; s < series.size(); ++s) {
    const char* colour = kColours[s % 5];
    std::vector<planner::LevelResult> pts = series[s].levels;
    std::stable_sort(pts.begin(), pts.end(),
                     [](const auto& a, const auto& b) { return a.error < b.error; });
    o << "<polyline class=\"series\" fill=\"none\" stroke=\"" << colour
      << "\" stroke-width=\"2\" points=\"";
    for (std::size_t i = 0; i < pts.size(); ++i) {
      o << (i ? " " : "") << X(pts[i].error) << "," << Y(pts[i].success_rate);
    }
    o << "\"/>\n";
    for (const auto& p : pts) {
      o << "<circle cx=\"" << X(p.error) << "\" cy=\"" << Y(p.success_rate)
        << "\" r=\"3.5\" fill=\"" << colour << "\"><title>error " << Num(p.error)
        << " m: " << p.successes << "/" << p.trials << "</title></circle>\n";
    }
    // Legend in the lower left corner, below curves that start high.
    const double ly = top + ph - 10 - 16.0 * (series.size() - 1 - s);
    o << "<line x1=\"" << left + 10 << "\" y1=\"" << ly - 4 << "\" x2=\"" << left + 30 << "\" y2=\""
      << ly - 4 << "\" stroke=\"" << colour << "\" stroke-width=\"2\"/>\n"
      << "<text x=\"" << left + 36 << "\" y=\"" << ly << "\">" << XmlEscape(series[s].label)
      << "</text>\n";
  }
  o << "</svg>\n";
  return o.str();
}

Runner SetupRobustness(CLI::App& app) {
  auto opt = std::make_shared<RobustnessArgs>();
  app.add_option("--db", opt->db, "experience database (SQLite file) holding the grasps")
      ->required();
  app.add_option("--object", opt->object, "built-in name, mesh file or object description JSON")
      ->required();
  app.add_option("--model", opt->model, "object model the grasps were planned on (default full)");
  app.add_option("--execute-model", opt->execute_model,
                 "object model the grasps are executed on (default: --model), e.g. plan on "
                 "primitive and execute on full");
  app.add_option("--units", opt->units, "units of a mesh file: m (default) or mm");
  app.add_option("--hand", opt->hand, "hand: barrett or robonaut (or a .hand.json)")->required();
  app.add_option("--grasp", opt->grasp, "grasp type of the hand (see graspx hands)")->required();
  app.add_option("--top", opt->top,
                 "test the K best stored force-closure grasps (default 50; epsilon_l1 ranks power "
                 "grasps, volume_l1 precision grasps)");
  app.add_option("--errors", opt->errors,
                 "translation error lengths (m), comma-separated (default 0,0.01,0.02,0.03,0.04)");
  app.add_option("--trials", opt->trials,
                 "trials per error level, round-robin over the tested grasps (default 50)");
  app.add_flag("--rotations", opt->rotations,
               "also find each grasp's rotation error tolerance (rad)");
  app.add_option("--rotation-step", opt->rotation_step,
                 "yaw error step of the rotation search (rad, default pi/180)");
  app.add_option("--max-rotation", opt->max_rotation, "largest yaw error tried (rad, default pi)");
  app.add_option("--seed", opt->seed, "seed of the random error directions (default 1)");
  app.add_option("--threads", opt->threads, "worker threads (default: all cores)");
  app.add_option("--csv", opt->csv, "write the levels and per-grasp results as CSV");
  app.add_option("--svg", opt->svg, "write a chart of success rate against error as SVG");
  app.add_flag("--dynamic", opt->dynamic,
               "execute every trial with the Bullet dynamics and the tactile grasp controller "
               "(success: force closure after the settle time)");
  app.add_flag("--lift", opt->lift,
               "with --dynamic: success also needs the object to rise with the lifted hand");
  app.add_option("--controller", opt->controller,
                 "with --dynamic: control law, graspx (default: the seed's law with graspx's "
                 "documented additions) or seed (the seed's pure P law)");
  app.add_flag("--no-store", opt->no_store,
               "do not store each tested grasp's success rate in the database's robustness column");
  app.add_flag("--details", opt->details,
               "JSON: also list every trial (level, grasp rank, direction, offset, status)");
  app.add_flag("--json", opt->json, "print JSON");
  return [opt]() -> int {
    // --- Validate the arguments before any work. -------------------------
    const std::vector<double> errors = ParseErrors(opt->errors);
    if (opt->trials < 1 || opt->trials > 1000000) {
      throw std::invalid_argument("--trials " + std::to_string(opt->trials) +
                                  ": must be in 1..1000000");
    }
    if (opt->top < 1 || opt->top > 100000) {
      throw std::invalid_argument("--top " + std::to_string(opt->top) + ": must be in 1..100000");
    }
    if (opt->threads < 0 || opt->threads > 1024) {
      throw std::invalid_argument("--threads " + std::to_string(opt->threads) +
                                  ": must be in 0..1024");
    }
    if (opt->seed < 0) {
      throw std::invalid_argument("--seed " + std::to_string(opt->seed) + ": must be >= 0");
    }
    if (!(opt->max_rotation > 0) || opt->max_rotation > kPi + 1e-9) {
      throw std::invalid_argument("--max-rotation " + Num(opt->max_rotation) +
                                  ": must be in (0, pi] rad");
    }
    if (!(opt->rotation_step > 0) || opt->rotation_step > opt->max_rotation) {
      throw std::invalid_argument("--rotation-step " + Num(opt->rotation_step) +
                                  ": must be in (0, --max-rotation] rad");
    }
    if (opt->lift && !opt->dynamic) throw std::invalid_argument("--lift needs --dynamic");
    if (opt->controller != "seed" && opt->controller != "graspx")
      throw std::invalid_argument("--controller '" + opt->controller + "': must be seed or graspx");
    if (opt->controller != "graspx" && !opt->dynamic)
      throw std::invalid_argument("--controller needs --dynamic");
    for (const auto& [flag, path] :
         {std::pair<std::string, std::string>{"--csv", opt->csv}, {"--svg", opt->svg}}) {
      if (path.empty()) continue;
      const std::filesystem::path p(path), dir = p.parent_path().empty() ? "." : p.parent_path();
      if (!std::filesystem::is_directory(dir)) {
        throw std::invalid_argument(flag + " '" + path + "': directory '" + dir.string() +
                                    "' does not exist");
      }
      if (std::filesystem::is_directory(p)) {
        throw std::invalid_argument(flag + " '" + path + "' is a directory");
      }
    }
    if (opt->max_rotation / opt->rotation_step > 100000) {
      throw std::invalid_argument("--rotation-step " + Num(opt->rotation_step) +
                                  ": more than 100000 steps to --max-rotation");
    }
    if (static_cast<double>(opt->trials) * errors.size() > 1e7) {
      throw std::invalid_argument("--trials " + std::to_string(opt->trials) + " x " +
                                  std::to_string(errors.size()) +
                                  " error levels: more than 10 million trials");
    }
    if (!std::filesystem::exists(opt->db)) {
      throw std::invalid_argument("--db '" + opt->db + "': no such file");
    }
    const std::string execute_model = opt->execute_model.empty() ? opt->model : opt->execute_model;
    const objects::Object planned = LoadObjectArg(opt->object, opt->model, opt->units);
    const objects::Object executed = execute_model == opt->model
                                         ? planned
                                         : LoadObjectArg(opt->object, execute_model, opt->units);
    const hands::HandModel hand = hands::LoadHand(opt->hand);
    const hands::GraspType& grasp = hand.FindGraspType(opt->grasp);
    const bool precision = grasp.kind == hands::GraspType::Kind::kPrecision;
    const int threads = opt->threads > 0
                            ? opt->threads
                            : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));

    // --- Load the grasps. ---------------------------------------------------
    bool store = !opt->no_store;
    if (store && ::access(opt->db.c_str(), W_OK) != 0) {
      Warn("--db '" + opt->db +
           "' is not writable: the grasps' robustness is not stored (--no-store silences this)");
      store = false;
    }
    // A read-only open first: the database must exist and be a graspx
    // database (kReadWrite alone would create the schema in an empty file).
    if (store) database::ExperienceDb::Open(opt->db, database::OpenMode::kReadOnly);
    database::ExperienceDb db = database::ExperienceDb::Open(
        opt->db, store ? database::OpenMode::kReadWrite : database::OpenMode::kReadOnly);
    database::GraspFilter filter;
    filter.object = planned.name();
    filter.model = planned.model();
    filter.hand = hand.name();
    filter.grasp = grasp.name;
    filter.mode = "kinematic";
    filter.force_closure_only = true;
    filter.order_by = precision ? "volume_l1" : "epsilon_l1";
    filter.limit = opt->top;
    const std::vector<database::GraspRecord> records = db.LoadGrasps(filter);
    if (records.empty()) {
      throw std::invalid_argument(
          "--db '" + opt->db + "': no stored force-closure kinematic grasps for object '" +
          planned.name() + "' model '" + planned.model() + "', hand '" + hand.name() +
          "', grasp '" + grasp.name + "' (run graspx build first)");
    }
    // The simulation parameters of the build the grasps come from.
    planner::SimulationOptions so;
    so.power_metrics = so.precision_metrics = planner::Metrics::kEpsilon;  // closure only
    if (const auto build =
            db.FindBuild(planned.name(), planned.model(), hand.name(), grasp.name, "kinematic")) {
      if (build->cone_edges >= 3) so.cone_edges = build->cone_edges;
      if (!build->parameters_json.empty()) {
        const json p = json::parse(build->parameters_json, nullptr, false);
        if (p.is_object() && p.contains("contact_tolerance") &&
            p["contact_tolerance"].is_number()) {
          const double tol = p["contact_tolerance"].get<double>();
          if (tol > 0 && tol <= 0.01) so.contact_tolerance = tol;
        }
      }
    }
    std::vector<planner::RobustGrasp> tested;
    for (const auto& r : records) tested.push_back({r.X_OH_pregrasp, r.retract});

    // --- Sweep. ---------------------------------------------------------------
    planner::RobustnessOptions ro;
    ro.errors = errors;
    ro.trials = opt->trials;
    ro.seed = static_cast<std::uint64_t>(opt->seed);
    ro.threads = threads;
    ro.rotations = opt->rotations;
    ro.rotation_step = opt->rotation_step;
    ro.max_rotation = opt->max_rotation;
    const auto t0 = std::chrono::steady_clock::now();
    const planner::GraspSimulator sim(executed, hand, so);
    planner::GraspExecutor execute;
    if (opt->dynamic) {
      dynamics::DynamicOptions dopt;
      dopt.cone_edges = so.cone_edges;
      dopt.metrics = planner::Metrics::kEpsilon;  // closure only
      dopt.lift_test = opt->lift;
      dopt.controller = dynamics::ParseControlLaw(opt->controller);
      const bool lift = opt->lift;
      execute = [&executed, &hand, &grasp, &tested, dopt, lift](
                    int g, const Eigen::Isometry3d& X_OH_start) {
        const dynamics::DynamicOutcome out =
            dynamics::ExecuteGrasp(executed, hand, grasp, X_OH_start, tested[g].retract, dopt);
        planner::ExecutionResult r;
        r.success = out.force_closure && (!lift || out.lifted);
        r.status = planner::StatusName(out.status);
        if (out.force_closure && lift && !out.lifted) r.status = "dropped";
        return r;
      };
    } else {
      execute = planner::KinematicExecutor(sim, grasp, tested);
    }
    const planner::RobustnessReport report = planner::EvaluateRobustness(tested, execute, ro);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    // --- Store each tested grasp's overall success rate. ----------------------
    int stored = 0;
    if (store) {
      std::vector<std::pair<database::GraspKey, double>> values;
      for (std::size_t g = 0; g < records.size(); ++g) {
        if (report.grasps[g].trials > 0) {
          values.emplace_back(records[g].key, report.grasps[g].success_rate);
        }
      }
      stored = db.UpdateRobustness(values);
    }

    // --- Report. ----------------------------------------------------------------
    const std::string metric = precision ? "volume_l1" : "epsilon_l1";
    json doc;
    doc["object"] = planned.name();
    doc["model"] = planned.model();
    doc["execute_model"] = executed.model();
    doc["hand"] = hand.name();
    doc["grasp"] = grasp.name;
    doc["kind"] = hands::KindName(grasp.kind);
    doc["mode"] = opt->dynamic ? "dynamic" : "kinematic";
    if (opt->dynamic) doc["lift_test"] = opt->lift;
    doc["seed"] = opt->seed;
    doc["trials"] = opt->trials;
    doc["errors"] = errors;
    doc["tested_grasps"] = records.size();
    doc["metric"] = metric;
    json levels = json::array();
    for (const auto& l : report.levels) {
      levels.push_back({{"error", l.error},
                        {"trials", l.trials},
                        {"successes", l.successes},
                        {"success_rate", l.success_rate},
                        {"statuses", json::object()}});
    }
    // How the trials of each level ended (force_closure, table_collision, ...).
    for (const auto& t : report.trials) {
      json& counts = levels[t.level]["statuses"];
      counts[t.result.status] = counts.value(t.result.status, 0) + 1;
    }
    doc["levels"] = levels;
    if (opt->details) {
      json trials = json::array();
      for (const auto& t : report.trials) {
        trials.push_back({{"level", t.level},
                          {"error", errors[t.level]},
                          {"trial", t.trial},
                          {"rank", t.grasp},
                          {"direction", t.direction},
                          {"dx", t.error.dx},
                          {"dy", t.error.dy},
                          {"success", t.result.success},
                          {"status", t.result.status}});
      }
      doc["trial_details"] = trials;
    }
    json grasps = json::array();
    for (std::size_t g = 0; g < records.size(); ++g) {
      const auto& r = records[g];
      const auto& s = report.grasps[g];
      json e = {{"rank", g},
                {"i_theta", r.key.i_theta},
                {"i_phi", r.key.i_phi},
                {"i_psi", r.key.i_psi},
                {"i_retract", r.key.i_retract},
                {"theta", r.theta},
                {"phi", r.phi},
                {"psi", r.psi},
                {"retract", r.retract},
                {"quality", precision ? r.volume_l1 : r.epsilon_l1},
                {"trials", s.trials},
                {"successes", s.successes},
                {"success_rate", s.success_rate}};
      if (s.rotation_tested) {
        e["rotation_tolerance"] = s.rotation.tolerance;
        e["rotation_tolerance_positive"] = s.rotation.positive;
        e["rotation_tolerance_negative"] = s.rotation.negative;
        e["success_at_zero_rotation"] = s.rotation.success_at_zero;
      }
      grasps.push_back(e);
    }
    doc["grasps"] = grasps;
    int most_tolerant = 0;
    if (opt->rotations) {
      for (std::size_t g = 1; g < report.grasps.size(); ++g) {
        if (report.grasps[g].rotation.tolerance > report.grasps[most_tolerant].rotation.tolerance)
          most_tolerant = static_cast<int>(g);
      }
      // The best-ranked grasp is the one the robot would execute.
      doc["rotation_tolerance"] = report.grasps[0].rotation.tolerance;
      doc["rotation_tolerance_max"] = report.grasps[most_tolerant].rotation.tolerance;
      doc["rotation_tolerance_max_rank"] = most_tolerant;
      doc["rotation_step"] = opt->rotation_step;
      doc["max_rotation"] = opt->max_rotation;
    }
    doc["stored"] = stored;
    doc["threads"] = threads;
    doc["seconds"] = seconds;

    if (!opt->csv.empty()) {
      std::ostringstream c;
      c << "row,error,rank,i_theta,i_phi,i_psi,i_retract,trials,successes,success_rate,"
           "rotation_tolerance,rotation_tolerance_positive,rotation_tolerance_negative\n";
      for (const auto& l : report.levels) {
        c << "level," << Num(l.error) << ",,,,,," << l.trials << "," << l.successes << ","
          << Num(l.success_rate) << ",,,\n";
      }
      for (std::size_t g = 0; g < records.size(); ++g) {
        const auto& r = records[g];
        const auto& s = report.grasps[g];
        c << "grasp,," << g << "," << r.key.i_theta << "," << r.key.i_phi << "," << r.key.i_psi
          << "," << r.key.i_retract << "," << s.trials << "," << s.successes << ","
          << Num(s.success_rate) << ",";
        if (s.rotation_tested) {
          c << Num(s.rotation.tolerance) << "," << Num(s.rotation.positive) << ","
            << Num(s.rotation.negative);
        } else {
          c << ",,";
        }
        c << "\n";
      }
      WriteFileAtomically("--csv", opt->csv, c.str());
    }
    if (!opt->svg.empty()) {
      std::string label = planned.model();
      if (executed.model() != planned.model()) label += " -> " + executed.model();
      label += ", " + std::to_string(records.size()) + " grasps";
      const std::string title = planned.name() + ": " + hand.name() + " " + grasp.name +
                                (opt->dynamic ? " (dynamic), " : " (kinematic), ") +
                                std::to_string(opt->trials) + " trials per level";
      WriteFileAtomically("--svg", opt->svg, SuccessRateSvg(title, {{label, report.levels}}));
    }

    if (opt->json) {
      PrintJson(doc);
      return 0;
    }
    std::printf("%s %s%s with %s %s (%s, %s): %zu grasps tested, %d trials per level, seed %lld\n",
                planned.name().c_str(), planned.model().c_str(),
                executed.model() != planned.model()
                    ? (" (executed on " + executed.model() + ")").c_str()
                    : "",
                hand.name().c_str(), grasp.name.c_str(), hands::KindName(grasp.kind).c_str(),
                opt->dynamic ? "dynamic" : "kinematic", records.size(), opt->trials, opt->seed);
    std::printf("  %10s  %7s  %9s  %12s\n", "error (m)", "trials", "successes", "success rate");
    for (const auto& l : report.levels) {
      std::printf("  %10.4f  %7d  %9d  %12.3f\n", l.error, l.trials, l.successes, l.success_rate);
    }
    std::printf("  %-5s %7s %7s %7s %8s %11s %9s", "rank", "theta", "phi", "psi", "retract",
                metric.c_str(), "success");
    if (opt->rotations) std::printf(" %10s %10s %10s", "rot (rad)", "rot+", "rot-");
    std::printf("\n");
    for (std::size_t g = 0; g < records.size(); ++g) {
      const auto& r = records[g];
      const auto& s = report.grasps[g];
      std::printf("  %-5zu %7.4f %7.4f %7.4f %8.4f %11.5g %4d/%-4d", g, r.theta, r.phi, r.psi,
                  r.retract, precision ? r.volume_l1 : r.epsilon_l1, s.successes, s.trials);
      if (s.rotation_tested) {
        std::printf(" %10.4f %10.4f %10.4f", s.rotation.tolerance, s.rotation.positive,
                    s.rotation.negative);
      }
      std::printf("\n");
    }
    if (opt->rotations) {
      std::printf(
          "  rotation tolerance of the best grasp: %.4f rad (%.1f deg); most tolerant: "
          "rank %d, %.4f rad\n",
          report.grasps[0].rotation.tolerance, report.grasps[0].rotation.tolerance * 180 / kPi,
          most_tolerant, report.grasps[most_tolerant].rotation.tolerance);
    }
    std::printf(
        "  %.2f s on %d threads%s\n", seconds, threads,
        store ? (", robustness stored for " + std::to_string(stored) + " grasps").c_str() : "");
    return 0;
  };
}

GRASPX_REGISTER_COMMAND("robustness",
                        "success rate of stored grasps under object pose errors (and rotation "
                        "error tolerance)",
                        SetupRobustness);

}  // namespace
}  // namespace graspx::cli
