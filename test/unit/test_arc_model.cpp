// The arc model of one tour (src/core/solvers/arc_model.h, internal) that compact-milp and the LP bounds
// share: its column numbering, its degree rows, the GSECs at integer points and from the lazy
// generator, and the LP cut loop closing a subtour that the LP alone would take.
#include <gtest/gtest.h>

#include <coin/OsiCuts.hpp>

#include <algorithm>
#include <vector>

#include "core/solvers/arc_model.h"

using namespace osp;

namespace {

arc::Columns allOf(std::size_t n) {
  return arc::makeColumns(
      n, [](std::size_t) { return true; }, [](std::size_t, std::size_t) { return true; });
}

// A point of allOf(4) with y for the nodes given and x = 1 on the arcs given.
std::vector<double> pointWith(const arc::Columns& c, const std::vector<int>& nodes,
                              const std::vector<std::pair<int, int>>& arcs) {
  std::vector<double> s(c.cols, 0.0);
  for (int v : nodes) s[c.y_col[v]] = 1.0;
  for (const auto& [u, w] : arcs) s[c.arc_col[u * c.n + w]] = 1.0;
  return s;
}

}  // namespace

TEST(ArcModel, ColumnsAreYThenArcsRowMajor) {
  const arc::Columns c = allOf(4);
  EXPECT_EQ(c.y_col, (std::vector<int>{-1, 0, 1, 2}));
  EXPECT_EQ(c.first_arc, 3);
  EXPECT_EQ(c.arcs.size(), 12u);  // every ordered pair u != w
  EXPECT_EQ(c.cols, 15);
  for (std::size_t a = 0; a < c.arcs.size(); ++a) {
    EXPECT_EQ(c.arc_col[c.arcs[a].first * 4 + c.arcs[a].second], c.arcColumn(a));
    if (a > 0) {
      EXPECT_LT(c.arcs[a - 1], c.arcs[a]);
    }
  }
  for (std::size_t v = 0; v < 4; ++v) EXPECT_EQ(c.arc_col[v * 4 + v], -1);
}

TEST(ArcModel, ADroppedNodeHasNoColumnAndNoArcs) {
  const arc::Columns c = arc::makeColumns(
      4, [](std::size_t v) { return v != 2; }, [](std::size_t u, std::size_t w) { return !(u == 1 && w == 3); });
  EXPECT_EQ(c.y_col, (std::vector<int>{-1, 0, -1, 1}));
  for (const auto& [u, w] : c.arcs) {
    EXPECT_NE(u, 2);
    EXPECT_NE(w, 2);
    EXPECT_FALSE(u == 1 && w == 3);
  }
  EXPECT_EQ(c.arcs.size(), 5u);  // 0-1, 0-3, 1-0, 3-0, 3-1
  EXPECT_EQ(c.cols, 7);
}

TEST(ArcModel, DegreeRowsInEitherOrder) {
  const arc::Columns c = allOf(4);
  arc::Rows linked, start_first;
  arc::addDegreeRows(c, linked);
  arc::addDegreeRows(c, start_first, {/*start_rows_first=*/true, /*link_to_start=*/false});
  // 2 per visited node, the start's balance and its single departure, then (linked) y_v <= out(0).
  ASSERT_EQ(linked.rows.size(), 2u * 3 + 2 + 3);
  ASSERT_EQ(start_first.rows.size(), 2u * 3 + 2);
  auto isBalance = [&](const arc::Row& r) {
    int plus = 0, minus = 0;
    for (const auto& [col, v] : r) (v > 0 ? plus : minus)++;
    return plus == 3 && minus == 3;
  };
  EXPECT_TRUE(isBalance(start_first.rows[0]));
  EXPECT_EQ(start_first.ub[1], 1.0);
  EXPECT_TRUE(isBalance(linked.rows[6]));
  EXPECT_EQ(linked.ub[7], 1.0);
  for (std::size_t r = 8; r < linked.rows.size(); ++r) EXPECT_EQ(linked.ub[r], 0.0);
  // out(1) - y_1 = 0: the three arcs out of node 1, then y_1.
  const arc::Row& out1 = linked.rows[0];
  ASSERT_EQ(out1.size(), 4u);
  EXPECT_EQ(out1.back(), (std::pair<int, double>{c.y_col[1], -1.0}));
}

TEST(ArcModel, IntegerPointsWithASubtourGetACut) {
  const arc::Columns c = allOf(4);
  std::vector<double> y, x;
  const std::vector<double> subtour = pointWith(c, {1, 2}, {{1, 2}, {2, 1}});
  const std::vector<SubtourCut> cuts = arc::integerSubtourCuts(c, subtour.data(), y, x);
  ASSERT_FALSE(cuts.empty());
  EXPECT_EQ(cuts[0].set, (std::vector<int>{1, 2}));
  const std::vector<double> tour = pointWith(c, {1, 2}, {{0, 1}, {1, 2}, {2, 0}});
  EXPECT_TRUE(arc::integerSubtourCuts(c, tour.data(), y, x).empty());
  EXPECT_EQ(x[1 * 4 + 2], 1.0);
  EXPECT_EQ(y[3], 0.0);
}

TEST(ArcModel, TheLazyGeneratorCutsTheSubtourOfTheFullModelOnly) {
  const arc::Columns c = allOf(4);
  arc::Rows rows;
  arc::addDegreeRows(c, rows);
  OsiClpSolverInterface lp;
  lp.messageHandler()->setLogLevel(0);
  arc::load(rows, c.cols, std::vector<double>(c.cols, 0.0), lp);
  const std::vector<double> subtour = pointWith(c, {1, 2}, {{1, 2}, {2, 1}});
  lp.setColSolution(subtour.data());
  OsiCuts cuts;
  arc::SubtourCutGenerator(c, c.cols).generateCuts(lp, cuts);
  EXPECT_GE(cuts.sizeRowCuts(), 1);
  OsiCuts none;  // a sub-MIP's model with other columns: skipped
  arc::SubtourCutGenerator(c, c.cols + 1).generateCuts(lp, none);
  EXPECT_EQ(none.sizeRowCuts(), 0);
  const int before = lp.getNumRows();
  std::vector<double> y, x;
  EXPECT_EQ(arc::addSubtourRows(c, arc::integerSubtourCuts(c, subtour.data(), y, x), lp), 1);
  EXPECT_EQ(lp.getNumRows(), before + 1);
}

// Nodes 1 and 2 lie 1 s apart and 10 s from the start; the budget is 5 s: no tour visits either,
// but the LP without GSECs collects both on the subtour 1 -> 2 -> 1. The cut loop must close it.
TEST(ArcModel, TheCutLoopClosesASubtourTheLpWouldTake) {
  const arc::Columns c = allOf(3);
  const double t[3][3] = {{0, 10, 10}, {10, 0, 1}, {10, 1, 0}};
  arc::Rows rows;
  arc::addDegreeRows(c, rows, {/*start_rows_first=*/true, /*link_to_start=*/false});
  rows.add(arc::timeRow(
               c, [](std::size_t) { return 0.0; }, [&](int u, int w) { return t[u][w]; }),
           -1e300, 5.0);
  std::vector<double> objective(c.cols, 0.0);
  objective[c.y_col[1]] = objective[c.y_col[2]] = -1.0;
  OsiClpSolverInterface plain, cut;
  for (OsiClpSolverInterface* lp : {&plain, &cut}) {
    lp->messageHandler()->setLogLevel(0);
    lp->getModelPtr()->messageHandler()->setLogLevel(0);
    arc::load(rows, c.cols, objective, *lp);
  }
  plain.initialSolve();
  ASSERT_TRUE(plain.isProvenOptimal());
  EXPECT_NEAR(-plain.getObjValue(), 2.0, 1e-9);
  LpBound result;
  ASSERT_TRUE(arc::cutLoop(c, cut, Deadline(600.0), result));
  EXPECT_TRUE(result.converged);
  EXPECT_GE(result.cuts, 1);
  EXPECT_GE(result.cut_rounds, 1);
  EXPECT_GE(result.value, -1e-9);
  EXPECT_LT(result.value, 1.0);  // at most a quarter of a visit each way fits in 5 s
  LpBound none;
  EXPECT_FALSE(arc::cutLoop(c, cut, Deadline(0.0), none));  // no time: no LP proven
}
