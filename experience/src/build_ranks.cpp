#include "build_ranks.h"

#include <deque>
#include <functional>
#include <stdexcept>
#include <vector>

#include "chunk_worker.h"
#include "graspx/core/input_error.h"
#include "record_codec.h"

namespace graspx::experience::internal {
namespace {

/// What rank 0 knows of another rank.
struct Remote {
  int threads = 1;
  int in_flight = 0;  ///< chunks sent, results not back yet
  bool done = false;  ///< has no chunk and will send nothing more (or failed)
};

/// Rank 0's side of the conversation with the other ranks: every report
/// (finished chunks, a request for more) gets a reply with up to one chunk
/// per thread of that rank; an empty reply means there is no more work.
class RankServer {
 public:
  RankServer(const MpiContext& mpi, WorkQueue& queue, std::function<void(ChunkResult)> deliver)
      : mpi_(mpi), queue_(queue), deliver_(std::move(deliver)), remotes_(mpi.size()) {
    active_ = mpi.size() - 1;
  }

  /// Handles every message that has arrived.
  void Poll() {
    while (const std::optional<Message> m = mpi_.Poll()) {
      if (m->tag == kTagFailure) {
        OnFailure(*m);
      } else if (m->tag == kTagReport) {
        OnReport(*m);
      }
    }
  }
  /// Ranks that still owe results or have not been told that the work is done.
  int active() const { return active_; }
  std::exception_ptr failure() const { return failure_; }

 private:
  void OnFailure(const Message& m) {
    ByteReader r(m.bytes);
    const bool input = r.Int() != 0;
    const std::string text = "rank " + std::to_string(m.from) + ": " + r.String();
    if (!failure_) {
      failure_ = input ? std::make_exception_ptr(core::InputError(text))
                       : std::make_exception_ptr(std::runtime_error(text));
    }
    queue_.Stop();
    MarkDone(m.from);
  }

  void OnReport(const Message& m) {
    ByteReader r(m.bytes);
    Remote& remote = remotes_[m.from];
    remote.threads = static_cast<int>(r.Int());
    for (std::int64_t n = r.Int(), i = 0; i < n; ++i) {
      deliver_(ReadResult(r));
      --remote.in_flight;
    }
    std::vector<Chunk> chunks;
    for (int t = 0; t < remote.threads; ++t) {
      std::optional<Chunk> c = queue_.Next();
      if (!c) break;
      chunks.push_back(std::move(*c));
    }
    ByteWriter w;
    w.Int(static_cast<std::int64_t>(chunks.size()));
    for (const Chunk& c : chunks) WriteChunk(w, c);
    mpi_.Send(m.from, kTagWork, w.bytes());
    remote.in_flight += static_cast<int>(chunks.size());
    // An empty reply with nothing owed ends that rank's work; with chunks
    // still owed it sends them in one more report.
    if (chunks.empty() && remote.in_flight == 0) MarkDone(m.from);
  }

  void MarkDone(int rank) {
    if (!remotes_[rank].done) --active_;
    remotes_[rank].done = true;
  }

  const MpiContext& mpi_;
  WorkQueue& queue_;
  std::function<void(ChunkResult)> deliver_;
  std::vector<Remote> remotes_;
  int active_ = 0;
  std::exception_ptr failure_;
};

void SendFailure(const MpiContext& mpi, std::exception_ptr failure) {
  const auto [input, text] = DescribeFailure(failure);
  ByteWriter f;
  f.Int(input ? 1 : 0);
  f.String(text);
  mpi.Send(0, kTagFailure, f.bytes());
}

}  // namespace

std::exception_ptr Serve(const MpiContext& mpi, const BuildPlan& plan, WorkQueue& queue,
                         OrderedWriter& writer, int threads, const std::atomic<bool>* stop) {
  std::exception_ptr write_failure;
  auto deliver = [&](ChunkResult r) {
    if (write_failure) return;
    try {
      writer.Add(std::move(r));
    } catch (...) {  // e.g. the disk is full: keep serving the ranks, then fail
      write_failure = std::current_exception();
    }
  };
  Inbox inbox;
  RankServer ranks(mpi, queue, deliver);
  LocalWorkers local(plan, queue, inbox, threads);
  bool stopping = false;
  // Without other ranks, wait for results; with them, poll often enough to
  // answer their requests at once.
  const int wait_ms = mpi.size() > 1 ? 1 : 50;
  for (;;) {
    if (!stopping &&
        ((stop && stop->load()) || inbox.failure() || ranks.failure() || write_failure)) {
      queue.Stop();  // between chunks: nothing new is handed out
      stopping = true;
    }
    const bool local_idle = local.busy() == 0;
    for (ChunkResult& r : inbox.Take(wait_ms)) deliver(std::move(r));
    ranks.Poll();
    if (local_idle && ranks.active() == 0 && (writer.done() || stopping)) break;
  }
  // The rows of an unfinished transaction are not written: the database
  // holds whole batches (and whole sweeps) only; a rerun recomputes them.
  for (const std::exception_ptr& f : {write_failure, inbox.failure(), ranks.failure()}) {
    if (f) return f;
  }
  return nullptr;
}

void Work(const MpiContext& mpi, const BuildPlan& plan, int threads) {
  std::deque<Chunk> todo;  // chunks received, not evaluated yet
  ByteWriter results;      // finished chunks not sent yet
  int finished = 0;
  bool asked = false;    // a report is out, its reply not read
  bool no_more = false;  // rank 0 has no more chunks
  auto report = [&]() {
    ByteWriter w;
    w.Int(threads);
    w.Int(finished);
    w.Append(results);
    mpi.Send(0, kTagReport, w.bytes());
    results = ByteWriter();
    finished = 0;
    asked = true;
  };
  auto read_reply = [&](const Message& m) {
    ByteReader r(m.bytes);
    const std::int64_t n = r.Int();
    for (std::int64_t i = 0; i < n; ++i) todo.push_back(ReadChunk(r));
    no_more = n == 0;
    asked = false;
  };
  report();
  for (;;) {
    if (asked) {
      // Wait for the reply only when there is nothing to evaluate meanwhile.
      const std::optional<Message> m = todo.empty() ? mpi.Wait(0) : mpi.Poll(0);
      if (m) read_reply(*m);
    }
    if (!todo.empty()) {
      try {
        WriteResult(results, EvaluateChunk(plan, todo.front(), threads));
      } catch (...) {
        SendFailure(mpi, std::current_exception());
        throw;
      }
      todo.pop_front();
      ++finished;
    }
    if (asked) continue;
    if (!no_more && todo.size() <= 1) {
      report();  // ask ahead: the next chunks arrive while this one is evaluated
    } else if (no_more && todo.empty()) {
      if (finished == 0) return;  // rank 0 has every result and has no work left
      report();                   // the last results; rank 0 replies "no more"
    }
  }
}

}  // namespace graspx::experience::internal
