#pragma once
// The one writer of a build (rank 0): takes finished chunks in any order and
// writes their rows in chunk-id order (sweep by sweep, grid order), in
// transactions of `batch` rows; marks a sweep complete after its last row;
// counts what it wrote and reports progress.
#include <chrono>
#include <map>
#include <vector>

#include "build_plan.h"
#include "graspx/database/experience_db.h"
#include "graspx/experience/build.h"
#include "graspx/experience/reporter.h"
#include "work_queue.h"

namespace graspx::experience::internal {

class OrderedWriter {
 public:
  /// `chunks`: sweep and size of every chunk (by id); `todo`: grid points to
  /// do per sweep. The database and the plan must outlive the writer (the
  /// reporter is copied).
  OrderedWriter(database::ExperienceDb& db, const BuildPlan& plan, const std::vector<Chunk>& chunks,
                const std::vector<std::vector<int>>& todo, int batch, const Reporter& reporter);

  /// Stores a finished chunk and writes every chunk that is now next in order.
  void Add(ChunkResult result);
  /// True once every chunk is written.
  bool done() const { return next_chunk_ >= static_cast<int>(chunk_sweep_.size()); }
  /// Chunks written so far (in order).
  int written() const { return next_chunk_; }

  long long evaluated() const { return evaluated_; }
  long long added() const { return added_; }
  const std::map<std::string, long long>& status() const { return status_; }

 private:
  /// Commits the rows of the current transaction. Only a full transaction
  /// (`batch` rows) or a sweep's last rows are committed: rows held back when
  /// the build stops are dropped, and a rerun redoes them.
  void Flush();
  void WriteChunk(std::vector<database::GraspRecord>& records);
  /// Completes the sweeps whose chunks are all written.
  void AdvanceSweeps();
  void ReportProgress() const;

  database::ExperienceDb& db_;
  const BuildPlan& plan_;
  Reporter reporter_;
  int batch_;
  std::vector<int> chunk_sweep_;  ///< sweep of each chunk
  std::vector<int> sweep_end_;    ///< one past the last chunk id of each sweep
  std::vector<long long> sweep_todo_;
  std::map<int, std::vector<database::GraspRecord>> arrived_;  ///< out of order
  std::vector<database::GraspRecord> pending_;                 ///< the open transaction
  int next_chunk_ = 0;
  int sweep_ = 0;             ///< the sweep being written
  long long sweep_done_ = 0;  ///< its points written
  std::chrono::steady_clock::time_point sweep_start_;
  long long evaluated_ = 0, added_ = 0;
  std::map<std::string, long long> status_;
};

}  // namespace graspx::experience::internal
