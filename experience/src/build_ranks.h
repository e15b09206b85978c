#pragma once
// The two roles of a build. Rank 0 serves: its worker threads and the other
// ranks take chunks from one queue on demand, and it writes every finished
// chunk in order. The other ranks work: they ask rank 0 for chunks, evaluate
// them with their threads and send the rows back with the next request.
#include <atomic>
#include <exception>

#include "build_plan.h"
#include "build_writer.h"
#include "mpi_context.h"
#include "work_queue.h"

namespace graspx::experience::internal {

/// Rank 0: runs `threads` worker threads on `queue` and serves the other
/// ranks until every chunk is written, or until a stop request (`stop`) or a
/// failure, after which the chunks in flight are collected, the rows of an
/// unfinished transaction dropped, and the build ends. Returns the first failure (of a thread or of
/// a rank), if any.
std::exception_ptr Serve(const MpiContext& mpi, const BuildPlan& plan, WorkQueue& queue,
                         OrderedWriter& writer, int threads, const std::atomic<bool>* stop);

/// Ranks other than 0: asks for chunks until rank 0 has none left.
/// @throws whatever evaluating a chunk throws (after telling rank 0).
void Work(const MpiContext& mpi, const BuildPlan& plan, int threads);

}  // namespace graspx::experience::internal
