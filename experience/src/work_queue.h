#pragma once
// The units of work of a build: chunks of grid points handed out on demand
// (WorkQueue), and the finished chunks a writer collects (Inbox). Chunk ids
// number the chunks sweep by sweep in grid order: writing them in id order
// writes the rows in the order of a single-threaded build.
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <mutex>
#include <optional>
#include <vector>

#include "graspx/database/records.h"

namespace graspx::experience::internal {

struct Chunk {
  int id = -1;
  int sweep = -1;
  std::vector<int> indices;  ///< grid indices of the sweep, ascending
};

struct ChunkResult {
  int id = -1;
  std::vector<database::GraspRecord> records;  ///< one per index, in the chunk's order
};

/// Splits each sweep's grid points to do into chunks of at most
/// `chunk_size` (>= 1), sweep by sweep; ids are 0, 1, ... in that order.
std::vector<Chunk> MakeChunks(const std::vector<std::vector<int>>& todo, int chunk_size);

/// A chunk size for `grid_points` points among `workers` workers: small
/// enough that every worker gets several chunks, at most 64.
int ChooseChunkSize(long long grid_points, int workers);

/// Hands the chunks out in id order; thread-safe.
class WorkQueue {
 public:
  explicit WorkQueue(std::vector<Chunk> chunks) : chunks_(std::move(chunks)) {}
  /// The next chunk, or nothing when all are handed out or after Stop().
  std::optional<Chunk> Next();
  /// No chunk is handed out any more.
  void Stop();
  /// Chunks handed out so far.
  int handed_out() const;

 private:
  mutable std::mutex mutex_;
  std::vector<Chunk> chunks_;
  std::size_t next_ = 0;
  bool stopped_ = false;
};

/// Finished chunks (and failures) from worker threads to the writer thread.
class Inbox {
 public:
  void Push(ChunkResult result);
  /// Records the first failure of a worker.
  void Fail(std::exception_ptr failure);
  /// Waits up to `timeout_ms` for results and takes all there are.
  std::vector<ChunkResult> Take(int timeout_ms);
  std::exception_ptr failure() const;

 private:
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<ChunkResult> results_;
  std::exception_ptr failure_;
};

}  // namespace graspx::experience::internal
