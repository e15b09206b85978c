#pragma once
// The MPI ranks of a build, and the few messages the build needs, behind an
// interface that is one rank when graspx is built without MPI or not started
// by mpirun/srun. Only the calling (main) thread uses MPI
// (MPI_THREAD_FUNNELED); callers poll with short sleeps so that an idle rank
// does not spin a core that a worker thread needs.
#include <exception>
#include <optional>
#include <string>
#include <vector>

namespace graspx::experience::internal {

/// Message tags of a build.
enum Tag : int {
  kTagReport = 1,   ///< worker -> 0: chunks wanted, finished chunks
  kTagWork = 2,     ///< 0 -> worker: the reply to a report: no more?, chunks
  kTagFailure = 3,  ///< worker -> 0: the worker failed (kind, message)
  kTagAgree = 4,    ///< worker -> 0: a failure before the build started
  kTagStop = 5,     ///< 0 -> worker: leave now (a stop or a failure)
  kTagBye = 6,      ///< worker -> 0: the answer to kTagStop; the worker sends nothing more
};

struct Message {
  int from = -1;
  int tag = 0;
  std::string bytes;
};

class MpiContext {
 public:
  /// Initialises MPI when the process was started by an MPI launcher (and
  /// graspx was built with MPI); otherwise one rank.
  /// @throws std::logic_error when MPI was already finalised in this process;
  ///   core::InputError when graspx was built without MPI and a launcher
  ///   started it as one of several ranks.
  MpiContext();
  ~MpiContext();
  MpiContext(const MpiContext&) = delete;
  MpiContext& operator=(const MpiContext&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool active() const { return active_; }

  /// Collective: each rank passes its failure (or none). When any rank
  /// failed, every rank throws: a failed rank its own exception; rank 0, if
  /// it did not fail, "rank <r>: <message>" of the first failed rank; the
  /// others a note naming that rank. core::InputError when the failure was
  /// one, std::runtime_error otherwise.
  void Agree(std::exception_ptr failure) const;
  /// Collective: `value` of every rank, on rank 0 (empty on the others).
  std::vector<std::string> GatherToRoot(const std::string& value) const;
  /// Collective: rank 0's `value` on every rank.
  std::string BroadcastFromRoot(const std::string& value) const;

  /// False when MPI reports an error (e.g. `to` has died; errors are
  /// returned, not fatal).
  bool Send(int to, int tag, const std::string& bytes) const;
  /// This process leaves without MPI_Finalize (which waits for every rank):
  /// for a rank that gave up on ranks that may be dead. The launcher ends the
  /// job.
  void Abandon() const { abandoned_ = true; }
  /// A message that has arrived (from anyone, or from `from`), if any; does
  /// not wait.
  std::optional<Message> Poll() const;
  std::optional<Message> Poll(int from) const;

 private:
  int rank_ = 0;
  int size_ = 1;
  bool active_ = false;
  mutable bool abandoned_ = false;
};

/// (InputError?, message) of a failure, for sending it to rank 0.
std::pair<bool, std::string> DescribeFailure(std::exception_ptr failure);

}  // namespace graspx::experience::internal
