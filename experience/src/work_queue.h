#pragma once
// The units of work of a build: chunks of grid points handed out on demand
// (WorkQueue), and the finished chunks a writer collects (Inbox). Chunk ids
// number the chunks sweep by sweep in grid order: writing them in id order
// writes the rows in the order of a single-threaded build.
#include <atomic>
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
/// With `guided_workers` > 0 the chunks shrink towards the end (guided
/// scheduling): a chunk has at most 1/(4 guided_workers) of the points left
/// from it on, so that the workers finish together. The rows do not depend
/// on the chunks.
std::vector<Chunk> MakeChunks(const std::vector<std::vector<int>>& todo, int chunk_size,
                              int guided_workers = 0);

/// A chunk size for `grid_points` points among `workers` worker threads (of
/// all ranks): about 32 chunks per worker, so that the last chunks, which
/// leave some workers idle, are a small part of the build; at most 64 points.
int ChooseChunkSize(long long grid_points, int workers);

/// Chunks to hand out, in id order; thread-safe. Rank 0's queue holds every
/// chunk from the start (closed); a worker rank's queue is fed by rank 0's
/// replies (Push) and closed when rank 0 has no more.
class WorkQueue {
 public:
  /// An open, empty queue (a worker rank's).
  WorkQueue() = default;
  /// A closed queue of `chunks` (rank 0's).
  explicit WorkQueue(std::vector<Chunk> chunks);

  /// For a worker thread: waits for the next chunk; nothing once the queue is
  /// closed and empty, or stopped. Every chunk taken so must be given back
  /// with Finish() once its result (if any) is delivered.
  std::optional<Chunk> Next();
  void Finish();
  /// For rank 0's main thread (chunks for another rank): the next chunk, if
  /// any, at once; not counted as active.
  std::optional<Chunk> TryTake();

  void Push(std::vector<Chunk> chunks);
  /// No chunk will be pushed any more.
  void Close();
  /// No chunk is handed out any more; the chunks being evaluated are
  /// abandoned at their next grid point (see stopped()).
  void Stop();
  bool stopped() const;

  /// Chunks waiting plus chunks taken by Next() and not finished.
  int outstanding() const;
  /// Chunks taken by Next() and not finished.
  int active() const;
  /// No chunk is waiting.
  bool drained() const;
  /// Chunks handed out so far (by Next and TryTake).
  int handed_out() const;

 private:
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Chunk> chunks_;
  int active_ = 0;
  int handed_out_ = 0;
  bool closed_ = false;
  std::atomic<bool> stopped_{false};  ///< read without the lock between grid points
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
