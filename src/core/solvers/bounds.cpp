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

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The object-level graph: node 0 the start, node j object j - 1; each arc's cost the fastest
// between their viewpoints, each object's observation the shortest and reward the largest.
struct ObjectGraph {
  std::size_t n = 0;
  std::vector<double> cost, observe, reward;
};

ObjectGraph objectGraph(const SearchProblem& p) {
  ObjectGraph g;
  g.n = p.numObjects() + 1;
  const std::size_t n = g.n;
  auto group = [&](int w) { return w == 0 ? 0 : p.objectOf(w) + 1; };
  g.cost.assign(n * n, kInf);
  g.observe.assign(n, kInf);
  g.reward.assign(n, 0.0);
  g.observe[0] = 0.0;
  for (int u = 0; u < static_cast<int>(p.numNodes()); ++u) {
    const int gu = group(u);
    if (u > 0) g.observe[gu] = std::min(g.observe[gu], p.observeTime(u)), g.reward[gu] = std::max(g.reward[gu], p.nodeReward(u));
    for (int v = 0; v < static_cast<int>(p.numNodes()); ++v) {
      const int gv = group(v);
      if (gu != gv) g.cost[gu * n + gv] = std::min(g.cost[gu * n + gv], p.travel(u, v));
    }
  }
  return g;
}

// Shortest times from (reverse: to) the start, observations of the objects passed counting 0.
std::vector<double> timesFromStart(const ObjectGraph& g, bool reverse) {
  const std::size_t n = g.n;
  std::vector<double> d(n, kInf);
  std::vector<char> done(n, 0);
  d[0] = 0.0;
  for (std::size_t it = 0; it < n; ++it) {
    std::size_t u = n;
    for (std::size_t v = 0; v < n; ++v)
      if (!done[v] && d[v] < kInf && (u == n || d[v] < d[u])) u = v;
    if (u == n) break;
    done[u] = 1;
    for (std::size_t v = 0; v < n; ++v) {
      const double c = reverse ? g.cost[v * n + u] : g.cost[u * n + v];
      if (d[u] + c < d[v]) d[v] = d[u] + c;
    }
  }
  return d;
}

// Columns of the LP: an object or arc that no tour within the budget can use gets none.
struct LpColumns {
  std::vector<int> y_col, arc_col;  // -1: no column
  std::vector<double> obj, time;    // per column: objective (-reward) and time
  int cols = 0;
  bool none() const { return std::all_of(y_col.begin(), y_col.end(), [](int c) { return c < 0; }); }
};

LpColumns reachableColumns(const ObjectGraph& g, double room) {
  const std::size_t n = g.n;
  const std::vector<double> from0 = timesFromStart(g, false), to0 = timesFromStart(g, true);
  LpColumns c;
  c.y_col.assign(n, -1);
  c.arc_col.assign(n * n, -1);
  for (std::size_t j = 1; j < n; ++j)
    if (from0[j] + g.observe[j] + to0[j] <= room) {  // zero rewards too: non-metric shortcuts
      c.y_col[j] = c.cols++;
      c.obj.push_back(-g.reward[j]);
      c.time.push_back(g.observe[j]);
    }
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      if (i == j || (i > 0 && c.y_col[i] < 0) || (j > 0 && c.y_col[j] < 0)) continue;
      const double cost = g.cost[i * n + j];
      if (from0[i] + g.observe[i] + cost + g.observe[j] + to0[j] > room) continue;
      c.arc_col[i * n + j] = c.cols++;
      c.obj.push_back(0.0);
      c.time.push_back(cost);
    }
  return c;
}

// Flow conservation, at most one departure from the start, and the budget row.
void loadLp(std::size_t n, const LpColumns& c, double room, OsiClpSolverInterface& lp) {
  CoinPackedMatrix rows(false, 0, 0);
  rows.setDimensions(0, c.cols);
  std::vector<double> rlb, rub;
  auto addRow = [&](const CoinPackedVector& r, double lb, double ub) {
    rows.appendRow(r);
    rlb.push_back(lb);
    rub.push_back(ub);
  };
  for (std::size_t v = 0; v < n; ++v) {
    if (v > 0 && c.y_col[v] < 0) continue;
    CoinPackedVector out, in;
    for (std::size_t w = 0; w < n; ++w) {
      if (c.arc_col[v * n + w] >= 0) out.insert(c.arc_col[v * n + w], 1.0);
      if (c.arc_col[w * n + v] >= 0) in.insert(c.arc_col[w * n + v], 1.0);
    }
    if (v == 0) {
      CoinPackedVector balance = out;
      for (int k = 0; k < in.getNumElements(); ++k) balance.insert(in.getIndices()[k], -1.0);
      addRow(balance, 0.0, 0.0);
      addRow(out, 0.0, 1.0);
      continue;
    }
    out.insert(c.y_col[v], -1.0);
    in.insert(c.y_col[v], -1.0);
    addRow(out, 0.0, 0.0);
    addRow(in, 0.0, 0.0);
  }
  CoinPackedVector time_row;
  for (int k = 0; k < c.cols; ++k)
    if (c.time[k] > 0) time_row.insert(k, c.time[k]);
  addRow(time_row, -kInf, room);
  std::vector<double> clb(c.cols, 0.0), cub(c.cols, 1.0);
  lp.messageHandler()->setLogLevel(0);
  lp.getModelPtr()->messageHandler()->setLogLevel(0);
  lp.loadProblem(rows, clb.data(), cub.data(), c.obj.data(), rlb.data(), rub.data());
}

// Solves, adds the violated subtour cuts, solves again, until none is violated or the time is
// up; `result` holds the last proven value. Returns false when no LP was proven optimal.
template <class SecondsLeft>
bool cutLoop(std::size_t n, const LpColumns& c, OsiClpSolverInterface& lp, SecondsLeft secondsLeft, LpBound& result) {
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
    for (std::size_t v = 1; v < n; ++v) y[v] = c.y_col[v] >= 0 ? sol[c.y_col[v]] : 0.0;
    for (std::size_t a = 0; a < n * n; ++a) x[a] = c.arc_col[a] >= 0 ? sol[c.arc_col[a]] : 0.0;
    const std::vector<SubtourCut> cuts = separateSubtourCuts(n, y, x, 1e-6, 100);
    if (cuts.empty()) {
      result.converged = true;
      break;
    }
    for (const SubtourCut& cut : cuts) {
      const OsiRowCut rc = subtourRow(n, c.y_col, c.arc_col, cut);
      lp.addRow(rc.row(), rc.lb(), rc.ub());
      ++result.cuts;
    }
  }
  return have;
}

}  // namespace

std::optional<LpBound> lpRewardBound(const SearchProblem& p, double budget, double time_limit_s) {
  using Clock = std::chrono::steady_clock;
  const auto deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(time_limit_s));
  const ObjectGraph g = objectGraph(p);
  const double room = budget + toleranceFor(budget);
  const LpColumns columns = reachableColumns(g, room);
  LpBound result;
  if (columns.none()) {  // nothing reachable: the bound is 0
    result.converged = true;
    return result;
  }
  OsiClpSolverInterface lp;
  loadLp(g.n, columns, room, lp);
  auto secondsLeft = [&] { return std::chrono::duration<double>(deadline - Clock::now()).count(); };
  if (!cutLoop(g.n, columns, lp, secondsLeft, result)) return std::nullopt;
  // LP optimality tolerances: never report below a value a plan could reach.
  result.value = std::max(0.0, result.value) * (1 + 1e-9) + 1e-7;
  return result;
}

}  // namespace osp
