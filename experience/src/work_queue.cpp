#include "work_queue.h"

#include <algorithm>
#include <chrono>

namespace graspx::experience::internal {

std::vector<Chunk> MakeChunks(const std::vector<std::vector<int>>& todo, int chunk_size) {
  const std::size_t size = static_cast<std::size_t>(std::max(1, chunk_size));
  std::vector<Chunk> chunks;
  for (std::size_t s = 0; s < todo.size(); ++s) {
    for (std::size_t begin = 0; begin < todo[s].size(); begin += size) {
      const std::size_t end = std::min(todo[s].size(), begin + size);
      chunks.push_back({static_cast<int>(chunks.size()), static_cast<int>(s),
                        std::vector<int>(todo[s].begin() + begin, todo[s].begin() + end)});
    }
  }
  return chunks;
}

int ChooseChunkSize(long long grid_points, int workers) {
  const long long per_worker = grid_points / (8LL * std::max(1, workers));
  return static_cast<int>(std::clamp<long long>(per_worker, 1, 64));
}

std::optional<Chunk> WorkQueue::Next() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (stopped_ || next_ >= chunks_.size()) return std::nullopt;
  return std::move(chunks_[next_++]);
}

void WorkQueue::Stop() {
  std::lock_guard<std::mutex> lock(mutex_);
  stopped_ = true;
}

int WorkQueue::handed_out() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return static_cast<int>(next_);
}

void Inbox::Push(ChunkResult result) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    results_.push_back(std::move(result));
  }
  cv_.notify_all();
}

void Inbox::Fail(std::exception_ptr failure) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!failure_) failure_ = failure;
  }
  cv_.notify_all();
}

std::vector<ChunkResult> Inbox::Take(int timeout_ms) {
  std::unique_lock<std::mutex> lock(mutex_);
  cv_.wait_for(lock, std::chrono::milliseconds(timeout_ms),
               [&] { return !results_.empty() || failure_; });
  std::vector<ChunkResult> out(std::make_move_iterator(results_.begin()),
                               std::make_move_iterator(results_.end()));
  results_.clear();
  return out;
}

std::exception_ptr Inbox::failure() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return failure_;
}

}  // namespace graspx::experience::internal
