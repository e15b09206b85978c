#pragma once
// The two roles of a build. Rank 0 serves: its worker threads and the other
// ranks take chunks from one queue on demand, and it writes every finished
// chunk in order. The other ranks work: they ask rank 0 for chunks, evaluate
// them with their threads and send the rows back.
//
// The conversation, rank r != 0 with rank 0:
//   r -> 0 kTagReport {wanted, finished chunks}: one at a time; the next only
//          after the reply. A worker keeps its threads' work plus a few chunks
//          in hand, so that it never waits for a reply.
//   0 -> r kTagWork {no more?, up to `wanted` chunks}: the reply. A worker is
//          done when rank 0 has no more and it has reported every chunk.
//   r -> 0 kTagFailure {input error?, message}: a chunk failed; r waits for
//          kTagStop.
//   0 -> r kTagStop: on a stop request or a failure; r answers kTagBye and
//          leaves, abandoning its chunks (rank 0 writes whole batches only,
//          a rerun redoes the rest).
#include <atomic>
#include <exception>

#include "build_plan.h"
#include "build_writer.h"
#include "mpi_context.h"
#include "work_queue.h"

namespace graspx::experience::internal {

/// How long a stopping rank 0 waits for the other ranks' kTagBye before it
/// gives up on them (a rank that died answers nothing) and leaves without
/// MPI_Finalize. Open MPI's mpirun sends SIGKILL 1 s after SIGTERM.
constexpr double kByeTimeoutSeconds = 0.25;

/// Rank 0: runs `threads` worker threads on `queue` and serves the other
/// ranks until every chunk is written, or until a stop request (`stop`) or a
/// failure, after which the chunks in flight are abandoned, the rows of an
/// unfinished transaction dropped, and the build ends. Returns the first
/// failure (of a thread, of the writer or of a rank), if any.
std::exception_ptr Serve(const MpiContext& mpi, const BuildPlan& plan, WorkQueue& queue,
                         OrderedWriter& writer, int threads, const std::atomic<bool>* stop);

/// Ranks other than 0: asks for chunks until rank 0 has none left or tells
/// this rank to stop. A failure of a chunk goes to rank 0, which reports it.
/// Returns true when this process was asked to stop (`stop`): it then leaves
/// at once, without a word to rank 0 and without MPI_Finalize (the launcher
/// is ending the job).
bool Work(const MpiContext& mpi, const BuildPlan& plan, int threads, const std::atomic<bool>* stop);

}  // namespace graspx::experience::internal
