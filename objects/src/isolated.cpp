// Running an untrusted parser in a forked child process (see isolated.h).
#include "isolated.h"

#include "graspx/core/input_error.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <new>
#include <stdexcept>

#if defined(__SANITIZE_ADDRESS__)
#define GRASPX_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define GRASPX_ASAN 1
#endif
#endif

namespace graspx::objects::internal {
namespace {

// The child's answer: one tag byte, then the payload.
constexpr char kOk = 'O';        // payload: work()'s bytes
constexpr char kBadInput = 'E';  // payload: the std::invalid_argument message
constexpr char kNoMemory = 'M';  // std::bad_alloc
constexpr char kInternal = 'X';  // payload: another exception's message

void WriteAll(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;  // the parent is gone or stopped reading
    data += n;
    size -= static_cast<std::size_t>(n);
  }
}

[[noreturn]] void Child(int fd, const std::function<std::string()>& work,
                        const IsolationLimits& limits) {
  // Bound the child only: rlimits are per process.
#ifdef GRASPX_ASAN
  (void)limits;
#else
  if (limits.memory_bytes > 0) {
    const rlimit as{limits.memory_bytes, limits.memory_bytes};
    ::setrlimit(RLIMIT_AS, &as);
  }
#endif
  const rlimit no_core{0, 0};
  ::setrlimit(RLIMIT_CORE, &no_core);
  // The one-line error contract: whatever the importer (or a sanitizer
  // report about it) would print stays out of the parent's stderr.
  const int null = ::open("/dev/null", O_WRONLY);
  if (null >= 0) ::dup2(null, STDERR_FILENO);
  std::string answer;
  try {
    answer = std::string(1, kOk) + work();
  } catch (const core::InputError& e) {
    answer = std::string(1, kBadInput) + e.what();
  } catch (const std::invalid_argument& e) {
    answer = std::string(1, kBadInput) + e.what();
  } catch (const std::bad_alloc&) {
    answer = std::string(1, kNoMemory);
  } catch (const std::exception& e) {
    answer = std::string(1, kInternal) + e.what();
  } catch (...) {
    answer = std::string(1, kInternal) + "unknown exception";
  }
  WriteAll(fd, answer.data(), answer.size());
  ::close(fd);
  // No destructors, atexit handlers or leak checks: the parent's state was
  // copied, and whatever the importer left behind dies with the child.
  ::_exit(0);
}

double EnvNumber(const char* name, double fallback) {
  const char* v = std::getenv(name);
  if (v == nullptr || *v == '\0') return fallback;
  char* end = nullptr;
  const double x = std::strtod(v, &end);
  return (end != v && *end == '\0' && x > 0) ? x : fallback;
}

}  // namespace

IsolationLimits ImportLimits(std::size_t file_bytes) {
  IsolationLimits limits;
  limits.timeout_s = EnvNumber("GRASPX_IMPORT_TIMEOUT", 10.0 + 0.2 * (file_bytes / 1e6));
  const double pages = static_cast<double>(::sysconf(_SC_PHYS_PAGES));
  const double page = static_cast<double>(::sysconf(_SC_PAGESIZE));
  const double half = pages > 0 && page > 0 ? 0.5 * pages * page : 4.0 * (1ull << 30);
  const double mb =
      EnvNumber("GRASPX_IMPORT_MEMORY_MB", std::min(half, 16.0 * (1ull << 30)) / (1 << 20));
  limits.memory_bytes = static_cast<std::size_t>(mb * (1 << 20));
  return limits;
}

std::string RunIsolated(const std::function<std::string()>& work, const IsolationLimits& limits,
                        const std::string& what) {
  int fds[2];
  if (::pipe(fds) != 0) {
    throw std::runtime_error(what + ": cannot create a pipe: " + std::strerror(errno));
  }
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int err = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    throw std::runtime_error(what + ": cannot start a process: " + std::strerror(err));
  }
  if (pid == 0) {
    ::close(fds[0]);
    Child(fds[1], work, limits);
  }
  ::close(fds[1]);
  std::string answer;
  bool timed_out = false;
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(limits.timeout_s);
  char buffer[1 << 16];
  for (;;) {
    const double left =
        std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
    if (left <= 0) {
      timed_out = true;
      break;
    }
    pollfd p{fds[0], POLLIN, 0};
    const int ready = ::poll(&p, 1, static_cast<int>(std::min(left * 1000.0, 1000.0)) + 1);
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) continue;
    const ssize_t n = ::read(fds[0], buffer, sizeof(buffer));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;  // EOF: the child is done (or dead)
    answer.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(fds[0]);
  if (timed_out) ::kill(pid, SIGKILL);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (timed_out) {
    throw std::invalid_argument(what + ": reading took longer than " +
                                std::to_string(static_cast<int>(limits.timeout_s + 0.5)) +
                                " s (malformed file? GRASPX_IMPORT_TIMEOUT raises the limit)");
  }
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    throw std::invalid_argument(what + ": the importer crashed on it (signal " +
                                std::to_string(sig) + ", " + ::strsignal(sig) +
                                "): malformed file");
  }
  if (answer.empty()) {
    throw std::invalid_argument(what + ": the importer failed on it (exit status " +
                                std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) +
                                "): malformed file");
  }
  const char tag = answer[0];
  answer.erase(0, 1);
  switch (tag) {
    case kOk:
      return answer;
    case kBadInput:
      throw std::invalid_argument(answer);
    case kNoMemory:
      throw std::invalid_argument(what + ": reading it needs more than " +
                                  std::to_string(limits.memory_bytes >> 20) +
                                  " MB of memory (too large, or its header lies about its size; "
                                  "GRASPX_IMPORT_MEMORY_MB raises the limit)");
    default:
      throw std::runtime_error(what + ": " + answer);
  }
}

}  // namespace graspx::objects::internal
