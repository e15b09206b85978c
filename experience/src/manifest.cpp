#include "graspx/experience/manifest.h"

#include <algorithm>
#include <fstream>
#include <sstream>

#include "graspx/core/input_error.h"
#include "graspx/core/json_reader.h"

namespace graspx::experience {
namespace {

using core::InputError;

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

std::vector<BuildJob> JsonJobs(const std::string& text, const std::string& source,
                               const BuildJob& defaults) {
  const core::JsonDocument doc = core::JsonDocument::Parse(text, source);
  const core::JsonField root = doc.root();
  const core::JsonField list = root.IsObject() ? root.Get("builds") : root;
  list.Array();
  std::vector<BuildJob> jobs;
  for (std::size_t i = 0; i < list.Size(); ++i) {
    const core::JsonField e = list.At(i).Object();
    BuildJob job = defaults;
    job.object = e.Get("object").String();
    job.model = e.StringOr("model", job.model);
    job.units = e.StringOr("units", job.units);
    job.hand = e.Get("hand").String();
    job.grasp = e.StringOr("grasp", job.grasp);
    job.grid = e.StringOr("grid", job.grid);
    jobs.push_back(job);
  }
  return jobs;
}

/// The comma-separated cells of a line, trimmed; "a,b," has three cells (the
/// last one empty).
std::vector<std::string> CsvCells(const std::string& line) {
  std::vector<std::string> cells;
  std::size_t start = 0;
  for (std::size_t comma = line.find(','); comma != std::string::npos;
       comma = line.find(',', start)) {
    cells.push_back(Trim(line.substr(start, comma - start)));
    start = comma + 1;
  }
  cells.push_back(Trim(line.substr(start)));
  return cells;
}

void SetColumn(BuildJob* job, const std::string& column, const std::string& value) {
  if (column == "object") job->object = value;
  if (column == "model") job->model = value;
  if (column == "units") job->units = value;
  if (column == "hand") job->hand = value;
  if (column == "grasp") job->grasp = value;
  if (column == "grid") job->grid = value;
}

std::vector<BuildJob> CsvJobs(const std::string& text, const std::string& where,
                              const BuildJob& defaults) {
  static const std::vector<std::string> kColumns = {"object", "model", "units",
                                                    "hand",   "grasp", "grid"};
  std::stringstream lines(text);
  std::string line;
  std::vector<std::string> header;
  std::vector<BuildJob> jobs;
  for (int line_no = 1; std::getline(lines, line); ++line_no) {
    line = Trim(line);
    if (line.empty() || line[0] == '#') continue;
    const std::vector<std::string> cells = CsvCells(line);
    if (header.empty()) {
      header = cells;
      for (const std::string& c : header) {
        if (std::find(kColumns.begin(), kColumns.end(), c) == kColumns.end()) {
          throw InputError(where + ": unknown CSV column '" + c + "'");
        }
      }
      for (const char* need : {"object", "hand"}) {
        if (std::find(header.begin(), header.end(), need) == header.end()) {
          throw InputError(where + ": CSV header lacks column '" + need + "'");
        }
      }
      continue;
    }
    if (cells.size() != header.size()) {
      throw InputError(where + ": line " + std::to_string(line_no) + " has " +
                       std::to_string(cells.size()) + " cells, header has " +
                       std::to_string(header.size()));
    }
    BuildJob job = defaults;
    for (std::size_t c = 0; c < header.size(); ++c) SetColumn(&job, header[c], cells[c]);
    jobs.push_back(job);
  }
  return jobs;
}

}  // namespace

std::vector<BuildJob> ReadManifest(const std::filesystem::path& path, const std::string& units,
                                   const std::string& grid) {
  const std::string where = "manifest '" + path.string() + "'";
  std::ifstream f(path);
  if (!f) throw InputError(where + ": cannot open file");
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string text = ss.str();
  const std::string trimmed = Trim(text);
  if (trimmed.empty()) throw InputError(where + ": empty file");
  BuildJob defaults;
  defaults.units = units;
  defaults.grid = grid;
  const bool json = trimmed.front() == '{' || trimmed.front() == '[';
  std::vector<BuildJob> jobs =
      json ? JsonJobs(text, where, defaults) : CsvJobs(text, where, defaults);
  if (jobs.empty()) throw InputError(where + ": lists no builds");
  return jobs;
}

}  // namespace graspx::experience
