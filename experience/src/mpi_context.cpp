#include "mpi_context.h"

#include <cstdlib>
#include <stdexcept>

#ifdef GRASPX_HAVE_MPI
#define OMPI_SKIP_MPICXX 1  // the C API only
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

#include "graspx/core/input_error.h"

namespace graspx::experience::internal {

std::pair<bool, std::string> DescribeFailure(std::exception_ptr failure) {
  try {
    std::rethrow_exception(failure);
  } catch (const core::InputError& e) {
    return {true, e.what()};
  } catch (const std::exception& e) {
    return {false, e.what()};
  } catch (...) {
    return {false, "unknown exception"};
  }
}

#ifdef GRASPX_HAVE_MPI

namespace {

/// True when an MPI launcher started this process (Open MPI, MPICH/Hydra,
/// PMIx, Slurm's srun with PMI).
bool UnderMpiLauncher() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"}) {
    if (const char* s = std::getenv(v)) {
      if (std::atoi(s) > 1 || std::string(v) == "PMIX_RANK") return true;
    }
  }
  return false;
}

}  // namespace

MpiContext::MpiContext() {
  if (!UnderMpiLauncher()) return;
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (finalized) throw std::logic_error("an MPI build runs once per process");
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (!initialised) {
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  }
  active_ = true;
  // A dead peer is an error to handle (rank 0 then ends the build and
  // reports it), not an abort of this process.
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiContext::~MpiContext() {
  if (active_ && !abandoned_) MPI_Finalize();
}

bool MpiContext::Send(int to, int tag, const std::string& bytes) const {
  return MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, to, tag,
                  MPI_COMM_WORLD) == MPI_SUCCESS;
}

namespace {

Message Receive(const MPI_Status& status) {
  int count = 0;
  MPI_Get_count(&status, MPI_BYTE, &count);
  Message m{status.MPI_SOURCE, status.MPI_TAG, std::string(static_cast<std::size_t>(count), '\0')};
  MPI_Recv(m.bytes.data(), count, MPI_BYTE, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  return m;
}

}  // namespace

std::optional<Message> MpiContext::Poll() const { return Poll(MPI_ANY_SOURCE); }

std::optional<Message> MpiContext::Poll(int from) const {
  if (!active_) return std::nullopt;
  int flag = 0;
  MPI_Status status;
  MPI_Iprobe(from, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
  if (!flag) return std::nullopt;
  return Receive(status);
}

std::vector<std::string> MpiContext::GatherToRoot(const std::string& value) const {
  if (!active_) return {value};
  int n = static_cast<int>(value.size());
  std::vector<int> sizes(size_);
  MPI_Gather(&n, 1, MPI_INT, sizes.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::vector<int> offsets(size_, 0);
  int total = 0;
  for (int r = 0; r < size_; ++r) {
    offsets[r] = total;
    total += sizes[r];
  }
  std::string all(static_cast<std::size_t>(rank_ == 0 ? total : 0), '\0');
  MPI_Gatherv(value.data(), n, MPI_BYTE, all.data(), sizes.data(), offsets.data(), MPI_BYTE, 0,
              MPI_COMM_WORLD);
  std::vector<std::string> out;
  if (rank_ != 0) return out;
  for (int r = 0; r < size_; ++r) out.push_back(all.substr(offsets[r], sizes[r]));
  return out;
}

std::string MpiContext::BroadcastFromRoot(const std::string& value) const {
  if (!active_) return value;
  int n = static_cast<int>(value.size());
  MPI_Bcast(&n, 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::string out = rank_ == 0 ? value : std::string(static_cast<std::size_t>(n), '\0');
  MPI_Bcast(out.data(), n, MPI_BYTE, 0, MPI_COMM_WORLD);
  return out;
}

void MpiContext::Agree(std::exception_ptr failure) const {
  if (!active_) {
    if (failure) std::rethrow_exception(failure);
    return;
  }
  // 0: fine, 1: internal failure, 2: input error.
  const auto [input, message] = failure ? DescribeFailure(failure) : std::pair<bool, std::string>{};
  const int mine = failure ? (input ? 2 : 1) : 0;
  std::vector<int> all(size_);
  MPI_Allgather(&mine, 1, MPI_INT, all.data(), 1, MPI_INT, MPI_COMM_WORLD);
  int first = -1;
  for (int r = 0; r < size_ && first < 0; ++r) {
    if (all[r] != 0) first = r;
  }
  if (first < 0) return;
  if (rank_ != 0 && mine) Send(0, kTagAgree, message);
  std::string text = "rank " + std::to_string(first) + ": ";
  if (rank_ == 0) {
    for (int r = 1; r < size_; ++r) {  // every failed rank sent its message
      if (all[r] == 0) continue;
      MPI_Status status;
      MPI_Probe(r, kTagAgree, MPI_COMM_WORLD, &status);
      const Message m = Receive(status);
      if (r == first) text += m.bytes;
    }
  } else {
    text += "failed (rank 0 reports its message)";
  }
  if (mine) std::rethrow_exception(failure);
  if (all[first] == 2) throw core::InputError(text);
  throw std::runtime_error(text);
}

#else  // one rank

MpiContext::MpiContext() {
  // Started by an MPI launcher as one of several ranks, this build would run
  // alone in every one of them: several writers of one file, or one
  // database per working directory.
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"}) {
    const char* n = std::getenv(v);
    if (n && std::atoi(n) > 1) {
      throw core::InputError(std::string("started as one of ") + n + " MPI ranks (" + v +
                             "), but this graspx was built without MPI: start one process, or "
                             "rebuild graspx with MPI (docs/cluster.md)");
    }
  }
}
MpiContext::~MpiContext() = default;
bool MpiContext::Send(int, int, const std::string&) const {
  throw std::logic_error("MpiContext::Send without MPI");
}
std::optional<Message> MpiContext::Poll() const { return std::nullopt; }
std::optional<Message> MpiContext::Poll(int) const { return std::nullopt; }
std::vector<std::string> MpiContext::GatherToRoot(const std::string& value) const {
  return {value};
}
std::string MpiContext::BroadcastFromRoot(const std::string& value) const { return value; }
void MpiContext::Agree(std::exception_ptr failure) const {
  if (failure) std::rethrow_exception(failure);
}

#endif

}  // namespace graspx::experience::internal
