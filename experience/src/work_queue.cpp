#include "work_queue.h"

#include <algorithm>
#include <chrono>

namespace graspx::experience::internal {

std::vector<Chunk> MakeChunks(const std::vector<std::vector<int>>& todo, int chunk_size,
                              int guided_workers) {
  const std::size_t size = static_cast<std::size_t>(std::max(1, chunk_size));
  std::size_t left = 0;  // points from the next chunk on
  for (const auto& t : todo) left += t.size();
  std::vector<Chunk> chunks;
  for (std::size_t s = 0; s < todo.size(); ++s) {
    for (std::size_t begin = 0; begin < todo[s].size();) {
      std::size_t n = size;
      if (guided_workers > 0) {
        n = std::clamp<std::size_t>(left / (4 * static_cast<std::size_t>(guided_workers)), 1, size);
      }
      const std::size_t end = std::min(todo[s].size(), begin + n);
      chunks.push_back({static_cast<int>(chunks.size()), static_cast<int>(s),
                        std::vector<int>(todo[s].begin() + begin, todo[s].begin() + end)});
      left -= end - begin;
      begin = end;
    }
  }
  return chunks;
}

int ChooseChunkSize(long long grid_points, int workers) {
  const long long per_worker = grid_points / (32LL * std::max(1, workers));
  return static_cast<int>(std::clamp<long long>(per_worker, 1, 64));
}

WorkQueue::WorkQueue(std::vector<Chunk> chunks)
    : chunks_(std::make_move_iterator(chunks.begin()), std::make_move_iterator(chunks.end())),
      closed_(true) {}

std::optional<Chunk> WorkQueue::Next() {
  std::unique_lock<std::mutex> lock(mutex_);
  cv_.wait(lock, [&] { return stopped_ || closed_ || !chunks_.empty(); });
  if (stopped_ || chunks_.empty()) return std::nullopt;
  Chunk c = std::move(chunks_.front());
  chunks_.pop_front();
  ++active_;
  ++handed_out_;
  return c;
}

void WorkQueue::Finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  --active_;
}

std::optional<Chunk> WorkQueue::TryTake() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (stopped_ || chunks_.empty()) return std::nullopt;
  Chunk c = std::move(chunks_.front());
  chunks_.pop_front();
  ++handed_out_;
  return c;
}

void WorkQueue::Push(std::vector<Chunk> chunks) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (Chunk& c : chunks) chunks_.push_back(std::move(c));
  }
  cv_.notify_all();
}

void WorkQueue::Close() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closed_ = true;
  }
  cv_.notify_all();
}

void WorkQueue::Stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopped_ = true;
  }
  cv_.notify_all();
}

bool WorkQueue::stopped() const { return stopped_.load(); }

int WorkQueue::outstanding() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return static_cast<int>(chunks_.size()) + active_;
}

int WorkQueue::active() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return active_;
}

bool WorkQueue::drained() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stopped_ || chunks_.empty();
}

int WorkQueue::handed_out() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return handed_out_;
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
  // A failure does not end the wait: the caller checks failure() each round.
  cv_.wait_for(lock, std::chrono::milliseconds(timeout_ms), [&] { return !results_.empty(); });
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
