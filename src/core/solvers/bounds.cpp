#include "object_search_planner/core/solvers/bounds.h"

#include <coin/CglCutGenerator.hpp>
#include <coin/CoinPackedMatrix.hpp>
#include <coin/CoinPackedVector.hpp>
#include <coin/OsiClpSolverInterface.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <unordered_map>
#include <vector>

#include "core/solvers/cbc_milp.h"
#include "object_search_planner/core/solvers/compact_milp.h"
#include "core/solvers/subtour_row.h"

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
  std::sort(items.begin(), items.end(),
            [](const Item& a, const Item& b) { return a.value * b.weight > b.value * a.weight; });
  double bound = 0;
  for (const Item& it : items) {
    if (room <= 0) break;
    if (it.weight <= room)
      bound += it.value, room -= it.weight;
    else
      bound += it.value * room / it.weight, room = 0;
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
    if (u > 0)
      g.observe[gu] = std::min(g.observe[gu], p.observeTime(u)), g.reward[gu] = std::max(g.reward[gu], p.nodeReward(u));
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
  bool none() const {
    return std::all_of(y_col.begin(), y_col.end(), [](int c) { return c < 0; });
  }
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

// Adds the cuts as rows of lp; returns how many.
int addSubtourRows(std::size_t n, const std::vector<int>& y_col, const std::vector<int>& arc_col,
                   const std::vector<SubtourCut>& cuts, OsiClpSolverInterface& lp) {
  for (const SubtourCut& cut : cuts) {
    const OsiRowCut rc = subtourRow(n, y_col, arc_col, cut);
    lp.addRow(rc.row(), rc.lb(), rc.ub());
  }
  return static_cast<int>(cuts.size());
}

// Solves, adds the violated subtour cuts, solves again, until none is violated or the time is
// up; `result` holds the last proven value. Returns false when no LP was proven optimal.
// y_col per node (-1: none), arc_col dense n x n (-1: no arc).
template <class SecondsLeft>
bool cutLoop(std::size_t n, const std::vector<int>& y_col, const std::vector<int>& arc_col, OsiClpSolverInterface& lp,
             SecondsLeft secondsLeft, LpBound& result) {
  bool have = false;
  std::vector<double> y(n, 0.0), x(n * n, 0.0);
  for (;;) {
    const double left = secondsLeft();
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
    const double* sol = lp.getColSolution();
    for (std::size_t v = 1; v < n; ++v) y[v] = y_col[v] >= 0 ? sol[y_col[v]] : 0.0;
    for (std::size_t a = 0; a < n * n; ++a) x[a] = arc_col[a] >= 0 ? std::max(0.0, sol[arc_col[a]]) : 0.0;
    const std::vector<SubtourCut> cuts = separateSubtourCuts(n, y, x, 1e-6, 100);
    if (cuts.empty()) {
      result.converged = true;
      break;
    }
    result.cuts += addSubtourRows(n, y_col, arc_col, cuts, lp);
  }
  return have;
}

// The object-level model of objectRewardBound: lpRewardBound's columns (y per object, x per
// object pair) and, with viewpoint choice, z per viewpoint and the arc ends: out(u, H) is the
// tour leaving viewpoint u for object H, in(G, v) the tour entering viewpoint v from object G.
struct ObjectModel {
  std::size_t n = 0;
  std::vector<int> y_col, arc_col;
  int cols = 0;
  std::vector<double> obj;
  std::vector<char> integer;
  std::vector<std::vector<std::pair<int, double>>> rows;
  std::vector<double> rlb, rub;
  // For the MIP start: z per node, out / in per (node, group).
  std::vector<int> z_col;
  std::vector<std::vector<std::pair<int, int>>> out_cols, in_cols;  // per node: (group, column)
  std::unordered_map<std::size_t, int> pair_col;                    // exact arcs: u * nodes + v
  int addCol(double objective, bool is_integer) {
    obj.push_back(objective);
    integer.push_back(is_integer);
    return cols++;
  }
  void addRow(std::vector<std::pair<int, double>> r, double lb, double ub) {
    rows.push_back(std::move(r));
    rlb.push_back(lb);
    rub.push_back(ub);
  }
};

ObjectModel buildObjectModel(const SearchProblem& p, const ObjectGraph& g, const LpColumns& c, double room,
                             ObjectBoundModel model) {
  const bool viewpoint_choice = model != ObjectBoundModel::Objects;
  const bool exact_arcs = model == ObjectBoundModel::Viewpoints;
  const std::vector<double> from0 = timesFromStart(g, false), to0 = timesFromStart(g, true);
  const std::size_t n = g.n;
  ObjectModel m;
  m.n = n;
  m.y_col.assign(n, -1);
  m.arc_col.assign(n * n, -1);
  std::vector<std::vector<int>> members(n);
  members[0] = {0};
  for (int u = 1; u < static_cast<int>(p.numNodes()); ++u) members[p.objectOf(u) + 1].push_back(u);
  auto split = [&](std::size_t G) { return viewpoint_choice && G > 0 && members[G].size() > 1; };
  std::vector<std::pair<int, double>> time_out, time_in;  // the two budget rows (equal without split)
  for (std::size_t G = 1; G < n; ++G) {
    if (c.y_col[G] < 0) continue;
    m.y_col[G] = m.addCol(split(G) ? 0.0 : -g.reward[G], true);
    if (!split(G) && g.observe[G] > 0)
      time_out.push_back({m.y_col[G], g.observe[G]}), time_in.push_back({m.y_col[G], g.observe[G]});
  }
  for (std::size_t a = 0; a < n * n; ++a)
    if (c.arc_col[a] >= 0) m.arc_col[a] = m.addCol(0.0, true);
  // Flow conservation, one departure from the start, y_G <= out(start).
  std::vector<std::pair<int, double>> out0, balance0;
  for (std::size_t G = 0; G < n; ++G) {
    if (G > 0 && m.y_col[G] < 0) continue;
    std::vector<std::pair<int, double>> out, in;
    for (std::size_t H = 0; H < n; ++H) {
      if (m.arc_col[G * n + H] >= 0) out.push_back({m.arc_col[G * n + H], 1.0});
      if (m.arc_col[H * n + G] >= 0) in.push_back({m.arc_col[H * n + G], 1.0});
    }
    if (G == 0) {
      out0 = out;
      balance0 = out;
      for (const auto& e : in) balance0.push_back({e.first, -1.0});
      continue;
    }
    out.push_back({m.y_col[G], -1.0});
    in.push_back({m.y_col[G], -1.0});
    m.addRow(out, 0, 0);
    m.addRow(in, 0, 0);
  }
  m.addRow(balance0, 0, 0);
  m.addRow(out0, 0, 1);
  for (std::size_t G = 1; G < n; ++G) {
    if (m.y_col[G] < 0) continue;
    std::vector<std::pair<int, double>> r{{m.y_col[G], 1.0}};
    for (const auto& e : out0) r.push_back({e.first, -1.0});
    m.addRow(r, -kInf, 0);
  }
  // Viewpoint choice and arc ends.
  m.z_col.assign(p.numNodes(), -1);
  m.out_cols.assign(p.numNodes(), {});
  m.in_cols.assign(p.numNodes(), {});
  for (std::size_t G = 1; G < n; ++G) {
    if (m.y_col[G] < 0 || !split(G)) continue;
    std::vector<std::pair<int, double>> choice{{m.y_col[G], -1.0}};
    for (int u : members[G]) {
      m.z_col[u] = m.addCol(-p.nodeReward(u), true);
      choice.push_back({m.z_col[u], 1.0});
      if (p.observeTime(u) > 0)
        time_out.push_back({m.z_col[u], p.observeTime(u)}), time_in.push_back({m.z_col[u], p.observeTime(u)});
    }
    m.addRow(choice, 0, 0);
  }
  auto fastest = [&](int u, std::size_t H, bool from_u) {
    double best = kInf;
    for (int w : members[H]) best = std::min(best, from_u ? p.travel(u, w) : p.travel(w, u));
    return best;
  };
  for (std::size_t G = 0; G < n; ++G)
    for (std::size_t H = 0; H < n; ++H) {
      const int x = m.arc_col[G * n + H];
      if (x < 0) continue;
      const double cost = g.cost[G * n + H];
      if (exact_arcs && (split(G) || split(H))) {
        // Every viewpoint pair's own arc (those no tour within the budget can use left out).
        std::vector<std::pair<int, double>> link{{x, -1.0}};
        for (int u : members[G])
          for (int v : members[H]) {
            const double t = p.travel(u, v);
            if (from0[G] + p.observeTime(u) + t + p.observeTime(v) + to0[H] > room) continue;
            const int col = m.addCol(0.0, false);
            m.pair_col[static_cast<std::size_t>(u) * p.numNodes() + v] = col;
            if (m.z_col[u] >= 0) m.out_cols[u].push_back({static_cast<int>(H), col});
            if (m.z_col[v] >= 0) m.in_cols[v].push_back({static_cast<int>(G), col});
            link.push_back({col, 1.0});
            if (t > 0) time_out.push_back({col, t});
          }
        m.addRow(link, 0, 0);
        continue;
      }
      if (exact_arcs) {
        if (cost > 0) time_out.push_back({x, cost});
        continue;
      }
      // Each end: charged per viewpoint of its object when that is split (the fastest arc from or
      // to the other object), else x itself; the leaving ends in one budget row, the entering in the other.
      auto chargeEnd = [&](std::size_t end, std::size_t other, bool leaving, std::vector<std::pair<int, double>>& row) {
        if (!split(end)) {
          if (cost > 0) row.push_back({x, cost});
          return;
        }
        std::vector<std::pair<int, double>> link{{x, -1.0}};
        for (int u : members[end]) {
          const int col = m.addCol(0.0, false);
          (leaving ? m.out_cols : m.in_cols)[u].push_back({static_cast<int>(other), col});
          link.push_back({col, 1.0});
          const double t = fastest(u, other, leaving);
          if (t > 0) row.push_back({col, t});
        }
        m.addRow(link, 0, 0);
      };
      chargeEnd(G, H, true, time_out);
      chargeEnd(H, G, false, time_in);
    }
  // Each viewpoint's arc ends add up to its choice.
  for (int u = 1; u < static_cast<int>(p.numNodes()); ++u) {
    if (m.z_col[u] < 0) continue;
    for (const auto* ends : {&m.out_cols[u], &m.in_cols[u]}) {
      std::vector<std::pair<int, double>> r{{m.z_col[u], -1.0}};
      for (const auto& [H, col] : *ends) r.push_back({col, 1.0});
      m.addRow(r, 0, 0);
    }
  }
  m.addRow(time_out, -kInf, room);
  if (viewpoint_choice && !exact_arcs) m.addRow(time_in, -kInf, room);
  return m;
}

void loadObjectModel(const ObjectModel& m, OsiClpSolverInterface& lp) {
  std::vector<CoinBigIndex> starts{0};
  std::vector<int> idx;
  std::vector<double> val;
  for (const auto& r : m.rows) {
    for (const auto& [col, v] : r) idx.push_back(col), val.push_back(v);
    starts.push_back(static_cast<CoinBigIndex>(idx.size()));
  }
  CoinPackedMatrix matrix(false, m.cols, static_cast<int>(m.rows.size()), static_cast<CoinBigIndex>(idx.size()),
                          val.data(), idx.data(), starts.data(), nullptr);
  std::vector<double> clb(m.cols, 0.0), cub(m.cols, 1.0);
  lp.messageHandler()->setLogLevel(0);
  lp.getModelPtr()->messageHandler()->setLogLevel(0);
  lp.loadProblem(matrix, clb.data(), cub.data(), m.obj.data(), m.rlb.data(), m.rub.data());
}

void objectPoint(const ObjectModel& m, const double* sol, std::vector<double>& y, std::vector<double>& x) {
  y.assign(m.n, 0.0);
  x.assign(m.n * m.n, 0.0);
  for (std::size_t G = 1; G < m.n; ++G) y[G] = m.y_col[G] >= 0 ? sol[m.y_col[G]] : 0.0;
  for (std::size_t a = 0; a < m.n * m.n; ++a) x[a] = m.arc_col[a] >= 0 ? std::max(0.0, sol[m.arc_col[a]]) : 0.0;
}

// GSECs over the object graph, for CBC (lazily: on integer solutions too).
class ObjectSubtourCuts : public CglCutGenerator {
 public:
  explicit ObjectSubtourCuts(const ObjectModel& m) : m_(&m) {}
  CglCutGenerator* clone() const override { return new ObjectSubtourCuts(*this); }
  bool needsOptimalBasis() const override { return false; }
  void generateCuts(const OsiSolverInterface& si, OsiCuts& cs, const CglTreeInfo = CglTreeInfo()) override {
    if (si.getNumCols() != m_->cols) return;  // a sub-MIP heuristic's reduced model
    std::vector<double> y, x;
    objectPoint(*m_, si.getColSolution(), y, x);
    for (const SubtourCut& cut : separateSubtourCuts(m_->n, y, x)) {
      OsiRowCut rc = subtourRow(m_->n, m_->y_col, m_->arc_col, cut);
      rc.setGloballyValid(true);
      cs.insert(rc);
    }
  }

 private:
  const ObjectModel* m_;
};

// The plan as a point of the model (its objects in order), or empty when a column is missing
// (the plan is over the budget: the start is then of no use).
std::vector<double> startPoint(const SearchProblem& p, const ObjectModel& m, const Plan& plan) {
  std::vector<double> s(m.cols, 0.0);
  const std::vector<int> nodes = nodesOfPlan(p, plan);
  auto group = [&](int w) { return w == 0 ? 0 : p.objectOf(w) + 1; };
  auto set = [&](int col) { return col >= 0 && (s[col] = 1.0, true); };
  auto setEnd = [&](const std::vector<std::pair<int, int>>& ends, int other) {
    for (const auto& [H, col] : ends)
      if (H == other) return set(col);
    return false;
  };
  int here = 0;
  for (std::size_t k = 0; k <= nodes.size(); ++k) {
    const int next = k < nodes.size() ? nodes[k] : 0;
    const int G = group(here), H = group(next);
    if (!set(m.arc_col[G * m.n + H])) return {};
    if (!m.pair_col.empty() && (m.z_col[here] >= 0 || m.z_col[next] >= 0)) {
      const auto it = m.pair_col.find(static_cast<std::size_t>(here) * p.numNodes() + next);
      if (it == m.pair_col.end()) return {};
      set(it->second);
    } else if (m.z_col[here] >= 0 && !setEnd(m.out_cols[here], H))
      return {};
    if (m.pair_col.empty() && m.z_col[next] >= 0 && !setEnd(m.in_cols[next], G)) return {};
    if (next > 0) {
      if (!set(m.y_col[H])) return {};
      if (m.z_col[next] >= 0) set(m.z_col[next]);
    }
    here = next;
    if (next == 0) break;
  }
  return s;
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
  if (!cutLoop(g.n, columns.y_col, columns.arc_col, lp, secondsLeft, result)) return std::nullopt;
  // LP optimality tolerances: never report below a value a plan could reach.
  result.value = std::max(0.0, result.value) * (1 + 1e-9) + 1e-7;
  return result;
}

std::optional<LpBound> objectRewardBound(const SearchProblem& p, double budget, double time_limit_s,
                                         const ObjectBoundSettings& settings) {
  using Clock = std::chrono::steady_clock;
  const auto deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(time_limit_s));
  auto secondsLeft = [&] { return std::chrono::duration<double>(deadline - Clock::now()).count(); };
  const ObjectGraph g = objectGraph(p);
  const double room = budget + toleranceFor(budget);
  const LpColumns columns = reachableColumns(g, room);
  LpBound result;
  if (columns.none()) {
    result.converged = result.proven = true;
    return result;
  }
  const ObjectModel m = buildObjectModel(p, g, columns, room, settings.model);
  OsiClpSolverInterface lp;
  loadObjectModel(m, lp);
  // The LP cut loop (as lpRewardBound's, over this model's columns).
  if (!cutLoop(m.n, m.y_col, m.arc_col, lp, secondsLeft, result)) return std::nullopt;
  result.lp_value = result.value = std::max(0.0, result.value);
  // CBC's child is killed 0.5 s after its own limit (cbc_milp.cpp): it must end before ours.
  constexpr double kCbcMargin = 0.7;
  if (settings.branch_and_cut && result.converged) {
    for (int c = 0; c < m.cols; ++c)
      if (m.integer[c]) lp.setInteger(c);
    nameColumns(lp);
    ObjectSubtourCuts gsec(m);
    std::vector<double> y, x;
    const std::vector<double> start = settings.start ? startPoint(p, m, *settings.start) : std::vector<double>{};
    // CBC's solution may hold a subtour that slipped past the lazy generator (its heuristics):
    // those cuts become rows and CBC runs again, as compact-milp does.
    while (secondsLeft() > kCbcMargin + 0.2) {
      CbcSettings s;
      s.time_limit_s = secondsLeft() - kCbcMargin;
      s.preprocess = false;  // the cut generator works on the original columns
      s.cut_generators.push_back({&gsec, "GSEC", true});
      s.start = start;
      s.extra_args = settings.cbc_args;
      const CbcOutcome out = solveWithCbc(lp, s);
      result.nodes += out.nodes;
      // CBC's objective bound holds for the model with any subset of the (valid) GSECs, so for
      // every plan; a run stopped before its root LP reports the incumbent's value: ignored.
      const bool optimal = out.status == CbcOutcome::Status::Optimal;
      const bool stopped = out.status == CbcOutcome::Status::Feasible && std::isfinite(out.best_bound) &&
                           out.best_bound < out.objective - 1e-9;
      if (!out.failure.empty() || !(optimal || stopped)) break;
      const double value = std::max(0.0, -(optimal ? std::min(out.objective, out.best_bound) : out.best_bound));
      result.branched = true;
      result.value = std::min(result.value, value * (1 + 1e-7) + 1e-7);
      if (!optimal) break;
      objectPoint(m, out.x.data(), y, x);
      for (double& v : x) v = v > 0.5 ? 1.0 : 0.0;
      for (double& v : y) v = v > 0.5 ? 1.0 : 0.0;
      const std::vector<SubtourCut> cuts = separateSubtourCuts(m.n, y, x, 0.5);
      if (cuts.empty()) {
        result.proven = true;
        break;
      }
      result.cuts += addSubtourRows(m.n, m.y_col, m.arc_col, cuts, lp);
    }
  }
  // LP optimality tolerances: never report below a value a plan could reach.
  result.value = result.value * (1 + 1e-9) + 1e-7;
  return result;
}

}  // namespace osp
