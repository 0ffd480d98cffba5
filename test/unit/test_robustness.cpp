// A solver fault never takes the caller down; cancel and time limits hold for the whole call.
#include <gtest/gtest.h>

#include <csignal>
#include <set>
#include <thread>

#include "object_search_planner/core/errors.h"
#include "object_search_planner/core/isolation.h"
#include "object_search_planner/core/solvers/compact_milp.h"
#include "object_search_planner/core/solvers/dmdp_milp.h"
#include "object_search_planner/core/solvers/dp.h"
#include "object_search_planner/core/random_problem.h"
#include "object_search_planner/core/solvers/heuristic.h"
#include "object_search_planner/core/solvers/insertion.h"
#include "object_search_planner/core/solvers/solver.h"
#include "object_search_planner/io/problem_file.h"
#include "test_support.h"

namespace osp {
namespace {

TEST(RunIsolated, ReturnsTheChildsBytes) {
  const IsolatedRun r = runIsolated([] { return std::string("plan\0bytes", 10); }, 30.0);
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.payload, std::string("plan\0bytes", 10));
}

TEST(RunIsolated, LargePayloadsArriveWhole) {
  const IsolatedRun r = runIsolated([] { return std::string(5'000'000, 'x'); }, 30.0);
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.payload.size(), 5'000'000u);
}

// issue 26: a CBC child grew to 10 GB in the node whose max_memory_mb was 1024. The child's
// allocations past the limit fail (here: a work that touches 256 MiB under a 64 MiB limit), the
// caller hears why, and the same work without a limit succeeds.
TEST(Isolation, TheChildsMemoryLimitHolds) {
  // AddressSanitizer's shadow memory counts as terabytes of data: RLIMIT_DATA cannot bound it.
  if (test::kUnderSanitizer) GTEST_SKIP() << "not under AddressSanitizer";
  auto work = [] {
    std::vector<char> big(std::size_t{256} << 20, 1);
    return std::string(1, big[12345]);
  };
  const IsolatedRun limited = runIsolated(work, 60.0, nullptr, 64);
  EXPECT_FALSE(limited.ok());
  // std::bad_alloc says so; under AddressSanitizer its allocator ends the child instead.
  if (limited.outcome == IsolatedRun::Outcome::Threw)
    EXPECT_NE(limited.error.find("out of memory"), std::string::npos) << limited.error;
  else
    EXPECT_EQ(limited.outcome, IsolatedRun::Outcome::Crashed) << limited.error;
  const IsolatedRun free_run = runIsolated(work, 60.0);
  EXPECT_TRUE(free_run.ok()) << free_run.error;
}

// CBC does not check malloc: under a tight max_memory_mb it dies of SIGSEGV, and the caller
// hears that the limit may be why (a 16 MiB compact-milp said only "Segmentation fault").
TEST(RunIsolated, ASegfaultUnderAMemoryLimitNamesTheLimit) {
  if (test::kUnderSanitizer) GTEST_SKIP() << "AddressSanitizer reports a SIGSEGV itself and aborts";
  auto work = []() -> std::string {
    std::raise(SIGSEGV);
    return "unreachable";
  };
  const IsolatedRun limited = runIsolated(work, 30.0, nullptr, 64);
  EXPECT_EQ(limited.outcome, IsolatedRun::Outcome::Crashed);
  EXPECT_NE(limited.error.find("limited to 64 MiB (max_memory_mb)"), std::string::npos) << limited.error;
  const IsolatedRun free_run = runIsolated(work, 30.0);
  EXPECT_EQ(free_run.outcome, IsolatedRun::Outcome::Crashed);
  EXPECT_EQ(free_run.error.find("max_memory_mb"), std::string::npos) << free_run.error;
}

TEST(RunIsolated, AnAbortEndsTheChildOnly) {
  const IsolatedRun r = runIsolated([]() -> std::string { std::abort(); }, 30.0);
  EXPECT_EQ(r.outcome, IsolatedRun::Outcome::Crashed);
  EXPECT_NE(r.error.find("signal " + std::to_string(SIGABRT)), std::string::npos) << r.error;
}

TEST(RunIsolated, AnExceptionBecomesAMessage) {
  const IsolatedRun r = runIsolated([]() -> std::string { throw std::runtime_error("bad model"); }, 30.0);
  EXPECT_EQ(r.outcome, IsolatedRun::Outcome::Threw);
  EXPECT_EQ(r.error, "bad model");
}

TEST(RunIsolated, AHangIsKilledAtTheTimeout) {
  const IsolatedRun r = runIsolated(
      []() -> std::string {
        for (;;) std::this_thread::sleep_for(std::chrono::seconds(1));
      },
      0.2);
  EXPECT_EQ(r.outcome, IsolatedRun::Outcome::TimedOut);
}

TEST(RunIsolated, CancelKillsTheChild) {
  std::atomic<bool> cancel{false};
  std::thread t([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    cancel = true;
  });
  const IsolatedRun r = runIsolated(
      []() -> std::string {
        for (;;) std::this_thread::sleep_for(std::chrono::seconds(1));
      },
      600.0, &cancel);
  t.join();
  EXPECT_EQ(r.outcome, IsolatedRun::Outcome::Cancelled);
}

SearchProblem faultTestProblem(unsigned seed) {
  std::mt19937 rng(seed);
  test::RandomSpec spec;
  spec.max_objects = 6;
  spec.max_viewpoints = 3;
  SearchProblem p;
  do p = test::randomProblem(rng, spec);
  while (p.numObjects() < 3);
  return p;
}

class CbcFaults : public ::testing::TestWithParam<std::string> {};

// compact-milp answers with the heuristic's warm start and names what failed.
TEST_P(CbcFaults, CompactMilpKeepsTheWarmStart) {
  for (unsigned seed = 1; seed <= 3; ++seed) {
    const SearchProblem p = faultTestProblem(seed);
    SolveOptions o;
    o.budget = 0.5 * test::generousBudget(p) / p.numNodes();
    o.time_limit_s = 2.0;
    o.inject_cbc_fault = GetParam();
    SolveOptions ho = o;
    ho.stop_on_stagnation = true;
    ho.time_limit_s = 0.2;
    const SolveResult r = CompactMilpSolver().solve(p, o);
    EXPECT_EQ(r.status, SolveStatus::Feasible) << r.message;
    EXPECT_NE(r.message.find("CBC"), std::string::npos) << r.message;
    EXPECT_NE(r.message.find("not proven optimal"), std::string::npos) << r.message;
    EXPECT_EQ(r.stats.at("cbc_failed"), 1);
    const PlanEvaluation ev = evaluatePlan(p, r.plan);
    ASSERT_TRUE(ev.valid);
    EXPECT_TRUE(fitsBudget(ev.mission_time, o.budget));
    // The fallback is never worse than the DP optimum allows, and not empty when the heuristic had a plan.
    const SolveResult dp = DpSolver().solve(p, o);
    EXPECT_LE(r.reward, dp.reward + 1e-9);
    const SolveResult h = HeuristicSolver().solve(p, ho);
    if (h.reward > 0) {
      EXPECT_GT(r.reward, 0.0);
    }
  }
}

TEST_P(CbcFaults, DmdpMilpSaysWhatFailed) {
  const SearchProblem p = faultTestProblem(4);
  SolveOptions o;
  o.budget = 0.5 * test::generousBudget(p) / p.numNodes();
  o.time_limit_s = 2.0;
  o.inject_cbc_fault = GetParam();
  const SolveResult r = DmdpMilpSolver().solve(p, o);
  EXPECT_NE(r.status, SolveStatus::Optimal);
  EXPECT_NE(r.message.find("CBC"), std::string::npos) << r.message;
  EXPECT_TRUE(evaluatePlan(p, r.plan).valid);
  // The MILP that failed is recorded as not solved, not as proven infeasible.
  ASSERT_FALSE(r.iterations.empty());
  EXPECT_FALSE(r.iterations.back().solved);
}

INSTANTIATE_TEST_SUITE_P(Faults, CbcFaults, ::testing::Values("abort", "segfault", "hang"));

TEST(CbcFaultNames, UnknownIsAnInputError) {
  const SearchProblem p = faultTestProblem(1);
  SolveOptions o;
  o.budget = 10;
  o.inject_cbc_fault = "explode";
  EXPECT_THROW(CompactMilpSolver().solve(p, o), InputError);
}

// The registry: every listed solver has a description and makes itself; other names are refused.
TEST(SolverRegistry, EveryNameMakesThatSolver) {
  const std::vector<std::string> names = solverNames();
  EXPECT_GE(names.size(), 6u);
  for (const std::string& name : names) {
    EXPECT_FALSE(solverDescription(name).empty()) << name;
    EXPECT_EQ(makeSolver(name)->name(), name);
  }
  EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), names.size());  // no duplicates
  EXPECT_TRUE(solverDescription("magic").empty());
  EXPECT_TRUE(test::throwsInputError([] { makeSolver("magic"); }, {"unknown solver 'magic'", "heuristic"}));
}

// A problem the node dumped on scenario.launch: compact-milp's ninth CBC round (16 subtour rows
// added, the warm start as MIP start) failed CbcModel::reducedCostFix()'s assertion in 4 of 5
// runs (the answer was then the warm start, the search over; CBC's own clock makes it vary). Now that round runs again
// without the start and the search goes on: ten rounds (a work limit, not the clock), no fault in the answer.
TEST(CbcAbortFixture, CompactMilpRunsPastTheRoundThatAborted) {
  const SearchProblem p = readProblemFile(std::string(OSP_TEST_DATA_DIR) + "/office_compact_milp_abort.yaml");
  SolveOptions o;
  o.budget = 60;
  o.time_limit_s = 600;  // a guard only: the round limit ends it
  CompactMilpSettings s;
  s.max_cbc_rounds = 10;
  const SolveResult r = CompactMilpSolver(s).solve(p, o);
  EXPECT_EQ(r.stats.count("cbc_failed"), 0u) << r.message;
  EXPECT_EQ(r.message.find("CBC failed"), std::string::npos) << r.message;
  EXPECT_GE(r.stats.at("cbc_rounds"), 10.0) << r.message;
  EXPECT_LE(r.stats.count("cbc_retried_without_start") ? r.stats.at("cbc_retried_without_start") : 0.0, 1.0);
  // Never below the warm start, never above the optimum.
  const SolveResult dp = DpSolver().solve(p, o);
  ASSERT_EQ(dp.status, SolveStatus::Optimal);
  EXPECT_LE(r.reward, dp.reward + 1e-9);
  EXPECT_NE(r.status, SolveStatus::Infeasible);
  EXPECT_GT(r.reward, 0.0);
}

// issue 25: 1e10 s overflowed steady_clock into a past deadline (an empty plan, "time limit
// reached", at once); every solver refuses a limit above kMaxTimeLimitS and names it.
TEST(TimeLimits, AboveTheMaximumEverySolverRefusesIt) {
  const SearchProblem p = faultTestProblem(1);
  for (const std::string& name : solverNames()) {
    SolveOptions o;
    o.budget = 10;
    o.time_limit_s = 1e10;
    EXPECT_TRUE(test::throwsInputError([&] { makeSolver(name)->solve(p, o); }, {"time_limit", "1e6"})) << name;
  }
}

// The heuristic's construction (greedy insertion, O(objects^3)) stops with the deadline: a
// cancel before the solve gives a feasible plan without the full greedy tour behind it.
TEST(HeuristicSetUp, GreedyInsertionStopsWhenAsked) {
  const SearchProblem p = gridMission(60, 2, 5);
  const double budget = 1e9;  // every object fits: the full greedy tour has 60
  EXPECT_EQ(greedyInsertion(p, budget).size(), 60u);
  int polls = 0;
  const std::vector<int> cut = greedyInsertion(p, budget, {}, [&] { return ++polls > 500; });
  EXPECT_LT(cut.size(), 60u);
  EXPECT_GT(cut.size(), 0u);
  EXPECT_TRUE(fitsBudget(tourTime(p, cut), budget));
  std::atomic<bool> cancel{true};
  SolveOptions o;
  o.budget = budget;
  o.cancel = &cancel;
  const SolveResult r = HeuristicSolver().solve(p, o);
  EXPECT_LE(r.mission_time, budget);
  EXPECT_LT(r.plan.steps.size(), 60u) << "the set-up ran to its end despite the cancel";
}

}  // namespace
}  // namespace osp
