// Waiting in rostests: on the wall clock (simulated time may run at any rate, or stop), polling
// a condition until it holds or the timeout passes. Timeouts are generous upper bounds for a
// loaded machine, never measurements: a test must not fail because the machine is slow.
#pragma once

#include <ros/ros.h>

#include <mutex>
#include <utility>

namespace osp_test {

/// Polls pred every 50 ms until it returns true (then true) or `seconds` pass (then pred's last
/// answer). Callbacks run on a spinner thread: pred must read what they write under a lock.
template <typename Pred>
bool waitFor(Pred pred, double seconds) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(seconds);
  while (ros::ok() && ros::WallTime::now() < end) {
    if (pred()) return true;
    ros::WallDuration(0.05).sleep();
  }
  return pred();
}

/// Waits `seconds` during which nothing is expected to happen, for a test that must show an
/// absence (no message, no change). Never a way to wait for something that will happen: wait
/// for that with waitFor.
inline void expectNothingFor(double seconds) { ros::WallDuration(seconds).sleep(); }

/// A value written by a callback (spinner thread) and read by the test thread.
template <typename T>
class Shared {
 public:
  void set(T v) {
    std::lock_guard<std::mutex> l(m_);
    v_ = std::move(v);
  }
  template <typename F>
  void update(F f) {
    std::lock_guard<std::mutex> l(m_);
    f(v_);
  }
  T get() const {
    std::lock_guard<std::mutex> l(m_);
    return v_;
  }

 private:
  mutable std::mutex m_;
  T v_{};
};

}  // namespace osp_test
