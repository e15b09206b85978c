// Streaming CSV / JSON export of table `grasps`.
#include "graspx/database/export.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ostream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "graspx/core/input_error.h"

namespace graspx::database {

namespace {

/// Shortest text that reads back as the same double ("" for NaN).
std::string Number(double v) {
  if (std::isnan(v)) return "";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  const auto result = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, result.ptr);
}

nlohmann::ordered_json JsonNumber(double v) {
  if (!std::isfinite(v)) return nullptr;
  return v;
}

struct PoseParts {
  Eigen::Vector3d p;
  Eigen::Quaterniond q;
};

PoseParts Split(const Eigen::Isometry3d& X) {
  return {X.translation(), Eigen::Quaterniond(Eigen::Matrix3d(X.linear())).normalized()};
}

nlohmann::ordered_json JointsObject(const GraspRecord& r) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const auto& [name, value] : r.joints) j[name] = JsonNumber(value);
  return j;
}

nlohmann::ordered_json ExtraJson(const GraspRecord& r) {
  if (r.extra_json.empty()) return nullptr;
  auto j = nlohmann::ordered_json::parse(r.extra_json, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return r.extra_json;  // not JSON: keep the text
  return j;
}

void WriteCsvRow(std::ostream& out, const std::vector<std::string>& fields) {
  for (size_t i = 0; i < fields.size(); ++i) {
    if (i) out << ',';
    out << CsvField(fields[i]);
  }
  out << "\r\n";
}

}  // namespace

ExportFormat ParseExportFormat(std::string_view text) {
  std::string lower(text);
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (lower == "csv") return ExportFormat::kCsv;
  if (lower == "json") return ExportFormat::kJson;
  throw core::InputError("--format: expected 'csv' or 'json', got '" + std::string(text) + "'");
}

const std::vector<std::string>& ExportColumns() {
  static const std::vector<std::string> columns = {
      "object",     "model",     "hand",       "grasp",       "mode",
      "i_theta",    "i_phi",     "i_psi",      "i_retract",   "theta",
      "phi",        "psi",       "retract",    "status",      "force_closure",
      "epsilon_l1", "volume_l1", "px",         "py",          "pz",
      "qw",         "qx",        "qy",         "qz",          "pre_px",
      "pre_py",     "pre_pz",    "pre_qw",     "pre_qx",      "pre_qy",
      "pre_qz",     "joints",    "n_contacts", "sim_seconds", "robustness",
      "extra"};
  return columns;
}

std::string CsvField(std::string_view text) {
  if (text.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(text);
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
  return out;
}

long long ExportGrasps(const ExperienceDb& db, std::ostream& out, const ExportOptions& options) {
  long long rows = 0;
  GraspFilter filter = options.filter;
  filter.with_contacts = true;  // n_contacts / contacts
  if (options.format == ExportFormat::kCsv) {
    WriteCsvRow(out, ExportColumns());
    std::vector<std::string> f;
    db.ForEachGrasp(filter, [&](const GraspRecord& r) {
      const PoseParts a = Split(r.X_OH);
      const PoseParts b = Split(r.X_OH_pregrasp);
      f = {r.key.object,
           r.key.model,
           r.key.hand,
           r.key.grasp,
           r.key.mode,
           std::to_string(r.key.i_theta),
           std::to_string(r.key.i_phi),
           std::to_string(r.key.i_psi),
           std::to_string(r.key.i_retract),
           Number(r.theta),
           Number(r.phi),
           Number(r.psi),
           Number(r.retract),
           r.status,
           r.force_closure ? "1" : "0",
           Number(r.epsilon_l1),
           Number(r.volume_l1),
           Number(a.p.x()),
           Number(a.p.y()),
           Number(a.p.z()),
           Number(a.q.w()),
           Number(a.q.x()),
           Number(a.q.y()),
           Number(a.q.z()),
           Number(b.p.x()),
           Number(b.p.y()),
           Number(b.p.z()),
           Number(b.q.w()),
           Number(b.q.x()),
           Number(b.q.y()),
           Number(b.q.z()),
           JointsObject(r).dump(),
           std::to_string(r.contacts.size()),
           Number(r.sim_seconds),
           r.robustness ? Number(*r.robustness) : std::string(),
           r.extra_json};
      WriteCsvRow(out, f);
      ++rows;
      if (!out) throw std::runtime_error("export: write failed");
    });
  } else {
    out << "{\"grasps\":[";
    db.ForEachGrasp(filter, [&](const GraspRecord& r) {
      const PoseParts a = Split(r.X_OH);
      const PoseParts b = Split(r.X_OH_pregrasp);
      nlohmann::ordered_json j;
      j["object"] = r.key.object;
      j["model"] = r.key.model;
      j["hand"] = r.key.hand;
      j["grasp"] = r.key.grasp;
      j["mode"] = r.key.mode;
      j["i_theta"] = r.key.i_theta;
      j["i_phi"] = r.key.i_phi;
      j["i_psi"] = r.key.i_psi;
      j["i_retract"] = r.key.i_retract;
      j["theta"] = r.theta;
      j["phi"] = r.phi;
      j["psi"] = r.psi;
      j["retract"] = r.retract;
      j["status"] = r.status;
      j["force_closure"] = r.force_closure;
      j["epsilon_l1"] = JsonNumber(r.epsilon_l1);
      j["volume_l1"] = JsonNumber(r.volume_l1);
      j["hand_pose"] = {{"position", {a.p.x(), a.p.y(), a.p.z()}},
                        {"quaternion", {a.q.w(), a.q.x(), a.q.y(), a.q.z()}}};
      j["pregrasp_pose"] = {{"position", {b.p.x(), b.p.y(), b.p.z()}},
                            {"quaternion", {b.q.w(), b.q.x(), b.q.y(), b.q.z()}}};
      j["joints"] = JointsObject(r);
      j["n_contacts"] = r.contacts.size();
      if (options.with_contacts) {
        nlohmann::ordered_json cs = nlohmann::ordered_json::array();
        for (const auto& c : r.contacts) {
          cs.push_back({{"link", c.link},
                        {"position", {c.p_OC.x(), c.p_OC.y(), c.p_OC.z()}},
                        {"normal", {c.n_OC.x(), c.n_OC.y(), c.n_OC.z()}},
                        {"mu", c.mu}});
        }
        j["contacts"] = std::move(cs);
      }
      j["sim_seconds"] = JsonNumber(r.sim_seconds);
      j["robustness"] = r.robustness ? JsonNumber(*r.robustness) : nlohmann::ordered_json();
      j["extra"] = ExtraJson(r);
      if (rows) out << ',';
      out << '\n' << j.dump();
      ++rows;
      if (!out) throw std::runtime_error("export: write failed");
    });
    out << "\n],\"count\":" << rows << "}\n";
  }
  out.flush();
  return rows;
}

}  // namespace graspx::database
