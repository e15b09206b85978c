#pragma once
// Evaluating chunks: the worker threads of a rank, each taking chunk after
// chunk from the rank's queue.
#include <atomic>
#include <optional>
#include <thread>
#include <vector>

#include "build_plan.h"
#include "work_queue.h"

namespace graspx::experience::internal {

/// Simulates every grid point of `chunk`; records in the chunk's order.
/// Nothing when `queue` is stopped before the last point (the chunk is
/// abandoned: a stopping build drops it, and a rerun redoes it).
/// @throws whatever simulating a grid point throws.
std::optional<ChunkResult> EvaluateChunk(const BuildPlan& plan, const Chunk& chunk,
                                         const WorkQueue& queue);

/// `threads` threads that take chunks from `queue` (WorkQueue::Next) until it
/// is closed and empty, or stopped, evaluate each and push the result to
/// `inbox`. A failure is pushed to `inbox` and stops the queue. The
/// destructor stops the queue and joins the threads.
class LocalWorkers {
 public:
  LocalWorkers(const BuildPlan& plan, WorkQueue& queue, Inbox& inbox, int threads);
  ~LocalWorkers();
  LocalWorkers(const LocalWorkers&) = delete;
  LocalWorkers& operator=(const LocalWorkers&) = delete;

 private:
  void Run();
  const BuildPlan& plan_;
  WorkQueue& queue_;
  Inbox& inbox_;
  std::vector<std::thread> threads_;
};

}  // namespace graspx::experience::internal
