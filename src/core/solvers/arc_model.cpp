#include "core/solvers/arc_model.h"

#include <coin/CoinPackedMatrix.hpp>
#include <coin/OsiCuts.hpp>
#include <coin/OsiRowCut.hpp>

#include <algorithm>
#include <limits>
#include <queue>

namespace osp {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Max-flow (Edmonds-Karp on the support graph) from s to t; returns the flow and the nodes on
// t's side of a minimum cut (those that cannot be reached from s in the residual graph).
double maxFlowMinCut(std::size_t n, const std::vector<double>& cap_in, int s, int t, std::vector<char>& sink_side) {
  std::vector<double> cap = cap_in;
  double flow = 0.0;
  std::vector<int> parent(n);
  for (;;) {
    std::fill(parent.begin(), parent.end(), -1);
    parent[s] = s;
    std::queue<int> q;
    q.push(s);
    while (!q.empty() && parent[t] < 0) {
      const int u = q.front();
      q.pop();
      for (std::size_t v = 0; v < n; ++v)
        if (parent[v] < 0 && cap[u * n + v] > 1e-9) parent[v] = u, q.push(static_cast<int>(v));
    }
    if (parent[t] < 0) break;
    double push = kInf;
    for (int v = t; v != s; v = parent[v]) push = std::min(push, cap[parent[v] * n + v]);
    for (int v = t; v != s; v = parent[v]) {
      cap[parent[v] * n + v] -= push;
      cap[v * n + parent[v]] += push;
    }
    flow += push;
    if (flow > 1.0 + 1e-6) break;  // y_k <= 1: more flow cannot violate anything
  }
  sink_side.assign(n, 1);
  for (std::size_t v = 0; v < n; ++v)
    if (parent[v] >= 0) sink_side[v] = 0;
  return flow;
}

}  // namespace

// separateSubtourCuts is declared in compact_milp.h (public: the tests call it), subtourRow in arc_model.h.
std::vector<SubtourCut> separateSubtourCuts(std::size_t n, const std::vector<double>& y, const std::vector<double>& x,
                                            double tol, std::size_t max_cuts) {
  std::vector<SubtourCut> cuts;
  auto inflow = [&](const std::vector<char>& in_s) {
    double f = 0.0;
    for (std::size_t u = 0; u < n; ++u)
      if (!in_s[u])
        for (std::size_t w = 0; w < n; ++w)
          if (in_s[w]) f += x[u * n + w];
    return f;
  };
  // 1. Connected components of the support graph that do not hold the start.
  std::vector<int> comp(n, -1);
  int ncomp = 0;
  for (std::size_t r = 0; r < n; ++r) {
    if (comp[r] >= 0) continue;
    std::vector<int> stack{static_cast<int>(r)};
    comp[r] = ncomp;
    while (!stack.empty()) {
      const int u = stack.back();
      stack.pop_back();
      for (std::size_t w = 0; w < n; ++w)
        if (comp[w] < 0 && (x[u * n + w] > tol || x[w * n + u] > tol))
          comp[w] = ncomp, stack.push_back(static_cast<int>(w));
    }
    ++ncomp;
  }
  for (int c = 0; c < ncomp && cuts.size() < max_cuts; ++c) {
    if (c == comp[0]) continue;
    std::vector<char> in_s(n, 0);
    int k = -1;
    for (std::size_t v = 1; v < n; ++v)
      if (comp[v] == c) {
        in_s[v] = 1;
        if (k < 0 || y[v] > y[k]) k = static_cast<int>(v);
      }
    if (k < 0 || y[k] <= tol) continue;
    const double viol = y[k] - inflow(in_s);
    if (viol > tol) {
      SubtourCut cut{{}, k, viol};
      for (std::size_t v = 1; v < n; ++v)
        if (in_s[v]) cut.set.push_back(static_cast<int>(v));
      cuts.push_back(std::move(cut));
    }
  }
  if (!cuts.empty()) return cuts;
  // 2. Max-flow from the start to each visited node, most visited first.
  std::vector<int> order;
  for (std::size_t v = 1; v < n; ++v)
    if (y[v] > tol) order.push_back(static_cast<int>(v));
  std::sort(order.begin(), order.end(), [&](int a, int b) { return y[a] > y[b]; });
  std::vector<char> covered(n, 0);
  for (int k : order) {
    if (cuts.size() >= max_cuts) break;
    if (covered[k]) continue;
    std::vector<char> sink_side;
    const double f = maxFlowMinCut(n, x, 0, k, sink_side);
    if (f >= y[k] - tol) continue;
    SubtourCut cut{{}, k, y[k] - f};
    for (std::size_t v = 1; v < n; ++v)
      if (sink_side[v]) cut.set.push_back(static_cast<int>(v)), covered[v] = 1;
    cuts.push_back(std::move(cut));
  }
  return cuts;
}

OsiRowCut subtourRow(std::size_t n, const std::vector<int>& y_col, const std::vector<int>& arc_col,
                     const SubtourCut& cut) {
  std::vector<char> in_s(n, 0);
  for (int v : cut.set) in_s[v] = 1;
  std::vector<int> idx;
  std::vector<double> val;
  for (std::size_t u = 0; u < n; ++u)
    if (!in_s[u])
      for (int w : cut.set)
        if (arc_col[u * n + w] >= 0) idx.push_back(arc_col[u * n + w]), val.push_back(1.0);
  idx.push_back(y_col[cut.k]);
  val.push_back(-1.0);
  OsiRowCut rc;
  rc.setRow(static_cast<int>(idx.size()), idx.data(), val.data());
  rc.setLb(0.0);
  rc.setUb(kInf);
  return rc;
}

namespace arc {

void addDegreeRows(const Columns& c, Rows& rows, DegreeRowOptions options) {
  const std::size_t n = c.n;
  Row out0, balance0;
  for (std::size_t w = 1; w < n; ++w)
    if (c.arc_col[w] >= 0) out0.push_back({c.arc_col[w], 1.0});
  balance0 = out0;
  for (std::size_t w = 1; w < n; ++w)
    if (c.arc_col[w * n] >= 0) balance0.push_back({c.arc_col[w * n], -1.0});
  if (options.start_rows_first) {
    rows.add(balance0, 0, 0);
    rows.add(out0, 0, 1);
  }
  for (std::size_t v = 1; v < n; ++v) {
    if (c.y_col[v] < 0) continue;
    Row out, in;
    for (std::size_t w = 0; w < n; ++w) {
      if (c.arc_col[v * n + w] >= 0) out.push_back({c.arc_col[v * n + w], 1.0});
      if (c.arc_col[w * n + v] >= 0) in.push_back({c.arc_col[w * n + v], 1.0});
    }
    out.push_back({c.y_col[v], -1.0});
    in.push_back({c.y_col[v], -1.0});
    rows.add(out, 0, 0);
    rows.add(in, 0, 0);
  }
  if (!options.start_rows_first) {
    rows.add(balance0, 0, 0);
    rows.add(out0, 0, 1);
  }
  if (!options.link_to_start) return;
  for (std::size_t v = 1; v < n; ++v) {
    if (c.y_col[v] < 0) continue;
    Row r{{c.y_col[v], 1.0}};
    for (const auto& e : out0) r.push_back({e.first, -1.0});
    rows.add(r, -kInf, 0);
  }
}

void load(const Rows& rows, int cols, const std::vector<double>& objective, OsiClpSolverInterface& lp) {
  std::vector<CoinBigIndex> starts{0};
  std::vector<int> idx;
  std::vector<double> val;
  for (const Row& r : rows.rows) {
    for (const auto& [col, v] : r) idx.push_back(col), val.push_back(v);
    starts.push_back(static_cast<CoinBigIndex>(idx.size()));
  }
  CoinPackedMatrix matrix(false, cols, static_cast<int>(rows.rows.size()), static_cast<CoinBigIndex>(idx.size()),
                          val.data(), idx.data(), starts.data(), nullptr);
  std::vector<double> clb(cols, 0.0), cub(cols, 1.0);
  lp.loadProblem(matrix, clb.data(), cub.data(), objective.data(), rows.lb.data(), rows.ub.data());
}

void pointOf(const Columns& c, const double* sol, std::vector<double>& y, std::vector<double>& x) {
  y.assign(c.n, 0.0);
  x.assign(c.n * c.n, 0.0);
  for (std::size_t v = 1; v < c.n; ++v) y[v] = c.y_col[v] >= 0 ? sol[c.y_col[v]] : 0.0;
  for (std::size_t a = 0; a < c.arcs.size(); ++a)
    x[c.arcs[a].first * c.n + c.arcs[a].second] = std::max(0.0, sol[c.arcColumn(a)]);
}

std::vector<SubtourCut> integerSubtourCuts(const Columns& c, const double* sol, std::vector<double>& y,
                                           std::vector<double>& x) {
  pointOf(c, sol, y, x);
  for (double& v : x) v = v > 0.5 ? 1.0 : 0.0;
  for (double& v : y) v = v > 0.5 ? 1.0 : 0.0;
  return separateSubtourCuts(c.n, y, x, 0.5);
}

int addSubtourRows(const Columns& c, const std::vector<SubtourCut>& cuts, OsiSolverInterface& lp) {
  for (const SubtourCut& cut : cuts) {
    const OsiRowCut rc = subtourRow(c.n, c.y_col, c.arc_col, cut);
    lp.addRow(rc.row(), rc.lb(), rc.ub());
  }
  return static_cast<int>(cuts.size());
}

void SubtourCutGenerator::generateCuts(const OsiSolverInterface& si, OsiCuts& cs, const CglTreeInfo /*info*/) {
  // CBC's sub-MIP heuristics call clones on reduced models whose columns differ: skip those
  // (their solutions are checked against the full model, and the callers re-check at the end).
  if (si.getNumCols() != model_cols_) return;
  std::vector<double> y, x;
  pointOf(c_, si.getColSolution(), y, x);
  for (const SubtourCut& cut : separateSubtourCuts(c_.n, y, x)) {
    OsiRowCut rc = subtourRow(c_.n, c_.y_col, c_.arc_col, cut);
    rc.setGloballyValid(true);
    cs.insert(rc);
  }
}

bool cutLoop(const Columns& c, OsiClpSolverInterface& lp, const Deadline& deadline, LpBound& result) {
  bool have = false;
  std::vector<double> y, x;
  for (;;) {
    const double left = deadline.secondsLeft();
    if (left <= 0) break;
    lp.getModelPtr()->setMaximumSeconds(left);
    lp.getModelPtr()->setMaximumWallSeconds(left);  // the first counts CPU time: a loaded machine overshoots it
    if (have)
      lp.resolve();
    else
      lp.initialSolve();
    if (!lp.isProvenOptimal()) break;  // time out or numerical trouble: keep the last proven value
    const double value = -lp.getObjValue();
    // Each round only adds valid cuts, so the newest value is the tightest proven bound.
    result.value = have ? std::min(result.value, value) : value;
    if (have) ++result.cut_rounds;
    have = true;
    pointOf(c, lp.getColSolution(), y, x);
    const std::vector<SubtourCut> cuts = separateSubtourCuts(c.n, y, x, 1e-6, 100);
    if (cuts.empty()) {
      result.converged = true;
      break;
    }
    result.cuts += addSubtourRows(c, cuts, lp);
  }
  return have;
}

}  // namespace arc

}  // namespace osp
