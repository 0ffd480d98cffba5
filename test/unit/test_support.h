// Shared test helpers, by topic: random instances; the brute-force reference; solving; expected
// InputErrors; temporary files; the shared benchmark data. Add new helpers under their topic.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "object_search_planner/core/errors.h"
#include "object_search_planner/core/problem.h"
#include "object_search_planner/core/solvers/solver.h"

namespace osp::test {

// ---------------------------------------------------------------- random instances

struct RandomSpec {
  int max_objects = 6;
  int max_viewpoints = 3;
  bool unit_rewards = false;  ///< r = 1, p = 1 (the paper's deterministic case)
  bool symmetric = false;
};

/// Random problem with an asymmetric, non-metric matrix (some zero and some long arcs).
inline SearchProblem randomProblem(std::mt19937& rng, const RandomSpec& spec = {}) {
  std::uniform_int_distribution<int> n_obj(1, spec.max_objects), n_vp(1, spec.max_viewpoints);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  SearchProblem p;
  p.name = "random";
  const int n = n_obj(rng);
  for (int i = 0; i < n; ++i) {
    SearchObject o;
    o.id = "o" + std::to_string(i);
    o.reward = spec.unit_rewards ? 1.0 : (u01(rng) < 0.5 ? 1.0 : 0.5 + 2.5 * u01(rng));
    const int m = n_vp(rng);
    for (int j = 0; j < m; ++j) {
      Viewpoint v;
      v.pose = {10 * u01(rng), 10 * u01(rng), 0.0};
      v.observe_time = u01(rng) < 0.3 ? 0.0 : 2.0 * u01(rng);
      v.p_success = spec.unit_rewards ? 1.0 : (u01(rng) < 0.3 ? 1.0 : 0.1 + 0.9 * u01(rng));
      o.viewpoints.push_back(v);
    }
    p.objects.push_back(o);
  }
  std::size_t nodes = 1;
  for (const auto& o : p.objects) nodes += o.viewpoints.size();
  auto& m = p.travelMatrix();
  m.assign(nodes * nodes, 0.0);
  for (std::size_t a = 0; a < nodes; ++a)
    for (std::size_t b = 0; b < nodes; ++b) {
      if (a == b) continue;
      if (spec.symmetric && b < a) {
        m[a * nodes + b] = m[b * nodes + a];
        continue;
      }
      const double x = u01(rng);
      m[a * nodes + b] = x < 0.1 ? 0.0 : (x < 0.2 ? 30.0 * u01(rng) : 10.0 * u01(rng));
    }
  p.finalize();
  return p;
}

/// Sum of every arc out of every node: no plan takes longer than this plus all observations.
inline double generousBudget(const SearchProblem& p) {
  double total = 0.0;
  for (double t : p.travelMatrix()) total += t;
  for (const auto& o : p.objects)
    for (const auto& v : o.viewpoints) total += v.observe_time;
  return total + 1.0;
}

// ---------------------------------------------------------------- brute-force reference

struct BruteForceResult {
  bool found = false;
  std::vector<int> nodes;
  double reward = 0.0;
  double time = 0.0;
};

/// Enumerates every ordered plan (at most one viewpoint per object) and keeps the optimum of
/// doc/DESIGN.md section 3: with min_reward == 0 the lexicographic (max reward, min time) plan within
/// the budget; otherwise the fastest plan within the budget reaching min_reward.
inline BruteForceResult bruteForce(const SearchProblem& p, double budget, double min_reward = 0.0) {
  BruteForceResult best;
  std::vector<int> seq;
  std::vector<char> used(p.numObjects(), 0);
  const int n = static_cast<int>(p.numNodes());
  std::function<void(int, double, double)> dfs = [&](int here, double t, double r) {
    const double total = seq.empty() ? 0.0 : t + p.travel(here, 0);
    if (fitsBudget(total, budget)) {
      bool better;
      if (min_reward > 0)
        better = rewardReaches(r, min_reward) && (!best.found || total < best.time - toleranceFor(best.time));
      else
        better = !best.found || lexBetter(r, total, best.reward, best.time);
      if (better) best = {true, seq, r, total};
    }
    for (int w = 1; w < n; ++w) {
      const int obj = p.objectOf(w);
      if (used[obj]) continue;
      used[obj] = 1;
      seq.push_back(w);
      dfs(w, t + p.travel(here, w) + p.observeTime(w), r + p.nodeReward(w));
      seq.pop_back();
      used[obj] = 0;
    }
  };
  dfs(0, 0.0, 0.0);
  return best;
}

/// The optimum's plan without its last stop, when that fits the budget and is strictly worse:
/// an incumbent one step short, so that a solver's bounds prune against a strong one.
inline std::optional<Plan> oneStepShort(const SearchProblem& p, const BruteForceResult& optimum, double budget) {
  if (optimum.nodes.size() < 2) return std::nullopt;
  const Plan shorter = planFromNodes(p, std::vector<int>(optimum.nodes.begin(), optimum.nodes.end() - 1));
  const PlanEvaluation ev = evaluatePlan(p, shorter);
  if (!ev.valid || !fitsBudget(ev.mission_time, budget) || ev.reward >= optimum.reward - 1e-9) return std::nullopt;
  return shorter;
}

inline bool near(double a, double b) { return std::abs(a - b) <= 1e-7 * (1.0 + std::abs(a) + std::abs(b)); }

// ---------------------------------------------------------------- solving

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define OSP_TEST_SANITIZED 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) && !defined(OSP_TEST_SANITIZED)
#define OSP_TEST_SANITIZED 1
#endif
/// Under AddressSanitizer (scripts/test --sanitize) every CBC child costs 10-20 times its plain
/// time (copy-on-write faults on the sanitizer's heap after the fork): the heaviest property
/// tests run a share of their instances there, the same code paths, fewer random draws.
#ifdef OSP_TEST_SANITIZED
inline constexpr bool kUnderSanitizer = true;
#else
inline constexpr bool kUnderSanitizer = false;
#endif
inline int trialsFor(int plain, int sanitized) { return kUnderSanitizer ? sanitized : plain; }
/// A time limit that is a guard against a hang, never the stop: a test of work limits or of
/// exactness must not depend on the machine's speed (a sanitized run on a loaded machine took
/// over 60 s for one iterative call).
inline constexpr double kGuardSeconds = 3600.0;

/// Solves with the named solver; everything not given is SolveOptions' default.
/// stop_on_stagnation: the heuristic stops on iterations, not the clock (CPU-independent).
inline SolveResult solveWith(const std::string& solver, const SearchProblem& p, double budget, double min_reward = 0.0,
                             double time_limit_s = 60.0, bool stop_on_stagnation = true,
                             const std::string& strategy = "") {
  SolveOptions o;
  o.budget = budget;
  o.min_reward = min_reward;
  o.time_limit_s = time_limit_s;
  o.stop_on_stagnation = stop_on_stagnation;
  o.strategy = strategy;
  return makeSolver(solver)->solve(p, o);
}

// ---------------------------------------------------------------- expected InputErrors

/// f() throws an InputError whose message contains every needle; use as
/// EXPECT_TRUE(throwsInputError([&] { ... }, {"field"})) so a failure points at the caller.
template <class F>
::testing::AssertionResult throwsInputError(F&& f, std::initializer_list<std::string> needles) {
  try {
    f();
  } catch (const InputError& e) {
    const std::string msg = e.what();
    for (const std::string& n : needles)
      if (msg.find(n) == std::string::npos)
        return ::testing::AssertionFailure() << "InputError '" << msg << "' does not mention '" << n << "'";
    return ::testing::AssertionSuccess() << msg;
  } catch (const std::exception& e) {
    return ::testing::AssertionFailure() << "expected an InputError, got another exception: " << e.what();
  }
  return ::testing::AssertionFailure() << "expected an InputError, nothing was thrown";
}

/// The message of the InputError f() throws, or "" when it throws none.
template <class F>
std::string inputErrorMessage(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// ---------------------------------------------------------------- temporary files

/// A fresh directory under the system's temporary directory, unique to this process and tag,
/// removed with everything in it when the object goes.
class TempDir {
 public:
  explicit TempDir(const std::string& tag)
      : path_(std::filesystem::temp_directory_path() / ("osp_" + tag + "_" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  /// The path of `name` in the directory (not created).
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  /// Writes `text` to `name` in the directory and returns its path.
  std::string write(const std::string& name, const std::string& text) const {
    const std::string f = file(name);
    std::ofstream(f, std::ios::binary) << text;
    return f;
  }

 private:
  std::filesystem::path path_;
};

// ---------------------------------------------------------------- shared benchmark data

/// Directory of the shared benchmark data, or "" when it is not beside the repository.
inline std::string sharedDir() {
  if (const char* env = std::getenv("OSP_SHARED_DIR")) return env;
  return OSP_SHARED_DIR;
}

}  // namespace osp::test
