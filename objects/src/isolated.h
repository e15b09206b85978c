#pragma once
/// @file
/// Running an untrusted parser in a child process (private to objects/).
///
/// assimp's importers crash (SIGSEGV, failed ai_assert -> SIGABRT), hang or
/// allocate without bound on some malformed files (docs/reliability.md lists
/// the ones the fuzzers found). Running the import in a forked child turns
/// each of those into an error the caller can report, and the parent process
/// stays intact.
#include <functional>
#include <string>

namespace graspx::objects::internal {

/// Limits of one isolated run.
struct IsolationLimits {
  double timeout_s = 10.0;  ///< wall-clock time before the child is killed (s)
  /// Address-space limit of the child (bytes, 0 = none). Not applied in
  /// AddressSanitizer builds (its shadow memory needs terabytes of address
  /// space; its allocator refuses absurd sizes itself).
  std::size_t memory_bytes = 0;
};

/// Default limits for importing a file of `file_bytes` bytes: 10 s + 0.2 s
/// per MB, and half the physical memory (at most 16 GiB). The environment
/// variables GRASPX_IMPORT_TIMEOUT (s) and GRASPX_IMPORT_MEMORY_MB override.
IsolationLimits ImportLimits(std::size_t file_bytes);

/// Runs `work` in a forked child and returns the bytes it returned.
/// `work` reports bad input by throwing std::invalid_argument: its message
/// is rethrown in the parent as std::invalid_argument. A child that dies of
/// a signal, exits without an answer, runs out of memory (std::bad_alloc)
/// or exceeds the time limit makes this throw std::invalid_argument with
/// `what` followed by the reason (e.g. "the importer crashed (signal 11,
/// Segmentation fault)"). Any other exception of `work` is rethrown in the
/// parent as std::runtime_error (an internal failure).
/// @throws std::runtime_error when no child process can be started.
std::string RunIsolated(const std::function<std::string()>& work, const IsolationLimits& limits,
                        const std::string& what);

}  // namespace graspx::objects::internal
