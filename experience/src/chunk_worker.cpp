#include "chunk_worker.h"

#include <exception>

namespace graspx::experience::internal {

std::optional<ChunkResult> EvaluateChunk(const BuildPlan& plan, const Chunk& chunk,
                                         const WorkQueue& queue) {
  const Sweep& sweep = plan.sweeps.at(chunk.sweep);
  ChunkResult result{chunk.id, {}};
  result.records.reserve(chunk.indices.size());
  // One approach direction (its retract variants) at a time.
  const int n_retract = sweep.grid.n_retract;
  for (std::size_t begin = 0; begin < chunk.indices.size();) {
    if (queue.stopped()) return std::nullopt;
    std::size_t end = begin + 1;
    while (end < chunk.indices.size() &&
           chunk.indices[end] / n_retract == chunk.indices[begin] / n_retract) {
      ++end;
    }
    const std::vector<int> run(chunk.indices.begin() + static_cast<long>(begin),
                               chunk.indices.begin() + static_cast<long>(end));
    for (auto& r : EvaluateDirection(plan, sweep, run)) result.records.push_back(std::move(r));
    begin = end;
  }
  return result;
}

LocalWorkers::LocalWorkers(const BuildPlan& plan, WorkQueue& queue, Inbox& inbox, int threads)
    : plan_(plan), queue_(queue), inbox_(inbox) {
  for (int t = 0; t < threads; ++t) threads_.emplace_back([this] { Run(); });
}

LocalWorkers::~LocalWorkers() {
  queue_.Stop();  // only matters when the caller gave up early
  for (auto& th : threads_) th.join();
}

void LocalWorkers::Run() {
  while (const std::optional<Chunk> chunk = queue_.Next()) {
    try {
      if (std::optional<ChunkResult> r = EvaluateChunk(plan_, *chunk, queue_)) {
        inbox_.Push(std::move(*r));
      }
    } catch (...) {
      inbox_.Fail(std::current_exception());
      queue_.Stop();
    }
    queue_.Finish();  // after the push: a caller that sees no active chunk has every result
  }
}

}  // namespace graspx::experience::internal
