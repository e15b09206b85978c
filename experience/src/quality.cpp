#include "graspx/experience/quality.h"

#include <cmath>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "graspx/core/input_error.h"

namespace graspx::experience {
namespace {

using core::InputError;
using core::JsonField;
using nlohmann::json;
namespace gp = graspx::planner;

/// N numbers, each named by its own index in errors.
template <int N>
Eigen::Matrix<double, N, 1> Vector(const JsonField& f) {
  if (!f.IsArray() || f.Size() != static_cast<std::size_t>(N)) {
    f.Fail("expected an array of " + std::to_string(N) + " numbers, got " +
           core::DescribeJson(f.value()));
  }
  Eigen::Matrix<double, N, 1> v;
  for (int k = 0; k < N; ++k) v[k] = f.At(k).Number();
  return v;
}

gp::Contact ReadContact(const JsonField& c, const std::optional<double>& set_mu,
                        const std::string& mu_field) {
  if (!c.IsObject()) c.Fail("expected an object with position and normal");
  gp::Contact contact;
  contact.p_OC = Vector<3>(c.Get("position"));
  contact.n_OC = Vector<3>(c.Get("normal"));
  if (!(contact.n_OC.norm() > 0)) c.Get("normal").Fail("zero vector");
  if (const auto mu = c.Find("mu")) {
    contact.mu = mu->NonNegativeNumber();
  } else if (set_mu) {
    contact.mu = *set_mu;
  } else {
    throw InputError(c.source() + ": " + mu_field +
                     ": missing (give the set's mu or each contact's mu)");
  }
  if (const auto link = c.Find("link")) contact.link = link->String();
  return contact;
}

gp::WrenchSpaceParams ReadParams(const JsonField& set) {
  gp::WrenchSpaceParams params;
  if (const auto m = set.Find("cone_edges"))
    params.cone_edges = static_cast<int>(m->Integer(3, 1000));
  if (const auto c = set.Find("center")) params.p_OCenter = Vector<3>(*c);
  if (const auto t = set.Find("torque_scale")) params.torque_scale = t->PositiveNumber();
  return params;
}

/// One set in contacts form or wrenches form -> its wrenches.
std::vector<gp::Vector6d> SetWrenches(const JsonField& set) {
  set.Object();
  if (const auto ws = set.Find("wrenches")) {
    ws->Array();
    std::vector<gp::Vector6d> out;
    for (std::size_t i = 0; i < ws->Size(); ++i) out.push_back(Vector<6>(ws->At(i)));
    return out;
  }
  if (!set.Has("contacts")) set.Fail("has neither \"contacts\" nor \"wrenches\"");
  const gp::WrenchSpaceParams params = ReadParams(set);
  std::optional<double> mu;
  if (const auto m = set.Find("mu")) mu = m->NonNegativeNumber();
  const std::string mu_field = set.path().empty() ? "mu" : set.path() + ".mu";
  const JsonField cs = set.Get("contacts").Array();
  std::vector<gp::Contact> contacts;
  for (std::size_t i = 0; i < cs.Size(); ++i)
    contacts.push_back(ReadContact(cs.At(i), mu, mu_field));
  try {
    return gp::ContactWrenches(contacts, params);
  } catch (const std::invalid_argument& e) {  // e.what() is "contacts[i].<field>: ..."
    throw InputError(set.source() + ": " + (set.path().empty() ? "" : set.path() + ".") + e.what());
  }
}

}  // namespace

gp::Metrics ParseMetricList(const std::string& text) {
  int mask = 0;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item == "epsilon_l1") {
      mask |= 1;
    } else if (item == "volume_l1") {
      mask |= 2;
    } else {
      throw InputError("--metrics: unknown metric '" + item + "' (expected epsilon_l1, volume_l1)");
    }
  }
  if (mask == 0) throw InputError("--metrics: no metric given");
  return static_cast<gp::Metrics>(mask);
}

gp::Method ParseMethod(const std::string& text) {
  if (text == "fast") return gp::Method::kFast;
  if (text == "qhull") return gp::Method::kQhull;
  throw InputError("--method: expected fast or qhull, got '" + text + "'");
}

std::vector<std::vector<gp::Vector6d>> ReadWrenchSets(const core::JsonDocument& doc, bool* batch) {
  const JsonField root = doc.root().Object();
  std::vector<std::vector<gp::Vector6d>> sets;
  *batch = root.Has("sets");
  if (!*batch) {
    sets.push_back(SetWrenches(root));
    return sets;
  }
  const JsonField s = root.Get("sets");
  if (!s.IsArray()) s.Fail("expected an array of sets");
  for (std::size_t i = 0; i < s.Size(); ++i) sets.push_back(SetWrenches(s.At(i)));
  return sets;
}

QualityReport EvaluateQuality(const core::JsonDocument& doc, const QualityRequest& request) {
  QualityReport report;
  report.metrics = ParseMetricList(request.metrics);
  const gp::Method method = ParseMethod(request.method);
  const auto sets = ReadWrenchSets(doc, &report.batch);
  for (const auto& w : sets) {
    report.wrenches.push_back(w.size());
    report.results.push_back(gp::EvaluateQuality(w, report.metrics, method));
  }
  return report;
}

QualityReport EvaluateQuality(const std::filesystem::path& input, const QualityRequest& request) {
  ParseMetricList(request.metrics);  // flag errors before file errors
  ParseMethod(request.method);
  return EvaluateQuality(core::JsonDocument::Load(input), request);
}

json ToJson(const QualityReport& report) {
  auto one = [](const gp::QualityResult& r, std::size_t num_wrenches) {
    json j;
    j["force_closure"] = r.force_closure;
    if (r.has_epsilon) j["epsilon_l1"] = r.epsilon_l1;
    if (r.has_volume) j["volume_l1"] = r.volume_l1;
    j["wrenches"] = num_wrenches;
    j["method"] = r.method == gp::Method::kFast ? "fast" : "qhull";
    return j;
  };
  if (!report.batch) return one(report.results.at(0), report.wrenches.at(0));
  json out;
  out["results"] = json::array();
  for (std::size_t i = 0; i < report.results.size(); ++i) {
    out["results"].push_back(one(report.results[i], report.wrenches[i]));
  }
  return out;
}

}  // namespace graspx::experience
