// Runs work that may abort, crash or hang (a third-party solver: Debian's CBC keeps its asserts)
// in a forked child process, so that no fault inside it can take the caller down. The child
// returns its result as bytes through a pipe; the parent waits at most `timeout_s` (then kills
// the child) and can be cancelled.
#pragma once

#include <atomic>
#include <cstdint>
#include <cstring>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace osp {

struct IsolatedRun {
  enum class Outcome { Ok, Crashed, TimedOut, Cancelled, Threw };
  Outcome outcome = Outcome::Crashed;
  std::string payload;  ///< what the work returned (Ok only)
  std::string error;    ///< what went wrong, for a message: "killed by signal 6 (Aborted)", ...
  bool ok() const { return outcome == Outcome::Ok; }
};

/// Calls `work` in a forked child and returns its bytes. The child never returns into the
/// caller's code: it ends with _exit. `cancel` (optional) is polled every 10 ms; set, the child
/// is killed and the outcome is Cancelled. With `memory_limit_mb` > 0 the child may allocate at
/// most that much more than the caller had (RLIMIT_DATA: heap and private mappings); past it
/// the work fails (Threw, "out of memory: ...", or Crashed; not under AddressSanitizer, whose
/// shadow memory already counts as terabytes of data). The child dies with the thread
/// that started it (PR_SET_PDEATHSIG), so a killed node leaves no solver running. Never throws
/// for a fault of the child.
IsolatedRun runIsolated(const std::function<std::string()>& work, double timeout_s,
                        const std::atomic<bool>* cancel = nullptr, std::size_t memory_limit_mb = 0);

/// Little helpers for the byte payload (native layout: parent and child are the same binary).
class ByteWriter {
 public:
  template <typename T>
  void put(const T& v) {
    bytes_.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <typename T>
  void putVector(const std::vector<T>& v) {
    put<std::uint64_t>(v.size());
    if (!v.empty()) bytes_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  std::string take() { return std::move(bytes_); }

 private:
  std::string bytes_;
};

class ByteReader {
 public:
  explicit ByteReader(const std::string& bytes) : bytes_(bytes) {}
  /// Throws std::runtime_error when the payload is shorter than what is read.
  template <typename T>
  T get() {
    T v;
    need(sizeof(T));
    std::memcpy(&v, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  template <typename T>
  std::vector<T> getVector() {
    const auto n = get<std::uint64_t>();
    if (n > bytes_.size()) throw std::runtime_error("isolated run: corrupt payload");
    need(n * sizeof(T));
    std::vector<T> v(n);
    if (n > 0) std::memcpy(v.data(), bytes_.data() + pos_, n * sizeof(T));  // data() may be null when empty
    pos_ += n * sizeof(T);
    return v;
  }

 private:
  void need(std::size_t k) const {
    if (pos_ + k > bytes_.size()) throw std::runtime_error("isolated run: truncated payload");
  }
  const std::string& bytes_;
  std::size_t pos_ = 0;
};

}  // namespace osp
