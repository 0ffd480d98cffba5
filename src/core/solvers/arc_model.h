// The arc (flow) model of one tour and its subtour elimination, written once for compact-milp
// (compact_milp.cpp: a node per viewpoint) and the two LP bounds (bounds.cpp: a node per
// object): the columns (y per node, x per arc), the degree rows, the time row, the GSECs as a
// lazy CBC cut generator and as rows, and the LP cut loop. Node 0 is the start and home. Not a
// stable interface: for those two files and their tests. Internal to the solvers library (not
// installed): no public header names a Coin type.
#pragma once

#include <coin/CglCutGenerator.hpp>
#include <coin/OsiClpSolverInterface.hpp>
#include <coin/OsiRowCut.hpp>

#include <cstddef>
#include <utility>
#include <vector>

#include "object_search_planner/core/deadline.h"
#include "object_search_planner/core/solvers/bounds.h"
#include "object_search_planner/core/solvers/compact_milp.h"

namespace osp {

/// The cut x(delta-(S)) - y_k >= 0 as a row over a model's columns: y_col per node (the start's
/// unused), arc_col dense n x n, -1 where an arc has no column.
OsiRowCut subtourRow(std::size_t num_nodes, const std::vector<int>& y_col, const std::vector<int>& arc_col,
                     const SubtourCut& cut);

}  // namespace osp

namespace osp::arc {

/// One row as (column, coefficient) pairs.
using Row = std::vector<std::pair<int, double>>;

/// The arc model's columns: y_v per node a tour may visit, x_uw per arc it may use; y columns
/// first, then the x columns, contiguous. A model's other columns (the object bound's viewpoint
/// and arc-end columns) are numbered after these.
struct Columns {
  std::size_t n = 0;
  std::vector<int> y_col;                 ///< per node; -1: no column (always for node 0)
  std::vector<int> arc_col;               ///< dense n x n, row-major; -1: no column
  std::vector<std::pair<int, int>> arcs;  ///< (u, w) of each x column, in column order
  int first_arc = 0;                      ///< the first x column
  int cols = 0;                           ///< y and x columns

  int arcColumn(std::size_t a) const { return first_arc + static_cast<int>(a); }
};

/// y columns for the nodes v >= 1 with keep_node(v), in node order, then an x column for each
/// arc u != w with keep_arc(u, w) whose ends have columns (or are node 0), row-major.
template <class KeepNode, class KeepArc>
Columns makeColumns(std::size_t n, KeepNode keep_node, KeepArc keep_arc) {
  Columns c;
  c.n = n;
  c.y_col.assign(n, -1);
  for (std::size_t v = 1; v < n; ++v)
    if (keep_node(v)) c.y_col[v] = c.cols++;
  c.first_arc = c.cols;
  c.arc_col.assign(n * n, -1);
  for (std::size_t u = 0; u < n; ++u)
    for (std::size_t w = 0; w < n; ++w) {
      if (u == w || (u > 0 && c.y_col[u] < 0) || (w > 0 && c.y_col[w] < 0) || !keep_arc(u, w)) continue;
      c.arc_col[u * n + w] = c.cols++;
      c.arcs.emplace_back(static_cast<int>(u), static_cast<int>(w));
    }
  return c;
}

/// Rows before they are loaded into CLP.
struct Rows {
  std::vector<Row> rows;
  std::vector<double> lb, ub;
  void add(Row r, double l, double u) {
    rows.push_back(std::move(r));
    lb.push_back(l);
    ub.push_back(u);
  }
};

/// Where the start's rows go and whether visits are linked to the start's departure.
struct DegreeRowOptions {
  bool start_rows_first = false;  ///< the start's two rows before the others (the object LP bound's order)
  bool link_to_start = true;      ///< y_v - out(0) <= 0 for every node with a column
};

/// out(v) - y_v = 0 and in(v) - y_v = 0 for every node with a y column; out(0) - in(0) = 0 and
/// out(0) <= 1 (the tour leaves the start at most once); y_v - out(0) <= 0 (link_to_start).
void addDegreeRows(const Columns& c, Rows& rows, DegreeRowOptions options = {});

/// sum of node_time(v) y_v + arc_time(u, w) x_uw over the columns, the zero terms left out.
template <class NodeTime, class ArcTime>
Row timeRow(const Columns& c, NodeTime node_time, ArcTime arc_time) {
  Row r;
  for (std::size_t v = 1; v < c.n; ++v)
    if (c.y_col[v] >= 0)
      if (const double t = node_time(v); t > 0) r.push_back({c.y_col[v], t});
  for (std::size_t a = 0; a < c.arcs.size(); ++a)
    if (const double t = arc_time(c.arcs[a].first, c.arcs[a].second); t > 0) r.push_back({c.arcColumn(a), t});
  return r;
}

/// Loads `cols` columns in [0, 1] with `objective` and the rows into lp (CLP's log off).
void load(const Rows& rows, int cols, const std::vector<double>& objective, OsiClpSolverInterface& lp);

/// The model's point at a solution: y per node (0 without a column), x dense n x n (negative
/// values as 0).
void pointOf(const Columns& c, const double* solution, std::vector<double>& y, std::vector<double>& x);

/// The GSECs that an integer solution violates (its values rounded at 0.5; empty: no subtour),
/// and its y and x rounded.
std::vector<SubtourCut> integerSubtourCuts(const Columns& c, const double* solution, std::vector<double>& y,
                                           std::vector<double>& x);

/// Adds the cuts as rows of lp; returns how many.
int addSubtourRows(const Columns& c, const std::vector<SubtourCut>& cuts, OsiSolverInterface& lp);

/// GSECs separated at CBC's LP and integer solutions (lazy constraints) over a model whose
/// columns start with c's and number `model_cols` in all.
class SubtourCutGenerator : public CglCutGenerator {
 public:
  SubtourCutGenerator(Columns columns, int model_cols) : c_(std::move(columns)), model_cols_(model_cols) {}
  CglCutGenerator* clone() const override { return new SubtourCutGenerator(*this); }
  bool needsOptimalBasis() const override { return false; }
  void generateCuts(const OsiSolverInterface& si, OsiCuts& cs, const CglTreeInfo info = CglTreeInfo()) override;

 private:
  Columns c_;
  int model_cols_ = 0;
};

/// The LP relaxation's cut loop: solves, adds the violated GSECs as rows, solves again, until
/// none is violated or the deadline; `result` holds the last proven value (value, cut_rounds,
/// cuts, converged). Returns false when no LP was proven optimal.
bool cutLoop(const Columns& c, OsiClpSolverInterface& lp, const Deadline& deadline, LpBound& result);

}  // namespace osp::arc
