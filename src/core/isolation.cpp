#include "object_search_planner/core/isolation.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <new>

#include "object_search_planner/core/deadline.h"

namespace osp {

namespace {

bool writeAll(int fd, const char* data, std::size_t n) {
  while (n > 0) {
    const ssize_t k = ::write(fd, data, n);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return false;
    data += k;
    n -= static_cast<std::size_t>(k);
  }
  return true;
}

// VmData of this process (bytes), what RLIMIT_DATA counts; 0 when unreadable.
std::uint64_t dataBytes() {
  const int fd = ::open("/proc/self/status", O_RDONLY);
  if (fd < 0) return 0;
  char buf[4096];
  const ssize_t n = ::read(fd, buf, sizeof buf - 1);
  ::close(fd);
  if (n <= 0) return 0;
  buf[n] = 0;
  const char* at = std::strstr(buf, "VmData:");
  return at ? std::strtoull(at + 7, nullptr, 10) * 1024 : 0;
}

// Child: [1 byte: 'R' result | 'E' exception message][payload].
[[noreturn]] void childMain(int fd, const std::function<std::string()>& work, pid_t parent,
                            std::size_t memory_limit_mb) {
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) ::_exit(4);  // the parent died before the line above
  if (memory_limit_mb > 0) {
    const rlim_t limit = static_cast<rlim_t>(dataBytes() + (static_cast<std::uint64_t>(memory_limit_mb) << 20));
    const rlimit r{limit, limit};
    ::setrlimit(RLIMIT_DATA, &r);
  }
  char tag = 'R';
  std::string bytes;
  try {
    bytes = work();
  } catch (const std::bad_alloc&) {
    tag = 'E';
    bytes = "out of memory: the limit of " + std::to_string(memory_limit_mb) + " MiB (max_memory_mb) was reached";
  } catch (const std::exception& e) {
    tag = 'E';
    bytes = e.what();
  } catch (...) {
    tag = 'E';
    bytes = "unknown exception";
  }
  const bool ok = writeAll(fd, &tag, 1) && writeAll(fd, bytes.data(), bytes.size());
  ::close(fd);
  ::_exit(ok ? 0 : 3);  // no atexit handlers, no destructors of the parent's objects
}

std::string describeStatus(int status) {
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    const char* name = ::strsignal(sig);
    return "killed by signal " + std::to_string(sig) + " (" + (name ? name : "?") + ")";
  }
  if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status));
  return "ended abnormally";
}

}  // namespace

IsolatedRun runIsolated(const std::function<std::string()>& work, double timeout_s, const std::atomic<bool>* cancel,
                        std::size_t memory_limit_mb) {
  const pid_t parent = ::getpid();
  IsolatedRun run;
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) {
    run.error = std::string("cannot create a pipe: ") + std::strerror(errno);
    return run;
  }
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    run.error = std::string("cannot fork: ") + std::strerror(errno);
    return run;
  }
  if (pid == 0) {
    ::close(fds[0]);
    childMain(fds[1], work, parent, memory_limit_mb);
  }
  ::close(fds[1]);
  const Deadline deadline(timeout_s);  // the cancel flag is read below, for its own outcome
  std::string bytes;
  bool eof = false, killed = false;
  char buf[1 << 16];
  while (!eof) {
    if (cancel && cancel->load()) {
      run.outcome = IsolatedRun::Outcome::Cancelled;
      run.error = "cancelled";
      killed = true;
      break;
    }
    const double left = deadline.secondsLeft();
    if (left <= 0) {
      run.outcome = IsolatedRun::Outcome::TimedOut;
      run.error = "did not finish within " + std::to_string(timeout_s) + " s and was killed";
      killed = true;
      break;
    }
    pollfd p{fds[0], POLLIN, 0};
    const int wait_ms = cancel ? 10 : static_cast<int>(std::min(left * 1000.0 + 1.0, 1000.0));
    const int r = ::poll(&p, 1, wait_ms);
    if (r < 0 && errno != EINTR) break;
    if (r <= 0) continue;
    const ssize_t k = ::read(fds[0], buf, sizeof buf);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0)
      eof = true;
    else
      bytes.append(buf, static_cast<std::size_t>(k));
  }
  ::close(fds[0]);
  if (killed) ::kill(pid, SIGKILL);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {}
  if (killed) return run;
  if (!(WIFEXITED(status) && WEXITSTATUS(status) == 0) || bytes.empty()) {
    run.outcome = IsolatedRun::Outcome::Crashed;
    run.error = describeStatus(status);
    // Libraries that do not check malloc (CBC) dereference the null a refused allocation returns.
    if (memory_limit_mb > 0 && WIFSIGNALED(status) && (WTERMSIG(status) == SIGSEGV || WTERMSIG(status) == SIGBUS))
      run.error += "; its memory was limited to " + std::to_string(memory_limit_mb) +
                   " MiB (max_memory_mb): an allocation refused there may be the cause";
    return run;
  }
  if (bytes[0] == 'E') {
    run.outcome = IsolatedRun::Outcome::Threw;
    run.error = bytes.substr(1);
    return run;
  }
  run.outcome = IsolatedRun::Outcome::Ok;
  run.payload = bytes.substr(1);
  return run;
}

}  // namespace osp
