#pragma once
/// @file
/// Export of table `grasps` as CSV or JSON, streaming (constant memory).

#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

#include "graspx/database/experience_db.h"

namespace graspx::database {

enum class ExportFormat { kCsv, kJson };

/// "csv" or "json" (case-insensitive).
/// @throws core::InputError naming the value otherwise.
ExportFormat ParseExportFormat(std::string_view text);

struct ExportOptions {
  ExportFormat format = ExportFormat::kCsv;
  /// Rows to export; default: all, in key order.
  GraspFilter filter = [] {
    GraspFilter f;
    f.order_by = "key";
    return f;
  }();
  /// JSON only: include each grasp's `contacts` array.
  bool with_contacts = true;
};

/// Column names of the CSV export (and keys of each JSON row), in order:
/// object, model, hand, grasp, mode, i_theta, i_phi, i_psi, i_retract, theta,
/// phi, psi, retract, status, force_closure, epsilon_l1, volume_l1, px, py,
/// pz, qw, qx, qy, qz (final pose X_OH), pre_px ... pre_qz (X_OH_pregrasp),
/// joints (JSON text), n_contacts, sim_seconds, robustness (empty = NULL),
/// extra (JSON text).
const std::vector<std::string>& ExportColumns();

/// Quotes one CSV field per RFC 4180 (double quotes around fields containing
/// a comma, quote, CR or LF; quotes doubled).
std::string CsvField(std::string_view text);

/// Writes the selected grasps to `out`: CSV with a header row, or JSON
/// `{"grasps":[{...}, ...]}` (NaN qualities and NULL robustness as null).
/// @returns the number of grasp rows written.
long long ExportGrasps(const ExperienceDb& db, std::ostream& out,
                       const ExportOptions& options = {});

}  // namespace graspx::database
