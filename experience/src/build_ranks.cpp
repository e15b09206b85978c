#include "build_ranks.h"

#include <algorithm>
#include <chrono>
#include <functional>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include "chunk_worker.h"
#include "graspx/core/input_error.h"
#include "record_codec.h"

namespace graspx::experience::internal {
namespace {

using Clock = std::chrono::steady_clock;

/// What rank 0 knows of another rank.
struct Remote {
  int in_flight = 0;  ///< chunks sent, results not back yet
  bool done = false;  ///< will send nothing more (finished, said bye, or lost)
};

/// Rank 0's side of the conversation with the other ranks (build_ranks.h).
class RankServer {
 public:
  RankServer(const MpiContext& mpi, WorkQueue& queue, std::function<void(ChunkResult)> deliver)
      : mpi_(mpi), queue_(queue), deliver_(std::move(deliver)), remotes_(mpi.size()) {
    active_ = mpi.size() - 1;
  }

  /// Handles every message that has arrived.
  void Poll() {
    while (const std::optional<Message> m = mpi_.Poll()) {
      if (m->tag == kTagReport) {
        OnReport(*m);
      } else if (m->tag == kTagFailure) {
        OnFailure(*m);
      } else if (m->tag == kTagBye) {
        MarkDone(m->from);
      }
    }
  }
  /// Tells every rank that is not done to leave (once).
  void StopAll() {
    if (stopping_) return;
    stopping_ = true;
    for (int r = 1; r < mpi_.size(); ++r) {
      if (!remotes_[r].done && !mpi_.Send(r, kTagStop, {}))
        MarkDone(r);  // lost: no bye to wait for
    }
  }
  /// Ranks that have not finished or said bye.
  int active() const { return active_; }
  std::exception_ptr failure() const { return failure_; }

 private:
  void Fail(const std::string& text, bool input) {
    if (!failure_) {
      failure_ = input ? std::make_exception_ptr(core::InputError(text))
                       : std::make_exception_ptr(std::runtime_error(text));
    }
    queue_.Stop();
  }

  void OnFailure(const Message& m) {
    ByteReader r(m.bytes);
    const bool input = r.Int() != 0;
    Fail("rank " + std::to_string(m.from) + ": " + r.String(), input);
    // The rank waits for kTagStop, then says bye.
  }

  void OnReport(const Message& m) {
    ByteReader r(m.bytes);
    Remote& remote = remotes_[m.from];
    const std::int64_t wanted = r.Int();
    for (std::int64_t n = r.Int(), i = 0; i < n; ++i) {
      deliver_(ReadResult(r));
      --remote.in_flight;
    }
    if (stopping_) return;  // the rank leaves on kTagStop, which is on its way
    std::vector<Chunk> chunks;
    for (std::int64_t i = 0; i < wanted; ++i) {
      std::optional<Chunk> c = queue_.TryTake();
      if (!c) break;
      chunks.push_back(std::move(*c));
    }
    const bool no_more = queue_.drained();
    ByteWriter w;
    w.Int(no_more ? 1 : 0);
    w.Int(static_cast<std::int64_t>(chunks.size()));
    for (const Chunk& c : chunks) WriteChunk(w, c);
    if (!mpi_.Send(m.from, kTagWork, w.bytes())) {
      MarkDone(m.from);
      Fail("rank " + std::to_string(m.from) + " is lost (MPI cannot reach it)", false);
      return;
    }
    remote.in_flight += static_cast<int>(chunks.size());
    // The rank ends when it holds no chunk and rank 0 has none left.
    if (no_more && remote.in_flight == 0) MarkDone(m.from);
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
  bool stopping_ = false;
  std::exception_ptr failure_;
};

/// Rank 0's writer thread: writes the finished chunks of every worker, so
/// that the main thread answers the other ranks at once even while SQLite
/// commits (a commit with a WAL checkpoint took up to 0.4 s here on a loaded
/// machine, and a rank without work waits for the answer).
class WriterThread {
 public:
  explicit WriterThread(OrderedWriter& writer) : writer_(writer), thread_([this] { Run(); }) {}
  ~WriterThread() { Finish(); }
  WriterThread(const WriterThread&) = delete;
  WriterThread& operator=(const WriterThread&) = delete;

  /// Where the workers put finished chunks (and their failures).
  Inbox& inbox() { return inbox_; }
  /// Every chunk is written.
  bool done() const { return done_.load(); }
  std::exception_ptr failure() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return failure_;
  }
  /// Writes what has arrived (what completes whole batches) and ends the thread.
  void Finish() {
    finish_ = true;
    if (thread_.joinable()) thread_.join();
  }

 private:
  void Run() {
    for (;;) {
      const bool last = finish_.load();  // read before taking: nothing arrives after
      for (ChunkResult& r : inbox_.Take(5)) {
        if (failure()) continue;
        try {
          writer_.Add(std::move(r));
        } catch (...) {  // e.g. the disk is full: the main thread stops the build
          std::lock_guard<std::mutex> lock(mutex_);
          failure_ = std::current_exception();
        }
      }
      done_ = writer_.done();
      if (done_ || last) return;
    }
  }

  OrderedWriter& writer_;
  Inbox inbox_;
  mutable std::mutex mutex_;
  std::exception_ptr failure_;
  std::atomic<bool> done_{false};
  std::atomic<bool> finish_{false};
  std::thread thread_;  ///< last: starts once the members above exist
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
  WriterThread written(writer);
  RankServer ranks(mpi, queue, [&](ChunkResult r) { written.inbox().Push(std::move(r)); });
  LocalWorkers local(plan, queue, written.inbox(), threads);
  bool stopping = false;
  Clock::time_point give_up;
  // With other ranks, poll often enough to answer their requests at once.
  const auto nap = std::chrono::microseconds(mpi.size() > 1 ? 500 : 5000);
  for (;;) {
    if (!stopping && ((stop && stop->load()) || written.inbox().failure() || ranks.failure() ||
                      written.failure())) {
      queue.Stop();  // nothing new is handed out; chunks being evaluated are abandoned
      ranks.StopAll();
      stopping = true;
      give_up = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                   std::chrono::duration<double>(kByeTimeoutSeconds));
    }
    const bool local_idle = queue.active() == 0;
    ranks.Poll();
    if (local_idle && ranks.active() == 0 && (written.done() || stopping)) break;
    if (stopping && local_idle && Clock::now() > give_up) {
      mpi.Abandon();  // a rank that does not answer may be dead: MPI_Finalize would hang
      break;
    }
    std::this_thread::sleep_for(nap);
  }
  // The rows of an unfinished transaction are not written: the database
  // holds whole batches (and whole sweeps) only; a rerun recomputes them.
  written.Finish();
  for (const std::exception_ptr& f :
       {written.failure(), written.inbox().failure(), ranks.failure()}) {
    if (f) return f;
  }
  return nullptr;
}

bool Work(const MpiContext& mpi, const BuildPlan& plan, int threads,
          const std::atomic<bool>* stop) {
  WorkQueue queue;  // fed by rank 0's replies
  Inbox inbox;
  LocalWorkers local(plan, queue, inbox, threads);
  // Chunks in hand: one per thread and as many waiting (plus two), so that a
  // thread that finishes finds its next chunk while the request for more is
  // answered, even after a run of cheap chunks (unreachable approaches).
  const int in_hand = 2 * threads + 2;
  ByteWriter results;  // finished chunks not reported yet
  int finished = 0;
  bool asked = false;    // a report is out, its reply not read
  bool no_more = false;  // rank 0 has no more chunks
  bool failed = false;   // a chunk failed; rank 0 was told and will send kTagStop
  for (;;) {
    if (stop && stop->load()) {
      mpi.Abandon();  // the launcher is ending the job (or was asked to)
      return true;    // ~LocalWorkers abandons the chunks in hand
    }
    while (const std::optional<Message> m = mpi.Poll(0)) {
      if (m->tag == kTagStop) {
        queue.Stop();
        mpi.Send(0, kTagBye, {});
        return false;
      }
      ByteReader r(m->bytes);  // kTagWork
      no_more = r.Int() != 0;
      std::vector<Chunk> chunks;
      for (std::int64_t n = r.Int(), i = 0; i < n; ++i) chunks.push_back(ReadChunk(r));
      queue.Push(std::move(chunks));
      if (no_more) queue.Close();
      asked = false;
    }
    const int outstanding = queue.outstanding();  // read before taking the results
    for (const ChunkResult& c : inbox.Take(1)) {
      WriteResult(results, c);
      ++finished;
    }
    if (!failed && inbox.failure()) {
      SendFailure(mpi, inbox.failure());
      failed = true;
    }
    if (asked || failed) continue;
    const int wanted = no_more ? 0 : std::max(0, in_hand - outstanding);
    if (finished > 0 || wanted > 0) {
      ByteWriter w;
      w.Int(wanted);
      w.Int(finished);
      w.Append(results);
      if (!mpi.Send(0, kTagReport, w.bytes())) {
        throw std::runtime_error("rank " + std::to_string(mpi.rank()) + ": rank 0 is lost");
      }
      results = ByteWriter();
      finished = 0;
      asked = true;
    } else if (no_more && outstanding == 0) {
      return false;  // every chunk reported; rank 0 has none left
    }
  }
}

}  // namespace graspx::experience::internal
