#pragma once
// Evaluating chunks: one chunk with a pool of threads (a worker rank), and
// the worker threads of rank 0 that each take chunk after chunk from the
// queue.
#include <thread>
#include <vector>

#include "build_plan.h"
#include "work_queue.h"

namespace graspx::experience::internal {

/// Simulates every grid point of `chunk` with `threads` threads; records in
/// the chunk's order. An exception of any grid point is rethrown.
ChunkResult EvaluateChunk(const BuildPlan& plan, const Chunk& chunk, int threads);

/// `threads` threads that take chunks from `queue` until it is empty or
/// stopped, evaluate each and push the result to `inbox`. A failure is
/// pushed to `inbox` and stops the queue. Joined by the destructor.
class LocalWorkers {
 public:
  LocalWorkers(const BuildPlan& plan, WorkQueue& queue, Inbox& inbox, int threads);
  ~LocalWorkers();
  LocalWorkers(const LocalWorkers&) = delete;
  LocalWorkers& operator=(const LocalWorkers&) = delete;
  /// Chunks being evaluated or delivered (handed out to these threads but
  /// not yet in the inbox).
  int busy() const;

 private:
  void Run();
  const BuildPlan& plan_;
  WorkQueue& queue_;
  Inbox& inbox_;
  std::atomic<int> busy_{0};
  std::vector<std::thread> threads_;
};

}  // namespace graspx::experience::internal
