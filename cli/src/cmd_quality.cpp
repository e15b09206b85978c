// Command `quality`: wrench-space quality (force closure, epsilon_l1,
// volume_l1) of contact sets or wrench sets read from a JSON file, as pinned in
// shared/reference/quality.md.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "graspx/cli/command.h"
#include "graspx/planner/quality.h"

namespace {

using nlohmann::json;
namespace gp = graspx::planner;

std::string Join(const std::string& prefix, const std::string& field) {
  return prefix.empty() ? field : prefix + "." + field;
}

[[noreturn]] void Bad(const std::string& field, const std::string& what) {
  throw std::invalid_argument(field + ": " + what);
}

double Number(const json& j, const std::string& field) {
  if (!j.is_number()) Bad(field, "expected a number, got " + std::string(j.type_name()));
  const double v = j.get<double>();
  if (!std::isfinite(v)) Bad(field, "not finite");
  return v;
}

template <int N>
Eigen::Matrix<double, N, 1> Vector(const json& j, const std::string& field) {
  if (!j.is_array() || j.size() != static_cast<size_t>(N)) {
    Bad(field, "expected an array of " + std::to_string(N) + " numbers");
  }
  Eigen::Matrix<double, N, 1> v;
  for (int k = 0; k < N; ++k) v[k] = Number(j[k], field + "[" + std::to_string(k) + "]");
  return v;
}

// One set in contacts form or wrenches form -> its wrenches.
std::vector<gp::Vector6d> SetWrenches(const json& set, const std::string& prefix) {
  const std::string where = prefix.empty() ? "input" : prefix;
  if (!set.is_object()) Bad(where, "expected an object");
  if (set.contains("wrenches")) {
    const json& ws = set["wrenches"];
    const std::string f = Join(prefix, "wrenches");
    if (!ws.is_array()) Bad(f, "expected an array of 6-vectors");
    std::vector<gp::Vector6d> out;
    for (size_t i = 0; i < ws.size(); ++i) {
      out.push_back(Vector<6>(ws[i], f + "[" + std::to_string(i) + "]"));
    }
    return out;
  }
  if (!set.contains("contacts")) Bad(where, "has neither \"contacts\" nor \"wrenches\"");
  gp::WrenchSpaceParams params;
  if (set.contains("cone_edges")) {
    const std::string f = Join(prefix, "cone_edges");
    const double m = Number(set["cone_edges"], f);
    if (m != std::floor(m) || m < 3 || m > 1000) Bad(f, "expected an integer in [3, 1000]");
    params.cone_edges = static_cast<int>(m);
  }
  if (set.contains("center")) params.p_OCenter = Vector<3>(set["center"], Join(prefix, "center"));
  if (set.contains("torque_scale")) {
    const std::string f = Join(prefix, "torque_scale");
    params.torque_scale = Number(set["torque_scale"], f);
    if (!(params.torque_scale > 0)) Bad(f, "must be > 0");
  }
  bool has_mu = false;
  double mu = 0.0;
  if (set.contains("mu")) {
    const std::string f = Join(prefix, "mu");
    mu = Number(set["mu"], f);
    if (mu < 0) Bad(f, "must be >= 0");
    has_mu = true;
  }
  const json& cs = set["contacts"];
  const std::string fc = Join(prefix, "contacts");
  if (!cs.is_array()) Bad(fc, "expected an array of contacts");
  std::vector<gp::Contact> contacts;
  for (size_t i = 0; i < cs.size(); ++i) {
    const std::string f = fc + "[" + std::to_string(i) + "]";
    const json& c = cs[i];
    if (!c.is_object()) Bad(f, "expected an object with position and normal");
    if (!c.contains("position")) Bad(f + ".position", "missing");
    if (!c.contains("normal")) Bad(f + ".normal", "missing");
    gp::Contact contact;
    contact.p_OC = Vector<3>(c["position"], f + ".position");
    contact.n_OC = Vector<3>(c["normal"], f + ".normal");
    if (!(contact.n_OC.norm() > 0)) Bad(f + ".normal", "zero vector");
    if (c.contains("mu")) {
      contact.mu = Number(c["mu"], f + ".mu");
      if (contact.mu < 0) Bad(f + ".mu", "must be >= 0");
    } else if (has_mu) {
      contact.mu = mu;
    } else {
      Bad(Join(prefix, "mu"), "missing (give the set's mu or each contact's mu)");
    }
    if (c.contains("link")) {
      if (!c["link"].is_string()) Bad(f + ".link", "expected a string");
      contact.link = c["link"].get<std::string>();
    }
    contacts.push_back(contact);
  }
  try {
    return gp::ContactWrenches(contacts, params);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(Join(prefix, e.what()));
  }
}

struct Options {
  std::string input;
  std::string metrics = "epsilon_l1,volume_l1";
  std::string method = "fast";
  bool json = false;
};

gp::Metrics ParseMetrics(const std::string& text) {
  int mask = 0;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item == "epsilon_l1") {
      mask |= 1;
    } else if (item == "volume_l1") {
      mask |= 2;
    } else {
      Bad("--metrics", "unknown metric '" + item + "' (expected epsilon_l1, volume_l1)");
    }
  }
  if (mask == 0) Bad("--metrics", "no metric given");
  return static_cast<gp::Metrics>(mask);
}

json ResultJson(const gp::QualityResult& r, size_t num_wrenches) {
  json j;
  j["force_closure"] = r.force_closure;
  if (r.has_epsilon) j["epsilon_l1"] = r.epsilon_l1;
  if (r.has_volume) j["volume_l1"] = r.volume_l1;
  j["wrenches"] = num_wrenches;
  j["method"] = r.method == gp::Method::kFast ? "fast" : "qhull";
  return j;
}

graspx::cli::Runner SetupQuality(CLI::App& app) {
  auto opt = std::make_shared<Options>();
  app.add_option("--input", opt->input,
                 "JSON file: one set (contacts or wrenches form) or {\"sets\": [...]}")
      ->required();
  app.add_option("--metrics", opt->metrics,
                 "comma-separated metrics: epsilon_l1, volume_l1 (default both)");
  app.add_option("--method", opt->method,
                 "epsilon_l1 algorithm: fast (expanding polytope, default) or qhull (full hull)");
  app.add_flag("--json", opt->json, "print one JSON document");
  return [opt]() -> int {
    const gp::Metrics metrics = ParseMetrics(opt->metrics);
    gp::Method method;
    if (opt->method == "fast") {
      method = gp::Method::kFast;
    } else if (opt->method == "qhull") {
      method = gp::Method::kQhull;
    } else {
      Bad("--method", "expected fast or qhull, got '" + opt->method + "'");
    }
    std::ifstream file(opt->input, std::ios::binary);
    if (!file) Bad(opt->input, "cannot read the input file");
    json doc;
    try {
      doc = json::parse(file);
    } catch (const json::exception& e) {  // syntax error or number overflow
      Bad(opt->input, std::string("invalid JSON: ") + e.what());
    }
    if (!doc.is_object()) Bad(opt->input, "expected a JSON object");
    // Parse (and validate) every set before computing anything.
    const bool batch = doc.contains("sets");
    std::vector<std::vector<gp::Vector6d>> sets;
    try {
      if (batch) {
        const json& s = doc["sets"];
        if (!s.is_array()) Bad("sets", "expected an array of sets");
        for (size_t i = 0; i < s.size(); ++i) {
          sets.push_back(SetWrenches(s[i], "sets[" + std::to_string(i) + "]"));
        }
      } else {
        sets.push_back(SetWrenches(doc, ""));
      }
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(opt->input + ": " + e.what());
    }
    std::vector<gp::QualityResult> results;
    for (const auto& w : sets) results.push_back(gp::EvaluateQuality(w, metrics, method));
    if (opt->json) {
      if (batch) {
        json out;
        out["results"] = json::array();
        for (size_t i = 0; i < sets.size(); ++i) {
          out["results"].push_back(ResultJson(results[i], sets[i].size()));
        }
        graspx::cli::PrintJson(out);
      } else {
        graspx::cli::PrintJson(ResultJson(results[0], sets[0].size()));
      }
      return 0;
    }
    const bool eps = (static_cast<int>(metrics) & 1) != 0;
    const bool vol = (static_cast<int>(metrics) & 2) != 0;
    std::printf("%-5s %-8s %-13s", "set", "wrenches", "force_closure");
    if (eps) std::printf(" %-22s", "epsilon_l1");
    if (vol) std::printf(" %-22s", "volume_l1");
    std::printf(" method\n");
    for (size_t i = 0; i < sets.size(); ++i) {
      const auto& r = results[i];
      std::printf("%-5zu %-8zu %-13s", i, sets[i].size(), r.force_closure ? "yes" : "no");
      if (eps) std::printf(" %-22.15g", r.epsilon_l1);
      if (vol) std::printf(" %-22.15g", r.volume_l1);
      std::printf(" %s\n", r.method == gp::Method::kFast ? "fast" : "qhull");
    }
    return 0;
  };
}

}  // namespace

GRASPX_REGISTER_COMMAND("quality",
                        "wrench-space quality (force closure, epsilon_l1, volume_l1) of contact "
                        "or wrench sets from a JSON file",
                        SetupQuality);
