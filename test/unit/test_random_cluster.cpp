// The random-cluster generator of bench/ (random_cluster.h, issue 17): deterministic, every node
// in exactly one set, the depot alone in set 0, the Set 1 profit rules, a positive TMAX below
// the GTSP tour it came from.
#include <gtest/gtest.h>

#include <set>
#include <sstream>

#include "../../bench/random_cluster.h"
#include "object_search_planner/core/solvers/dp.h"

using namespace osp;
namespace rc = osp::random_cluster;

namespace {

// A Set 1-shaped file of 30 nodes on a grid, 5 sets besides the depot.
std::string baseText() {
  std::ostringstream s;
  s << "NAME: 5grid30_T40_p1\nTYPE: TSP\nCOMMENT: test\nDIMENSION: 30\nTMAX: 100\nSETS: 6\n"
       "EDGE_WEIGHT_TYPE: CEIL_2D\nNODE_COORD_SECTION\n";
  for (int v = 1; v <= 30; ++v) s << v << " " << (v % 6) * 10.0 << " " << (v / 6) * 10.0 << "\n";
  s << "GTSP_SET_SECTION: set_id set_profit id-vertex-list\n0 0 1\n";
  for (int k = 1; k <= 5; ++k) {
    s << k << " 1";
    for (int v = 2 + (k - 1) * 6; v < std::min(31, 2 + k * 6); ++v) s << " " << v;
    s << "\n";
  }
  return s.str();
}

}  // namespace

TEST(RandomCluster, P2RuleReproducesSet1Profits) {
  // 11berlin52's p2 sets {13,14,52} = 142, {33} = 54, {47} = 28, {2,7,42} = 194.
  EXPECT_EQ(rc::nodeProfitP2(13) + rc::nodeProfitP2(14) + rc::nodeProfitP2(52), 142);
  EXPECT_EQ(rc::nodeProfitP2(33), 54);
  EXPECT_EQ(rc::nodeProfitP2(47), 28);
  EXPECT_EQ(rc::nodeProfitP2(2) + rc::nodeProfitP2(7) + rc::nodeProfitP2(42), 194);
}

TEST(RandomCluster, EveryNodeInExactlyOneSetNoneEmpty) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const auto sets = rc::randomSets(30, 5, seed);
    ASSERT_EQ(sets.size(), 6u);
    EXPECT_EQ(sets[0], std::vector<int>{1});
    std::multiset<int> seen;
    for (const auto& s : sets) {
      EXPECT_FALSE(s.empty());
      seen.insert(s.begin(), s.end());
    }
    ASSERT_EQ(seen.size(), 30u);
    for (int v = 1; v <= 30; ++v) EXPECT_EQ(seen.count(v), 1u) << "node " << v << " seed " << seed;
  }
  EXPECT_NE(rc::randomSets(30, 5, 1), rc::randomSets(30, 5, 2));
}

TEST(RandomCluster, FileIsDeterministicAndValid) {
  const auto base = rc::parseBase(baseText());
  EXPECT_EQ(base.name, "5grid30");
  EXPECT_EQ(base.num_sets, 5u);
  double tour = 0, again = 0;
  const std::string a = rc::makeFile(base, 3, 60, 2, 50, &tour);
  const std::string b = rc::makeFile(base, 3, 60, 2, 50, &again);
  EXPECT_EQ(a, b);  // same bytes
  EXPECT_EQ(tour, again);
  const SearchProblem p = parseSop(a, "generated");
  EXPECT_EQ(p.numObjects(), 5u);
  EXPECT_EQ(p.numViewpoints(), 29u);  // every node but the depot
  ASSERT_TRUE(p.budget);
  EXPECT_GT(*p.budget, 0.0);
  EXPECT_EQ(*p.budget, std::floor(0.6 * tour));
  // p2: the set profits add up to the node profits of nodes 2..30.
  long total = 0;
  for (int v = 2; v <= 30; ++v) total += rc::nodeProfitP2(v);
  EXPECT_DOUBLE_EQ(p.maxReward(), static_cast<double>(total));
  // p1 of the same clustering: set sizes.
  const SearchProblem p1 = parseSop(rc::makeFile(base, 3, 60, 1, 50), "generated p1");
  EXPECT_DOUBLE_EQ(p1.maxReward(), 29.0);
}

TEST(RandomCluster, GtspTourVisitsEverySetAndIsOptimalOnATinyProblem) {
  const auto base = rc::parseBase(baseText());
  const auto sets = rc::randomSets(30, 5, 7);
  const SearchProblem p = parseSop(rc::sopText(base, "x", "", 1e12, sets, 1), "x");
  std::vector<int> tour;
  const double t = rc::gtspTourTime(p, 100, 7, &tour);
  ASSERT_EQ(tour.size(), 5u);
  std::set<int> objects;
  for (int w : tour) objects.insert(p.objectOf(w));
  EXPECT_EQ(objects.size(), 5u);
  EXPECT_DOUBLE_EQ(t, tourTime(p, tour));
  // Optimal on so small a problem: the exact DP collects every set within the tour's time and
  // not within less (CEIL_2D travel times are integers).
  SolveOptions o;
  o.budget = t;
  o.time_limit_s = 20;
  EXPECT_DOUBLE_EQ(DpSolver().solve(p, o).reward, p.maxReward());
  o.budget = t - 0.5;
  EXPECT_LT(DpSolver().solve(p, o).reward, p.maxReward());
}
