#include "object_search_planner/core/solvers/bounds.h"

#include <coin/CoinPackedMatrix.hpp>
#include <coin/CoinPackedVector.hpp>
#include <coin/OsiClpSolverInterface.hpp>

#include <algorithm>
#include <chrono>
#include <limits>
#include <vector>

#include "object_search_planner/core/solvers/compact_milp.h"

namespace osp {

double knapsackRewardBound(const SearchProblem& p, double budget) {
  const int n = static_cast<int>(p.numNodes());
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> min_in(n, inf), min_out(n, inf);
  for (int u = 0; u < n; ++u)
    for (int v = 0; v < n; ++v) {
      if (u == v || (u > 0 && v > 0 && p.objectOf(u) == p.objectOf(v))) continue;
      min_out[u] = std::min(min_out[u], p.travel(u, v));
      min_in[v] = std::min(min_in[v], p.travel(u, v));
    }
  struct Item {
    double value, weight;
  };
  std::vector<Item> items;
  for (std::size_t j = 0; j < p.numObjects(); ++j) {
    double weight = inf, value = 0;
    for (std::size_t v = 0; v < p.objects[j].viewpoints.size(); ++v) {
      const int w = p.node(static_cast<int>(j), static_cast<int>(v));
      // Not even its cheapest arcs in and out fit: never visited.
      if (!fitsBudget(min_in[w] + p.observeTime(w) + min_out[w], budget)) continue;
      weight = std::min(weight, p.observeTime(w) + (min_in[w] + min_out[w]) / 2);
      value = std::max(value, p.nodeReward(w));
    }
    if (value > 0 && weight < inf) items.push_back({value, std::max(weight, 0.0)});
  }
  double room = budget + toleranceFor(budget) - (min_in[0] + min_out[0]) / 2;
  std::sort(items.begin(), items.end(), [](const Item& a, const Item& b) { return a.value * b.weight > b.value * a.weight; });
  double bound = 0;
  for (const Item& it : items) {
    if (room <= 0) break;
    if (it.weight <= room) bound += it.value, room -= it.weight;
    else bound += it.value * room / it.weight, room = 0;
  }
  return bound;
}

std::optional<LpBound> lpRewardBound(const SearchProblem& p, double budget, double time_limit_s) {
  using Clock = std::chrono::steady_clock;
  const auto deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(time_limit_s));
  const double inf = std::numeric_limits<double>::infinity();
  const std::size_t m = p.numObjects(), n = m + 1;  // node 0: the start, node j: object j - 1
  auto group = [&](int w) { return w == 0 ? 0 : p.objectOf(w) + 1; };
  std::vector<double> cost(n * n, inf), observe(n, inf), reward(n, 0.0);
  observe[0] = 0.0;
  for (int u = 0; u < static_cast<int>(p.numNodes()); ++u) {
    const int gu = group(u);
    if (u > 0) observe[gu] = std::min(observe[gu], p.observeTime(u)), reward[gu] = std::max(reward[gu], p.nodeReward(u));
    for (int v = 0; v < static_cast<int>(p.numNodes()); ++v) {
      const int gv = group(v);
      if (gu != gv) cost[gu * n + gv] = std::min(cost[gu * n + gv], p.travel(u, v));
    }
  }
  // Shortest times from and to the start (observations of the objects passed count as 0): an
  // arc or object no tour within the budget can use gets no column.
  auto dijkstra = [&](bool reverse) {
    std::vector<double> d(n, inf);
    std::vector<char> done(n, 0);
    d[0] = 0.0;
    for (std::size_t it = 0; it < n; ++it) {
      std::size_t u = n;
      for (std::size_t v = 0; v < n; ++v)
        if (!done[v] && d[v] < inf && (u == n || d[v] < d[u])) u = v;
      if (u == n) break;
      done[u] = 1;
      for (std::size_t v = 0; v < n; ++v) {
        const double c = reverse ? cost[v * n + u] : cost[u * n + v];
        if (d[u] + c < d[v]) d[v] = d[u] + c;
      }
    }
    return d;
  };
  const std::vector<double> from0 = dijkstra(false), to0 = dijkstra(true);
  const double room = budget + toleranceFor(budget);
  std::vector<int> y_col(n, -1), arc_col(n * n, -1);
  std::vector<double> obj, col_cost;
  int cols = 0;
  for (std::size_t j = 1; j < n; ++j)
    if (from0[j] + observe[j] + to0[j] <= room) {  // zero rewards too: non-metric shortcuts
      y_col[j] = cols++;
      obj.push_back(-reward[j]);
      col_cost.push_back(observe[j]);
    }
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      if (i == j || (i > 0 && y_col[i] < 0) || (j > 0 && y_col[j] < 0)) continue;
      const double c = cost[i * n + j];
      if (from0[i] + observe[i] + c + observe[j] + to0[j] > room) continue;
      arc_col[i * n + j] = cols++;
      obj.push_back(0.0);
      col_cost.push_back(c);
    }
  LpBound result;
  if (y_col == std::vector<int>(n, -1)) {  // nothing reachable: the bound is 0
    result.converged = true;
    return result;
  }

  CoinPackedMatrix rows(false, 0, 0);
  rows.setDimensions(0, cols);
  std::vector<double> rlb, rub;
  auto addRow = [&](const CoinPackedVector& r, double lb, double ub) {
    rows.appendRow(r);
    rlb.push_back(lb);
    rub.push_back(ub);
  };
  for (std::size_t v = 0; v < n; ++v) {
    if (v > 0 && y_col[v] < 0) continue;
    CoinPackedVector out, in;
    for (std::size_t w = 0; w < n; ++w) {
      if (arc_col[v * n + w] >= 0) out.insert(arc_col[v * n + w], 1.0);
      if (arc_col[w * n + v] >= 0) in.insert(arc_col[w * n + v], 1.0);
    }
    if (v == 0) {
      CoinPackedVector balance = out;
      for (int k = 0; k < in.getNumElements(); ++k) balance.insert(in.getIndices()[k], -1.0);
      addRow(balance, 0.0, 0.0);
      addRow(out, 0.0, 1.0);
      continue;
    }
    out.insert(y_col[v], -1.0);
    in.insert(y_col[v], -1.0);
    addRow(out, 0.0, 0.0);
    addRow(in, 0.0, 0.0);
  }
  CoinPackedVector time_row;
  for (int c = 0; c < cols; ++c)
    if (col_cost[c] > 0) time_row.insert(c, col_cost[c]);
  addRow(time_row, -inf, room);
  std::vector<double> clb(cols, 0.0), cub(cols, 1.0);
  OsiClpSolverInterface lp;
  lp.messageHandler()->setLogLevel(0);
  lp.getModelPtr()->messageHandler()->setLogLevel(0);
  lp.loadProblem(rows, clb.data(), cub.data(), obj.data(), rlb.data(), rub.data());

  auto secondsLeft = [&] { return std::chrono::duration<double>(deadline - Clock::now()).count(); };
  bool have = false;
  std::vector<double> y(n, 0.0), x(n * n, 0.0);
  for (;;) {
    const double left = secondsLeft();
    if (left <= 0) break;
    lp.getModelPtr()->setMaximumSeconds(left);
    if (have) lp.resolve(); else lp.initialSolve();
    if (!lp.isProvenOptimal()) break;  // time out or numerical trouble: keep the last proven value
    const double value = -lp.getObjValue();
    // Each round only adds valid cuts, so the newest value is the tightest proven bound.
    result.value = have ? std::min(result.value, value) : value;
    if (have) ++result.cut_rounds;
    have = true;
    const double* sol = lp.getColSolution();
    for (std::size_t v = 1; v < n; ++v) y[v] = y_col[v] >= 0 ? sol[y_col[v]] : 0.0;
    for (std::size_t a = 0; a < n * n; ++a) x[a] = arc_col[a] >= 0 ? sol[arc_col[a]] : 0.0;
    const std::vector<SubtourCut> cuts = separateSubtourCuts(n, y, x, 1e-6, 100);
    if (cuts.empty()) {
      result.converged = true;
      break;
    }
    for (const SubtourCut& cut : cuts) {
      const OsiRowCut rc = subtourRow(n, y_col, arc_col, cut);
      lp.addRow(rc.row(), rc.lb(), rc.ub());
      ++result.cuts;
    }
  }
  if (!have) return std::nullopt;
  // LP optimality tolerances: never report below a value a plan could reach.
  result.value = std::max(0.0, result.value) * (1 + 1e-9) + 1e-7;
  return result;
}

}  // namespace osp
