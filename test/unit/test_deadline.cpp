// The core's Deadline (core/deadline.h) and the heuristic's throttled view of it (vns.h). No test
// waits on the clock: a deadline that is up is one of zero seconds or one whose start lies in
// the past, and one that is not up has a limit that no test run reaches.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>

#include "object_search_planner/core/deadline.h"
#include "object_search_planner/core/solvers/detail/vns.h"
#include "object_search_planner/core/solvers/solver.h"

using namespace osp;
using Clock = Deadline::Clock;

namespace {

constexpr double kDay = 86400.0;

Clock::time_point secondsAgo(double s) {
  return Clock::now() - std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

}  // namespace

TEST(Deadline, ALongLimitIsNotUpAndCountsDown) {
  const Deadline d(kDay);
  EXPECT_FALSE(d.expired());
  EXPECT_FALSE(d.timeUp());
  EXPECT_FALSE(d.cancelled());
  EXPECT_GT(d.secondsLeft(), 0.0);
  EXPECT_LE(d.secondsLeft(), kDay);
  EXPECT_GE(d.elapsed(), 0.0);
  EXPECT_EQ(d.end() - d.start(), std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(kDay)));
}

TEST(Deadline, ZeroNegativeAndNanLimitsAreUpAtOnce) {
  for (double s : {0.0, -1.0, -1e300, std::numeric_limits<double>::quiet_NaN()}) {
    const Deadline d(s);
    EXPECT_TRUE(d.timeUp()) << s;
    EXPECT_TRUE(d.expired()) << s;
    EXPECT_EQ(d.secondsLeft(), 0.0) << s;
    EXPECT_EQ(d.end(), d.start()) << s;
  }
}

TEST(Deadline, AStartInThePastIsUpWithNothingLeft) {
  const Deadline d(secondsAgo(10.0), 5.0);
  EXPECT_TRUE(d.timeUp());
  EXPECT_EQ(d.secondsLeft(), 0.0);
  EXPECT_GE(d.elapsed(), 10.0);
  const Deadline later(secondsAgo(10.0), kDay);
  EXPECT_FALSE(later.timeUp());
  EXPECT_GT(later.secondsLeft(), kDay - 11.0);
  EXPECT_LE(later.secondsLeft(), kDay - 10.0);
}

// now() + 1e10 s overflows steady_clock's int64 nanoseconds into the past: such limits count as
// kMaxSeconds, so a huge limit never expires at once (the bug validateOptions' 1e6 s cap fixed).
TEST(Deadline, HugeLimitsAreClampedNotOverflowed) {
  for (double s : {1e10, 1e15, 1e300, std::numeric_limits<double>::infinity()}) {
    const Deadline d(s);
    EXPECT_FALSE(d.expired()) << s;
    EXPECT_GT(d.end(), d.start()) << s;
    EXPECT_EQ(d.end() - d.start(),
              std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(Deadline::kMaxSeconds)))
        << s;
    EXPECT_GT(d.secondsLeft(), 0.99 * Deadline::kMaxSeconds) << s;
    EXPECT_LE(d.secondsLeft(), Deadline::kMaxSeconds) << s;
  }
}

TEST(Deadline, DefaultNeverExpires) {
  const Deadline d;
  EXPECT_FALSE(d.expired());
  EXPECT_EQ(d.end(), Clock::time_point::max());
  EXPECT_EQ(d.cancelFlag(), nullptr);
  EXPECT_GT(d.secondsLeft(), Deadline::kMaxSeconds);
  EXPECT_EQ(d.cap(3.0), 3.0);
}

TEST(Deadline, TheCancelFlagExpiresItButNotTheClock) {
  std::atomic<bool> cancel{false};
  const Deadline d(kDay, &cancel);
  EXPECT_FALSE(d.expired());
  cancel = true;
  EXPECT_TRUE(d.cancelled());
  EXPECT_TRUE(d.expired());
  EXPECT_FALSE(d.timeUp());
  EXPECT_GT(d.secondsLeft(), 0.0);
  cancel = false;
  EXPECT_FALSE(d.expired());
}

TEST(Deadline, OfSolveOptionsTakesTheLimitAndTheCancelFlag) {
  std::atomic<bool> cancel{false};
  SolveOptions o;
  o.time_limit_s = 2 * kDay;
  o.cancel = &cancel;
  const Deadline d = Deadline::of(o);
  EXPECT_EQ(d.cancelFlag(), &cancel);
  EXPECT_GT(d.secondsLeft(), kDay);
  EXPECT_LE(d.secondsLeft(), 2 * kDay);
  cancel = true;
  EXPECT_TRUE(d.expired());
  o.cancel = nullptr;
  o.time_limit_s = 0.0;
  EXPECT_TRUE(Deadline::of(o).expired());
}

TEST(Deadline, WithinIsTheEarlierEndAndKeepsTheCancelFlag) {
  std::atomic<bool> cancel{false};
  const Deadline d(kDay, &cancel);
  const Deadline longer = d.within(2 * kDay);
  EXPECT_EQ(longer.end(), d.end());  // never past the parent
  EXPECT_EQ(longer.cancelFlag(), &cancel);
  const Deadline shorter = d.within(60.0);
  EXPECT_LT(shorter.end(), d.end());
  EXPECT_LE(shorter.secondsLeft(), 60.0);
  EXPECT_FALSE(shorter.expired());
  EXPECT_TRUE(d.within(0.0).timeUp());
  EXPECT_FALSE(d.timeUp());
  cancel = true;
  EXPECT_TRUE(shorter.expired());
  // A parent already up stays up in every sub-deadline.
  const Deadline up(secondsAgo(2.0), 1.0);
  EXPECT_TRUE(up.within(kDay).timeUp());
  EXPECT_EQ(up.within(kDay).secondsLeft(), 0.0);
}

TEST(Deadline, FromStartSharesTheStart) {
  const Deadline d(kDay);
  const Deadline share = d.fromStart(0.85 * kDay);
  EXPECT_EQ(share.start(), d.start());
  EXPECT_LT(share.end(), d.end());
  EXPECT_EQ(share.end() - share.start(),
            std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(0.85 * kDay)));
}

TEST(Deadline, CapNeverGivesMoreThanIsLeft) {
  const Deadline d(kDay);
  EXPECT_EQ(d.cap(5.0), 5.0);
  EXPECT_LE(d.cap(2 * kDay), kDay);
  EXPECT_GT(d.cap(2 * kDay), kDay - 60.0);
  EXPECT_EQ(Deadline(0.0).cap(5.0), 0.0);
}

// The heuristic's view reads the deadline on every 16th call only, and once up stays up.
TEST(ThrottledDeadline, ReadsEverySixteenthCallAndStaysUp) {
  std::atomic<bool> cancel{false};
  SolveOptions o;
  o.time_limit_s = kDay;
  o.cancel = &cancel;
  vns::ThrottledDeadline t(o);
  for (int i = 0; i < 32; ++i) EXPECT_FALSE(t.timeUp()) << i;
  cancel = true;
  for (int i = 1; i < 16; ++i) EXPECT_FALSE(t.timeUp()) << i;  // calls 33..47: not read
  EXPECT_TRUE(t.timeUp());                                     // call 48 reads it
  cancel = false;
  for (int i = 0; i < 40; ++i) EXPECT_TRUE(t.timeUp()) << i;
}
