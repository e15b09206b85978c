#include "build_writer.h"

namespace graspx::experience::internal {

OrderedWriter::OrderedWriter(database::ExperienceDb& db, const BuildPlan& plan,
                             const std::vector<Chunk>& chunks,
                             const std::vector<std::vector<int>>& todo, int batch,
                             const Reporter& reporter)
    : db_(db), plan_(plan), reporter_(reporter), batch_(batch) {
  for (const Chunk& c : chunks) chunk_sweep_.push_back(c.sweep);
  sweep_end_.assign(todo.size(), 0);
  int id = 0;
  for (std::size_t s = 0; s < todo.size(); ++s) {
    while (id < static_cast<int>(chunk_sweep_.size()) && chunk_sweep_[id] == static_cast<int>(s)) {
      ++id;
    }
    sweep_end_[s] = id;
    sweep_todo_.push_back(static_cast<long long>(todo[s].size()));
  }
  sweep_start_ = std::chrono::steady_clock::now();
  AdvanceSweeps();  // sweeps with nothing to do are complete at once
}

void OrderedWriter::Add(ChunkResult result) {
  arrived_[result.id] = std::move(result.records);
  for (auto it = arrived_.find(next_chunk_); it != arrived_.end();
       it = arrived_.find(next_chunk_)) {
    WriteChunk(it->second);
    arrived_.erase(it);
    ++next_chunk_;
    AdvanceSweeps();
  }
}

void OrderedWriter::WriteChunk(std::vector<database::GraspRecord>& records) {
  for (const auto& r : records) ++status_[r.status];
  evaluated_ += static_cast<long long>(records.size());
  sweep_done_ += static_cast<long long>(records.size());
  pending_.insert(pending_.end(), std::make_move_iterator(records.begin()),
                  std::make_move_iterator(records.end()));
  // One transaction per `batch` rows, whatever the chunk size.
  const std::size_t batch = static_cast<std::size_t>(batch_);
  std::size_t begin = 0;
  for (; pending_.size() - begin >= batch; begin += batch) {
    const std::vector<database::GraspRecord> transaction(pending_.begin() + begin,
                                                         pending_.begin() + begin + batch);
    added_ += db_.InsertBatch(transaction);
  }
  pending_.erase(pending_.begin(), pending_.begin() + begin);
  ReportProgress();
}

void OrderedWriter::Flush() {
  if (pending_.empty()) return;
  added_ += db_.InsertBatch(pending_);
  pending_.clear();
}

void OrderedWriter::AdvanceSweeps() {
  while (sweep_ < static_cast<int>(sweep_end_.size()) && next_chunk_ >= sweep_end_[sweep_]) {
    Flush();
    const Sweep& s = plan_.sweeps[sweep_];
    const PlanJob& job = plan_.job(s);
    db_.SetBuildState(job.object.name(), job.object.model(), job.hand.name(), s.grasp.name,
                      plan_.mode, "complete");
    ++sweep_;
    sweep_done_ = 0;
    sweep_start_ = std::chrono::steady_clock::now();
  }
}

void OrderedWriter::ReportProgress() const {
  if (sweep_ >= static_cast<int>(plan_.sweeps.size())) return;
  const Sweep& s = plan_.sweeps[sweep_];
  const PlanJob& job = plan_.job(s);
  Progress p;
  p.label = job.object.name() + "/" + job.hand.name() + "/" + s.grasp.name;
  p.done = sweep_done_;
  p.total = sweep_todo_[sweep_];
  p.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - sweep_start_).count();
  reporter_.Report(p);
}

}  // namespace graspx::experience::internal
