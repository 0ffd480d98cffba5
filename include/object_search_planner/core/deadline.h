// The one deadline of the core: a point on the steady clock, built from a time limit in seconds,
// with an optional cancel flag. Solvers stop on expired(), hand what is left to a sub-solve with
// secondsLeft(), and give a stage its share with within(). Header-only: it sits in inner loops.
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>

namespace osp {

class Deadline {
 public:
  using Clock = std::chrono::steady_clock;
  /// Longer limits count as this (31.7 years): steady_clock::now() + 1e10 s overflows its 64-bit
  /// nanoseconds into a time point in the past, which would make a huge limit expire at once.
  /// (validateOptions accepts at most kMaxTimeLimitS = 1e6 s; this guards every other caller.)
  static constexpr double kMaxSeconds = 1e9;

  /// Never expires, is never cancelled.
  Deadline() = default;
  /// `seconds` from now (<= 0 or NaN: already up; clamped to kMaxSeconds).
  explicit Deadline(double seconds, const std::atomic<bool>* cancel = nullptr)
      : Deadline(Clock::now(), seconds, cancel) {}
  /// `seconds` from `start` (a solve's t0 that several deadlines share).
  Deadline(Clock::time_point start, double seconds, const std::atomic<bool>* cancel = nullptr)
      : start_(start), end_(start + span(seconds)), cancel_(cancel) {}
  /// A solve's deadline: options.time_limit_s from now and options.cancel (SolveOptions).
  template <class Options>
  static Deadline of(const Options& options) {
    return Deadline(options.time_limit_s, options.cancel);
  }

  /// The clock alone has reached the end (the cancel flag not read).
  bool timeUp() const { return Clock::now() >= end_; }
  /// The cancel flag is set.
  bool cancelled() const { return cancel_ && cancel_->load(); }
  /// Cancelled or out of time.
  bool expired() const { return cancelled() || timeUp(); }
  /// Seconds until the end, >= 0 (0 once it has passed).
  double secondsLeft() const { return std::max(0.0, std::chrono::duration<double>(end_ - Clock::now()).count()); }
  /// Seconds since the start (construction, or the start given).
  double elapsed() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }
  /// `seconds`, but no more than what is left.
  double cap(double seconds) const { return std::min(seconds, secondsLeft()); }
  /// A sub-deadline: `seconds` from now, but no later than this one; the same cancel flag.
  Deadline within(double seconds) const {
    Deadline d(seconds, cancel_);
    d.end_ = std::min(d.end_, end_);
    return d;
  }
  /// Another deadline from the same start: `seconds` after it (e.g. a share of the limit).
  Deadline fromStart(double seconds) const { return Deadline(start_, seconds, cancel_); }

  Clock::time_point start() const { return start_; }
  Clock::time_point end() const { return end_; }
  const std::atomic<bool>* cancelFlag() const { return cancel_; }

 private:
  static Clock::duration span(double seconds) {
    if (!(seconds > 0)) return Clock::duration::zero();
    return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(std::min(seconds, kMaxSeconds)));
  }

  Clock::time_point start_ = Clock::now();
  Clock::time_point end_ = Clock::time_point::max();
  const std::atomic<bool>* cancel_ = nullptr;
};

}  // namespace osp
