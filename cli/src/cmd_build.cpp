// Command `build`: sweep the approach grid of one object x hand x grasp type
// (or a manifest of them) and store every outcome in the experience database.
//
// Determinism: approaches are simulated in chunks by a pool of threads, and
// each chunk is written in grid order in one transaction, so the database
// holds the same rows in the same order whatever the thread count. Under
// mpirun, rank r of N simulates the approaches whose grid index is r mod N;
// the ranks write to the same file (SQLite serialises the transactions) and
// the rows are the same as one process writes.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#ifdef GRASPX_HAVE_MPI
#define OMPI_SKIP_MPICXX 1  // the C API only
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

#include "graspx/cli/command.h"
#include "graspx/cli/common.h"
#include "graspx/cli/experience.h"
#include "graspx/database/experience_db.h"
#include "graspx/dynamics/execute.h"
#include "graspx/hands/library.h"
#include "graspx/planner/grasp_simulator.h"
#include "graspx/planner/materials.h"

namespace graspx::cli {
namespace {

using nlohmann::json;

struct BuildOptions {
  std::string db;
  std::string object;
  std::string model = "full";
  std::string units = "m";
  std::string hand;
  std::string grasp;
  std::string grid;
  std::string manifest;
  int threads = 0;
  int batch = 512;
  double tolerance = 1e-4;
  int cone_edges = 8;
  std::string metrics = "auto";
  bool json = false;
  bool quiet = false;
  bool dynamic = false;
  std::string controller = "graspx";
};

/// One object x hand x grasp type to sweep.
struct BuildJob {
  std::string object_arg, model, units, hand_arg, grasp, grid;
};

/// MPI rank and size (1 process without mpirun).
struct Ranks {
  int rank = 0;
  int size = 1;
};

bool UnderMpirun() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"}) {
    if (const char* s = std::getenv(v)) {
      if (std::atoi(s) > 1 || std::string(v) == "PMIX_RANK") return true;
    }
  }
  return false;
}

class MpiSession {
 public:
  MpiSession() {
#ifdef GRASPX_HAVE_MPI
    if (UnderMpirun()) {
      int initialised = 0;
      MPI_Initialized(&initialised);
      if (!initialised) MPI_Init(nullptr, nullptr);
      active_ = true;
      MPI_Comm_rank(MPI_COMM_WORLD, &ranks_.rank);
      MPI_Comm_size(MPI_COMM_WORLD, &ranks_.size);
    }
#endif
  }
  ~MpiSession() {
#ifdef GRASPX_HAVE_MPI
    if (active_) MPI_Finalize();
#endif
  }
  const Ranks& ranks() const { return ranks_; }
  void Barrier() const {
#ifdef GRASPX_HAVE_MPI
    if (active_) MPI_Barrier(MPI_COMM_WORLD);
#endif
  }
  /// Sum of `value` over the ranks (on every rank).
  long long Sum(long long value) const {
#ifdef GRASPX_HAVE_MPI
    if (active_) {
      long long total = 0;
      MPI_Allreduce(&value, &total, 1, MPI_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
      return total;
    }
#endif
    return value;
  }
  double Max(double value) const {
#ifdef GRASPX_HAVE_MPI
    if (active_) {
      double m = 0;
      MPI_Allreduce(&value, &m, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
      return m;
    }
#endif
    return value;
  }

 private:
  Ranks ranks_;
  bool active_ = false;
};

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

std::vector<BuildJob> ReadManifest(const std::string& path, const BuildOptions& opt) {
  std::ifstream f(path);
  if (!f) throw std::invalid_argument("manifest '" + path + "': cannot open file");
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string text = ss.str();
  std::vector<BuildJob> jobs;
  const std::string trimmed = Trim(text);
  if (trimmed.empty()) throw std::invalid_argument("manifest '" + path + "': empty file");
  if (trimmed.front() == '{' || trimmed.front() == '[') {
    json doc;
    try {
      doc = json::parse(text);
    } catch (const json::exception& e) {
      throw std::invalid_argument("manifest '" + path + "': malformed JSON: " + e.what());
    }
    const json* list = &doc;
    if (doc.is_object()) {
      if (!doc.contains("builds")) {
        throw std::invalid_argument("manifest '" + path + "': expected a field 'builds'");
      }
      list = &doc["builds"];
    }
    if (!list->is_array())
      throw std::invalid_argument("manifest '" + path + "': 'builds' must be a list");
    for (std::size_t i = 0; i < list->size(); ++i) {
      const json& e = (*list)[i];
      const std::string where = "manifest '" + path + "': builds[" + std::to_string(i) + "]";
      if (!e.is_object()) throw std::invalid_argument(where + " must be an object");
      auto str = [&](const char* key, const std::string& fallback, bool required) {
        if (!e.contains(key)) {
          if (required) throw std::invalid_argument(where + "." + key + " is missing");
          return fallback;
        }
        if (!e[key].is_string())
          throw std::invalid_argument(where + "." + key + " must be a string");
        return e[key].get<std::string>();
      };
      jobs.push_back({str("object", "", true), str("model", "full", false),
                      str("units", opt.units, false), str("hand", "", true),
                      str("grasp", "all", false), str("grid", opt.grid, false)});
    }
  } else {
    std::stringstream lines(text);
    std::string line;
    std::vector<std::string> header;
    int line_no = 0;
    while (std::getline(lines, line)) {
      ++line_no;
      line = Trim(line);
      if (line.empty() || line[0] == '#') continue;
      std::vector<std::string> cells;
      std::stringstream ls(line);
      std::string cell;
      while (std::getline(ls, cell, ',')) cells.push_back(Trim(cell));
      if (header.empty()) {
        header = cells;
        for (const char* need : {"object", "hand"}) {
          if (std::find(header.begin(), header.end(), need) == header.end()) {
            throw std::invalid_argument("manifest '" + path + "': CSV header lacks column '" +
                                        need + "'");
          }
        }
        continue;
      }
      if (cells.size() != header.size()) {
        throw std::invalid_argument("manifest '" + path + "': line " + std::to_string(line_no) +
                                    " has " + std::to_string(cells.size()) + " cells, header has " +
                                    std::to_string(header.size()));
      }
      BuildJob job{"", "full", opt.units, "", "all", opt.grid};
      for (std::size_t c = 0; c < header.size(); ++c) {
        if (header[c] == "object")
          job.object_arg = cells[c];
        else if (header[c] == "model")
          job.model = cells[c];
        else if (header[c] == "units")
          job.units = cells[c];
        else if (header[c] == "hand")
          job.hand_arg = cells[c];
        else if (header[c] == "grasp")
          job.grasp = cells[c];
        else if (header[c] == "grid")
          job.grid = cells[c];
        else
          throw std::invalid_argument("manifest '" + path + "': unknown CSV column '" + header[c] +
                                      "'");
      }
      jobs.push_back(job);
    }
  }
  if (jobs.empty()) throw std::invalid_argument("manifest '" + path + "': lists no builds");
  return jobs;
}

std::string HashHex(const std::string& bytes) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string ObjectHash(const objects::Object& o) {
  const auto& m = o.surface();
  std::string bytes(reinterpret_cast<const char*>(m.vertices.data()),
                    m.vertices.size() * sizeof(Eigen::Vector3d));
  bytes.append(reinterpret_cast<const char*>(m.triangles.data()),
               m.triangles.size() * sizeof(Eigen::Vector3i));
  return HashHex(bytes);
}

void Progress(const std::string& label, long long done, long long total, double seconds) {
  const int width = 30;
  const double frac = total > 0 ? static_cast<double>(done) / total : 1.0;
  const int filled = static_cast<int>(frac * width);
  const double rate = seconds > 0 ? done / seconds : 0.0;
  const double left = rate > 0 ? (total - done) / rate : 0.0;
  std::fprintf(stderr, "\r%-28s [%s%s] %5.1f%% %lld/%lld %7.0f grasps/s  %5.1fs left ",
               label.c_str(), std::string(filled, '#').c_str(),
               std::string(width - filled, ' ').c_str(), 100 * frac, done, total, rate, left);
  std::fflush(stderr);
}

struct Totals {
  long long evaluated = 0;
  long long added = 0;
  long long skipped = 0;
  std::map<std::string, long long> status;
  bool stopped = false;  ///< ended early by SIGINT/SIGTERM (on any rank)
};

/// SIGINT/SIGTERM stop a build after the batch being computed (its rows are
/// committed; a rerun resumes). SA_RESETHAND: a second signal ends the
/// process at once (the database stays consistent either way).
std::atomic<int> g_stop_signal{0};
static_assert(std::atomic<int>::is_always_lock_free, "set from a signal handler");

void OnStopSignal(int signal) { g_stop_signal.store(signal); }

void CatchStopSignals() {
  struct sigaction action = {};
  action.sa_handler = OnStopSignal;
  action.sa_flags = SA_RESETHAND;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

/// Sweeps one object x hand x grasp type.
void RunJob(database::ExperienceDb& db, const objects::Object& object, const hands::HandModel& hand,
            const hands::GraspType& grasp, const planner::ApproachGrid& grid,
            const BuildOptions& opt, const MpiSession& mpi, Totals* totals) {
  const std::string mode = opt.dynamic ? "dynamic" : "kinematic";
  planner::SimulationOptions so;
  so.contact_tolerance = opt.tolerance;
  so.cone_edges = opt.cone_edges;
  // "auto": epsilon_l1 for power grasps (their metric), both for precision
  // grasps (ranked by volume_l1); volume_l1 of power grasps is then NULL.
  if (opt.metrics == "auto") {
    so.power_metrics = planner::Metrics::kEpsilon;
  } else if (opt.metrics == "epsilon_l1") {
    so.power_metrics = so.precision_metrics = planner::Metrics::kEpsilon;
  }
  const planner::GraspSimulator sim(object, hand, so);

  if (mpi.ranks().rank == 0) {
    database::BuildInfo info;
    info.object = object.name();
    info.model = object.model();
    info.hand = hand.name();
    info.grasp = grasp.name;
    info.mode = mode;
    info.grid = grid.ToString();
    info.cone_edges = opt.cone_edges;
    json materials = {{"object", object.material()}};
    json links = json::object();
    for (int l = 0; l < hand.num_links(); ++l) links[hand.link(l).name] = sim.LinkFriction(l);
    materials["link_mu"] = links;
    info.materials_json = materials.dump();
    json parameters =
        json{{"grid", grid.ToString()},
             {"theta", {{"count", grid.n_theta}, {"min", 0.0}, {"max", M_PI}}},
             {"phi", {{"count", grid.n_phi}, {"min", 0.0}, {"step", 2 * M_PI / grid.n_phi}}},
             {"psi", {{"count", grid.n_psi}, {"min", 0.0}, {"step", 2 * M_PI / grid.n_psi}}},
             {"retract",
              {{"count", grid.n_retract},
               {"min", grid.precision ? grid.retract_min : 0.0},
               {"step", grid.precision ? grid.retract_step : 0.0}}},
             {"contact_tolerance", so.contact_tolerance},
             {"standoff_margin", so.standoff_margin},
             {"cone_edges", so.cone_edges},
             {"metrics", opt.metrics},
             {"kind", hands::KindName(grasp.kind)}};
    if (opt.dynamic) {
      const dynamics::DynamicOptions d;
      parameters["dynamic"] = {{"controller", opt.controller},
                               {"step", d.step},
                               {"approach_speed", d.approach_speed},
                               {"close_time", d.close_time},
                               {"settle_time", d.settle_time},
                               {"ramp_time", d.ramp_time},
                               {"desired_force", d.desired_force},
                               {"kp", d.kp},
                               {"ki", d.ki},
                               {"kd", d.kd},
                               {"kv", d.kv},
                               {"solver_iterations", d.solver_iterations}};
    }
    info.parameters_json = parameters.dump();
    info.graspx_version = GRASPX_VERSION;
    info.max_radius = object.max_radius();
    info.center_of_mass = object.mass_properties().p_OScm;
    info.state = "running";
    info.expected = grid.size();
    db.RecordBuild(info);
  }
  mpi.Barrier();

  const auto existing =
      db.ExistingKeys(object.name(), object.model(), hand.name(), grasp.name, mode);
  std::vector<planner::Approach> todo;
  for (int i = 0; i < grid.size(); ++i) {
    if (i % mpi.ranks().size != mpi.ranks().rank) continue;
    const planner::Approach a = grid.at(i);
    if (existing.count({a.i_theta, a.i_phi, a.i_psi, a.i_retract})) {
      ++totals->skipped;
      continue;
    }
    todo.push_back(a);
  }

  int threads =
      opt.threads > 0 ? opt.threads : static_cast<int>(std::thread::hardware_concurrency());
  threads = std::max(1, threads);
  const bool progress = !opt.quiet && StderrIsTerminal() && mpi.ranks().rank == 0;
  const std::string label = object.name() + "/" + hand.name() + "/" + grasp.name;
  const auto t0 = std::chrono::steady_clock::now();
  const std::size_t chunk = static_cast<std::size_t>(std::max(1, opt.batch));
  bool stopped = false;
  for (std::size_t begin = 0; begin < todo.size(); begin += chunk) {
    if (g_stop_signal.load() != 0) {
      stopped = true;
      break;
    }
    const std::size_t end = std::min(todo.size(), begin + chunk);
    std::vector<database::GraspRecord> records(end - begin);
    std::atomic<std::size_t> next{begin};
    std::exception_ptr failure;
    std::mutex failure_mutex;
    auto work = [&]() {
      for (;;) {
        const std::size_t i = next.fetch_add(1);
        if (i >= end) return;
        try {
          const auto g0 = std::chrono::steady_clock::now();
          if (opt.dynamic) {
            // Executed dynamically from the approach's pre-grasp pose.
            const Eigen::Isometry3d X_OH_start = sim.PregraspPose(grasp, todo[i]);
            dynamics::DynamicOptions dopt;
            dopt.cone_edges = opt.cone_edges;
            dopt.controller = dynamics::ParseControlLaw(opt.controller);
            const bool precision = grasp.kind == hands::GraspType::Kind::kPrecision;
            dopt.metrics = precision ? so.precision_metrics : so.power_metrics;
            const dynamics::DynamicOutcome dyn =
                dynamics::ExecuteGrasp(sim, grasp, X_OH_start, todo[i].retract, dopt);
            const double s =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - g0).count();
            records[i - begin] = ToRecord(dynamics::ToGraspOutcome(dyn, X_OH_start, dopt.metrics),
                                          todo[i], object, hand, grasp.name, mode, s);
            records[i - begin].extra_json = dynamics::DynamicExtraJson(dyn, dopt.lift_test);
          } else {
            const planner::GraspOutcome out = sim.Simulate(grasp, todo[i]);
            const double s =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - g0).count();
            records[i - begin] = ToRecord(out, todo[i], object, hand, grasp.name, mode, s);
          }
        } catch (...) {
          std::lock_guard<std::mutex> lock(failure_mutex);
          if (!failure) failure = std::current_exception();
          next = end;
        }
      }
    };
    const int n_workers = std::min<int>(threads, static_cast<int>(end - begin));
    std::vector<std::thread> pool;
    for (int t = 1; t < n_workers; ++t) pool.emplace_back(work);
    work();
    for (auto& th : pool) th.join();
    if (failure) std::rethrow_exception(failure);
    totals->added += db.InsertBatch(records);
    for (const auto& r : records) ++totals->status[r.status];
    totals->evaluated += static_cast<long long>(records.size());
    if (progress) {
      Progress(label, static_cast<long long>(end), static_cast<long long>(todo.size()),
               std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
  }
  if (progress) std::fprintf(stderr, "\n");
  totals->stopped = mpi.Max(stopped ? 1.0 : 0.0) > 0.0;  // also the barrier
  if (mpi.ranks().rank == 0 && !totals->stopped) {
    db.SetBuildState(object.name(), object.model(), hand.name(), grasp.name, mode, "complete");
  }
}

Runner SetupBuild(CLI::App& app) {
  auto opt = std::make_shared<BuildOptions>();
  app.add_option("--db", opt->db, "experience database file (created when missing)")->required();
  app.add_option("--object", opt->object, "built-in name, mesh file or object description JSON");
  app.add_option("--model", opt->model, "object model: full (default) or primitive");
  app.add_option("--units", opt->units, "units of a mesh file: m (default) or mm");
  app.add_option("--hand", opt->hand, "hand: barrett or robonaut (or a .hand.json)");
  app.add_option("--grasp", opt->grasp, "grasp type of the hand, or 'all'");
  app.add_option("--grid", opt->grid,
                 "approach grid AxBxC (power) or AxBxCxD (precision); default 9x17x9[x6]");
  app.add_option("--manifest", opt->manifest,
                 "JSON or CSV list of builds (object, model, hand, grasp[, grid, units])");
  app.add_option("--threads", opt->threads, "worker threads (default: all cores)");
  app.add_option("--batch", opt->batch, "grasps per database transaction (default 512)");
  app.add_option("--tolerance", opt->tolerance, "contact tolerance (m), default 1e-4");
  app.add_option("--cone-edges", opt->cone_edges, "friction pyramid edges, default 8");
  app.add_option("--metrics", opt->metrics,
                 "auto (default: epsilon_l1 for power grasps, both for precision grasps), "
                 "both, or epsilon_l1");
  app.add_flag("--quiet", opt->quiet, "no progress bar");
  app.add_flag("--json", opt->json, "print a JSON summary");
  app.add_flag("--dynamic", opt->dynamic,
               "execute every grasp dynamically (Bullet + tactile controller); rows get mode "
               "'dynamic' beside the kinematic ones");
  app.add_option("--controller", opt->controller,
                 "with --dynamic: control law, graspx (default: the seed's law with graspx's "
                 "documented additions) or seed (the seed's pure P law)");
  return [opt]() {
    if (opt->controller != "seed" && opt->controller != "graspx")
      throw std::invalid_argument("--controller '" + opt->controller + "': must be seed or graspx");
    if (opt->controller != "graspx" && !opt->dynamic)
      throw std::invalid_argument("--controller needs --dynamic");
    if (opt->threads < 0 || opt->threads > 1024)
      throw std::invalid_argument("--threads must be in 0..1024");
    if (opt->batch < 1 || opt->batch > 100000)
      throw std::invalid_argument("--batch must be in 1..100000");
    if (!(opt->tolerance > 0) || opt->tolerance > 0.01) {
      throw std::invalid_argument("--tolerance must be in (0, 0.01] m");
    }
    if (opt->cone_edges < 3 || opt->cone_edges > 64) {
      throw std::invalid_argument("--cone-edges must be in 3..64");
    }
    if (opt->metrics != "auto" && opt->metrics != "both" && opt->metrics != "epsilon_l1") {
      throw std::invalid_argument("--metrics: expected auto, both or epsilon_l1, got '" +
                                  opt->metrics + "'");
    }
    std::vector<BuildJob> jobs;
    if (!opt->manifest.empty()) {
      if (!opt->object.empty() || !opt->hand.empty()) {
        throw std::invalid_argument("--manifest excludes --object and --hand");
      }
      jobs = ReadManifest(opt->manifest, *opt);
    } else {
      if (opt->object.empty()) throw std::invalid_argument("--object is required (or --manifest)");
      if (opt->hand.empty()) throw std::invalid_argument("--hand is required (or --manifest)");
      if (opt->grasp.empty())
        throw std::invalid_argument("--grasp is required (a grasp type or 'all')");
      jobs.push_back({opt->object, opt->model, opt->units, opt->hand, opt->grasp, opt->grid});
    }
    // Validate everything before writing anything.
    struct Resolved {
      objects::Object object;
      hands::HandModel hand;
      std::vector<std::pair<hands::GraspType, planner::ApproachGrid>> grasps;
    };
    std::vector<Resolved> resolved;
    for (const BuildJob& job : jobs) {
      objects::Object object = LoadObjectArg(job.object_arg, job.model, job.units);
      hands::HandModel hand = hands::LoadHand(job.hand_arg);
      std::vector<hands::GraspType> types;
      if (job.grasp == "all") {
        types = hand.grasp_types();
      } else {
        types.push_back(hand.FindGraspType(job.grasp));
      }
      Resolved r{object, hand, {}};
      for (const auto& g : types) {
        const bool precision = g.kind == hands::GraspType::Kind::kPrecision;
        const planner::ApproachGrid grid = job.grid.empty()
                                               ? planner::ApproachGrid::Default(precision)
                                               : planner::ApproachGrid::Parse(job.grid, precision);
        // Friction for every link is checked here (unknown materials).
        planner::SimulationOptions so;
        so.contact_tolerance = opt->tolerance;
        so.cone_edges = opt->cone_edges;
        planner::GraspSimulator check(object, hand, so);
        r.grasps.emplace_back(g, grid);
      }
      resolved.push_back(std::move(r));
    }

    MpiSession mpi;
    CatchStopSignals();
    const auto t0 = std::chrono::steady_clock::now();
    if (mpi.ranks().rank == 0) {
      database::ExperienceDb::Open(opt->db, database::OpenMode::kReadWrite);  // create the schema
    }
    mpi.Barrier();
    database::ExperienceDb db =
        database::ExperienceDb::Open(opt->db, database::OpenMode::kReadWrite);
    Totals totals;
    json builds = json::array();
    for (const Resolved& r : resolved) {
      if (mpi.ranks().rank == 0) {
        database::ObjectInfo oi;
        oi.name = r.object.name();
        oi.model = r.object.model();
        oi.source = r.object.source().empty() ? "builtin" : r.object.source().string();
        oi.content_hash = ObjectHash(r.object);
        oi.description_json = json{{"volume", r.object.mass_properties().volume},
                                   {"mass", r.object.mass()},
                                   {"material", r.object.material()},
                                   {"max_radius", r.object.max_radius()},
                                   {"center_of_mass", Vec3Json(r.object.mass_properties().p_OScm)},
                                   {"bbox_min", Vec3Json(r.object.bbox_min())},
                                   {"bbox_max", Vec3Json(r.object.bbox_max())}}
                                  .dump();
        db.RecordObject(oi);
        database::HandInfo hi;
        hi.name = r.hand.name();
        hi.source = r.hand.description_path().empty() ? "builtin" : r.hand.description_path();
        hi.dofs = r.hand.num_dofs();
        std::string hand_bytes;
        for (const auto& j : r.hand.joints()) {
          hand_bytes += j.name + std::to_string(j.lower) + std::to_string(j.upper);
          for (int i = 0; i < 3; ++i) hand_bytes += std::to_string(j.X_PJ.translation()(i));
        }
        hi.content_hash = HashHex(hand_bytes);
        db.RecordHand(hi);
      }
      for (const auto& [g, grid] : r.grasps) {
        Totals job;
        RunJob(db, r.object, r.hand, g, grid, *opt, mpi, &job);
        totals.evaluated += job.evaluated;
        totals.added += job.added;
        totals.skipped += job.skipped;
        for (const auto& [s, n] : job.status) totals.status[s] += n;
        if (job.stopped) {
          totals.stopped = true;
          break;
        }
        builds.push_back({{"object", r.object.name()},
                          {"model", r.object.model()},
                          {"hand", r.hand.name()},
                          {"grasp", g.name},
                          {"grid", grid.ToString()},
                          {"approaches", grid.size()}});
      }
      if (totals.stopped) break;
    }
    if (totals.stopped) {
      const int signal = g_stop_signal.load() != 0 ? g_stop_signal.load() : SIGTERM;
      const long long added = mpi.Sum(totals.added);
      if (mpi.ranks().rank == 0) {
        std::fprintf(stderr,
                     "graspx: error: build of %s stopped by %s after its current batch: %lld "
                     "new grasps are stored; run the same command again to resume\n",
                     opt->db.c_str(), signal == SIGINT ? "SIGINT" : "SIGTERM", added);
      }
      return 128 + signal;
    }
    const double seconds =
        mpi.Max(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    json doc;
    doc["db"] = opt->db;
    doc["builds"] = builds;
    doc["evaluated"] = mpi.Sum(totals.evaluated);
    doc["added"] = mpi.Sum(totals.added);
    doc["skipped_existing"] = mpi.Sum(totals.skipped);
    json status = json::object();
    for (const auto s : planner::AllStatuses()) {
      const std::string name = planner::StatusName(s);
      const long long n = mpi.Sum(totals.status.count(name) ? totals.status.at(name) : 0);
      status[name] = n;
      doc[name] = n;
    }
    doc["status"] = status;
    doc["seconds"] = seconds;
    doc["ranks"] = mpi.ranks().size;
    doc["rows"] = db.CountGrasps();
    if (mpi.ranks().rank != 0) return 0;
    if (opt->json) {
      PrintJson(doc);
    } else {
      std::printf("built %zu grasp sweep(s) into %s in %.2f s\n", builds.size(), opt->db.c_str(),
                  seconds);
      std::printf("  evaluated %lld, added %lld, already stored %lld, rows now %lld\n",
                  doc["evaluated"].get<long long>(), doc["added"].get<long long>(),
                  doc["skipped_existing"].get<long long>(), doc["rows"].get<long long>());
      for (const auto& [name, n] : status.items()) {
        std::printf("  %-18s %lld\n", name.c_str(), n.get<long long>());
      }
    }
    return 0;
  };
}

GRASPX_REGISTER_COMMAND("build", "sweep the approach grid and store every grasp in the database",
                        SetupBuild);

}  // namespace
}  // namespace graspx::cli
