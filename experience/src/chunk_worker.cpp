#include "chunk_worker.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>

namespace graspx::experience::internal {

ChunkResult EvaluateChunk(const BuildPlan& plan, const Chunk& chunk, int threads) {
  const Sweep& sweep = plan.sweeps.at(chunk.sweep);
  ChunkResult result{chunk.id, std::vector<database::GraspRecord>(chunk.indices.size())};
  std::atomic<std::size_t> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto work = [&]() {
    for (std::size_t i = next.fetch_add(1); i < chunk.indices.size(); i = next.fetch_add(1)) {
      try {
        result.records[i] = EvaluateGridPoint(plan, sweep, chunk.indices[i]);
      } catch (...) {
        std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        next = chunk.indices.size();
      }
    }
  };
  const int n = std::min<int>(std::max(1, threads), static_cast<int>(chunk.indices.size()));
  std::vector<std::thread> pool;
  for (int t = 1; t < n; ++t) pool.emplace_back(work);
  work();
  for (auto& th : pool) th.join();
  if (failure) std::rethrow_exception(failure);
  return result;
}

LocalWorkers::LocalWorkers(const BuildPlan& plan, WorkQueue& queue, Inbox& inbox, int threads)
    : plan_(plan), queue_(queue), inbox_(inbox) {
  for (int t = 0; t < threads; ++t) threads_.emplace_back([this] { Run(); });
}

LocalWorkers::~LocalWorkers() {
  queue_.Stop();  // only matters when the writer gave up early
  for (auto& th : threads_) th.join();
}

int LocalWorkers::busy() const { return busy_.load(); }

void LocalWorkers::Run() {
  for (;;) {
    ++busy_;
    const std::optional<Chunk> chunk = queue_.Next();
    if (!chunk) {
      --busy_;
      return;
    }
    try {
      inbox_.Push(EvaluateChunk(plan_, *chunk, 1));
    } catch (...) {
      inbox_.Fail(std::current_exception());
      queue_.Stop();
    }
    --busy_;
  }
}

}  // namespace graspx::experience::internal
