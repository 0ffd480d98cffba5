#include "object_search_planner/core/solvers/bounds.h"

#include <coin/OsiClpSolverInterface.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>
#include <vector>

#include "core/solvers/arc_model.h"
#include "core/solvers/cbc_milp.h"
#include "object_search_planner/core/deadline.h"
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
arc::Columns reachableColumns(const ObjectGraph& g, double room) {
  const std::size_t n = g.n;
  const std::vector<double> from0 = timesFromStart(g, false), to0 = timesFromStart(g, true);
  return arc::makeColumns(
      n,
      [&](std::size_t j) {
        return from0[j] + g.observe[j] + to0[j] <= room;
      },  // zero rewards too: non-metric shortcuts
      [&](std::size_t i, std::size_t j) {
        return from0[i] + g.observe[i] + g.cost[i * n + j] + g.observe[j] + to0[j] <= room;
      });
}

// No object is reachable: the bound is 0.
bool noColumns(const arc::Columns& c) { return c.first_arc == 0; }

// The object LP: the degree rows without y <= out(start) (the start's rows first, as this bound
// was first written: its values stay as they were), the budget row; the reward as objective.
void loadLp(const ObjectGraph& g, const arc::Columns& c, double room, OsiClpSolverInterface& lp) {
  arc::Rows rows;
  arc::addDegreeRows(c, rows, {/*start_rows_first=*/true, /*link_to_start=*/false});
  rows.add(arc::timeRow(
               c, [&](std::size_t v) { return g.observe[v]; }, [&](int i, int j) { return g.cost[i * g.n + j]; }),
           -kInf, room);
  std::vector<double> objective(c.cols, 0.0);
  for (std::size_t v = 1; v < g.n; ++v)
    if (c.y_col[v] >= 0) objective[c.y_col[v]] = -g.reward[v];
  lp.messageHandler()->setLogLevel(0);
  lp.getModelPtr()->messageHandler()->setLogLevel(0);
  arc::load(rows, c.cols, objective, lp);
}

// The object-level model of objectRewardBound: lpRewardBound's columns (y per object, x per
// object pair) and, with viewpoint choice, z per viewpoint and the arc ends: out(u, H) is the
// tour leaving viewpoint u for object H, in(G, v) the tour entering viewpoint v from object G.
struct ObjectModel {
  arc::Columns c;  // y per object, x per object pair: the first columns
  int cols = 0;
  std::vector<double> obj;
  std::vector<char> integer;
  arc::Rows rows;
  // For the MIP start: z per node, out / in per (node, group).
  std::vector<int> z_col;
  std::vector<std::vector<std::pair<int, int>>> out_cols, in_cols;  // per node: (group, column)
  std::unordered_map<std::size_t, int> pair_col;                    // exact arcs: u * nodes + v
  int addCol(double objective, bool is_integer) {
    obj.push_back(objective);
    integer.push_back(is_integer);
    return cols++;
  }
  void addRow(std::vector<std::pair<int, double>> r, double lb, double ub) { rows.add(std::move(r), lb, ub); }
};

ObjectModel buildObjectModel(const SearchProblem& p, const ObjectGraph& g, const arc::Columns& c, double room,
                             ObjectBoundModel model) {
  const bool viewpoint_choice = model != ObjectBoundModel::Objects;
  const bool exact_arcs = model == ObjectBoundModel::Viewpoints;
  const std::vector<double> from0 = timesFromStart(g, false), to0 = timesFromStart(g, true);
  const std::size_t n = g.n;
  ObjectModel m;
  m.c = c;
  m.cols = c.cols;
  m.obj.assign(c.cols, 0.0);
  m.integer.assign(c.cols, 1);
  std::vector<std::vector<int>> members(n);
  members[0] = {0};
  for (int u = 1; u < static_cast<int>(p.numNodes()); ++u) members[p.objectOf(u) + 1].push_back(u);
  auto split = [&](std::size_t G) { return viewpoint_choice && G > 0 && members[G].size() > 1; };
  std::vector<std::pair<int, double>> time_out, time_in;  // the two budget rows (equal without split)
  for (std::size_t G = 1; G < n; ++G) {
    const int y = c.y_col[G];
    if (y < 0 || split(G)) continue;
    m.obj[y] = -g.reward[G];
    if (g.observe[G] > 0) time_out.push_back({y, g.observe[G]}), time_in.push_back({y, g.observe[G]});
  }
  // Flow conservation, one departure from the start, y_G <= out(start).
  arc::addDegreeRows(c, m.rows);
  // Viewpoint choice and arc ends.
  m.z_col.assign(p.numNodes(), -1);
  m.out_cols.assign(p.numNodes(), {});
  m.in_cols.assign(p.numNodes(), {});
  for (std::size_t G = 1; G < n; ++G) {
    if (m.c.y_col[G] < 0 || !split(G)) continue;
    std::vector<std::pair<int, double>> choice{{m.c.y_col[G], -1.0}};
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
      const int x = m.c.arc_col[G * n + H];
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
  lp.messageHandler()->setLogLevel(0);
  lp.getModelPtr()->messageHandler()->setLogLevel(0);
  arc::load(m.rows, m.cols, m.obj, lp);
}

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
    if (!set(m.c.arc_col[G * m.c.n + H])) return {};
    if (!m.pair_col.empty() && (m.z_col[here] >= 0 || m.z_col[next] >= 0)) {
      const auto it = m.pair_col.find(static_cast<std::size_t>(here) * p.numNodes() + next);
      if (it == m.pair_col.end()) return {};
      set(it->second);
    } else if (m.z_col[here] >= 0 && !setEnd(m.out_cols[here], H))
      return {};
    if (m.pair_col.empty() && m.z_col[next] >= 0 && !setEnd(m.in_cols[next], G)) return {};
    if (next > 0) {
      if (!set(m.c.y_col[H])) return {};
      if (m.z_col[next] >= 0) set(m.z_col[next]);
    }
    here = next;
    if (next == 0) break;
  }
  return s;
}

}  // namespace

std::optional<LpBound> lpRewardBound(const SearchProblem& p, double budget, double time_limit_s) {
  const Deadline deadline(time_limit_s);
  const ObjectGraph g = objectGraph(p);
  const double room = budget + toleranceFor(budget);
  const arc::Columns columns = reachableColumns(g, room);
  LpBound result;
  if (noColumns(columns)) {  // nothing reachable: the bound is 0
    result.converged = true;
    return result;
  }
  OsiClpSolverInterface lp;
  loadLp(g, columns, room, lp);
  if (!arc::cutLoop(columns, lp, deadline, result)) return std::nullopt;
  // LP optimality tolerances: never report below a value a plan could reach.
  result.value = std::max(0.0, result.value) * (1 + 1e-9) + 1e-7;
  return result;
}

std::optional<LpBound> objectRewardBound(const SearchProblem& p, double budget, double time_limit_s,
                                         const ObjectBoundSettings& settings) {
  const Deadline deadline(time_limit_s);
  const ObjectGraph g = objectGraph(p);
  const double room = budget + toleranceFor(budget);
  const arc::Columns columns = reachableColumns(g, room);
  LpBound result;
  if (noColumns(columns)) {
    result.converged = result.proven = true;
    return result;
  }
  const ObjectModel m = buildObjectModel(p, g, columns, room, settings.model);
  OsiClpSolverInterface lp;
  loadObjectModel(m, lp);
  // The LP cut loop (as lpRewardBound's, over this model's columns).
  if (!arc::cutLoop(m.c, lp, deadline, result)) return std::nullopt;
  result.lp_value = result.value = std::max(0.0, result.value);
  // CBC's child is killed 0.5 s after its own limit (cbc_milp.cpp): it must end before ours.
  constexpr double kCbcMargin = 0.7;
  if (settings.branch_and_cut && result.converged) {
    for (int c = 0; c < m.cols; ++c)
      if (m.integer[c]) lp.setInteger(c);
    nameColumns(lp);
    arc::SubtourCutGenerator gsec(m.c, m.cols);
    std::vector<double> y, x;
    const std::vector<double> start = settings.start ? startPoint(p, m, *settings.start) : std::vector<double>{};
    // CBC's solution may hold a subtour that slipped past the lazy generator (its heuristics):
    // those cuts become rows and CBC runs again, as compact-milp does.
    while (deadline.secondsLeft() > kCbcMargin + 0.2) {
      CbcSettings s;
      s.time_limit_s = deadline.secondsLeft() - kCbcMargin;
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
      const std::vector<SubtourCut> cuts = arc::integerSubtourCuts(m.c, out.x.data(), y, x);
      if (cuts.empty()) {
        result.proven = true;
        break;
      }
      result.cuts += arc::addSubtourRows(m.c, cuts, lp);
    }
  }
  // LP optimality tolerances: never report below a value a plan could reach.
  result.value = result.value * (1 + 1e-9) + 1e-7;
  return result;
}

}  // namespace osp
