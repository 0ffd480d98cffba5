// The pieces of the heuristic's variable neighbourhood search (heuristic.h), each testable on
// its own: the tour index with its neighbour lists, the route moves (fixed objects: 2-opt,
// or-opt, viewpoint re-selection) and the object moves (insert, swap in, 2-for-1 swap, forced
// insertion). Every move keeps Tour::time and Tour::reward equal to tourTime / tourReward of its
// nodes. Not a stable interface: for heuristic.cpp and its tests.
#pragma once

#include <cstddef>
#include <limits>
#include <random>
#include <vector>

#include "object_search_planner/core/deadline.h"
#include "object_search_planner/core/solvers/solver.h"

namespace osp::vns {

// Granular cheapest insertion: a node's slots are tried next to the kSlotNeighbours objects of
// the tour nearest to it (and at both ends), not at every position; tours of at most
// kFullScanTour nodes are scanned whole. On 1000-node files the full scans were ~75% of the time.
constexpr std::size_t kSlotNeighbours = 10;
constexpr std::size_t kFullScanTour = 16;
// Likewise, 2-opt and or-opt on long tours try the moves that join a node to one of its
// kMoveNeighbours nearest tour objects.
constexpr std::size_t kMoveNeighbours = 8;

struct Tour {
  std::vector<int> nodes;
  double time = 0.0;    ///< tourTime(nodes)
  double reward = 0.0;  ///< tourReward(nodes)
};

Tour makeTour(const SearchProblem& problem, std::vector<int> nodes);
/// More reward, or the same reward faster (lexBetter).
bool better(const Tour& a, const Tour& b);

/// The solve's Deadline (core/deadline.h: its time limit and cancel flag), read on every 16th
/// call only (the calls sit in inner loops of microseconds). Once up, stays up.
class ThrottledDeadline {
 public:
  explicit ThrottledDeadline(const SolveOptions& options) : deadline_(Deadline::of(options)) {}
  bool timeUp() {
    if (expired_ || (++calls_ & 15) != 0) return expired_;
    return expired_ = deadline_.expired();
  }

 private:
  const Deadline deadline_;
  bool expired_ = false;
  unsigned calls_ = 0;
};

/// Where a node would go in a tour: before nodes[pos], adding `added` seconds.
struct Slot {
  double added = std::numeric_limits<double>::infinity();
  std::size_t pos = 0;
};

/// Per-node data (observation time, reward, neighbour lists) and the index of one tour: where
/// each object sits and the travel time into each position. The slot and neighbour queries read
/// the tour last passed to index().
class TourIndex {
 public:
  explicit TourIndex(const SearchProblem& problem);
  /// The index of `sub`, `full`'s problem restricted to some of its objects (each with all its
  /// viewpoints, in file order; node_to_full maps sub's nodes to full's): the neighbour lists are
  /// full's filtered, the same as sorting anew, without the O(n m log m) set-up (the team
  /// heuristic restricts each robot's problem on every local search).
  TourIndex(const SearchProblem& sub, const TourIndex& full, const std::vector<int>& node_to_full);

  const SearchProblem& problem() const { return p_; }
  bool symmetric() const { return symmetric_; }
  double observeTime(int w) const { return obs_[w]; }
  double reward(int w) const { return reward_[w]; }
  /// Travel times from node w (a row of the row-major matrix).
  const double* row(int w) const { return p_.travelMatrix().data() + static_cast<std::size_t>(w) * p_.numNodes(); }

  /// Marks where each object sits in `nodes` and caches its edges' travel times.
  void index(const std::vector<int>& nodes);
  /// Travel time into position pos of the indexed tour (pos == size: the way home).
  double edgeTime(std::size_t pos) const { return edge_time_[pos]; }

  /// insertionDelta with the observation time read from the cache (the hot loops' main cost).
  double addedTime(const std::vector<int>& nodes, int w, std::size_t pos) const {
    const int a = pos == 0 ? 0 : nodes[pos - 1], b = pos == nodes.size() ? 0 : nodes[pos];
    return p_.travel(a, w) + obs_[w] + p_.travel(w, b) - (nodes.empty() ? 0.0 : p_.travel(a, b));
  }
  /// Exact: every position.
  Slot scanSlots(const std::vector<int>& nodes, int w) const;
  /// Granular: both ends of the tour and both sides of the kSlotNeighbours tour objects nearest
  /// to w. `nodes` must be the tour last indexed.
  Slot cheapestSlot(const std::vector<int>& nodes, int w) const;

  /// Calls f(position) for the `count` objects of the indexed tour nearest to node w (its own
  /// object included when it is in the tour). Only for problems of more than kFullScanTour objects.
  template <class F>
  void forNearPositions(int w, std::size_t count, F&& f) const {
    const std::size_t m = p_.numObjects();
    const int* near = nearestObjects(w);
    for (std::size_t q = 0, found = 0; q < m && found < count; ++q) {
      const int pos = position_of_object_[near[q]];
      if (pos < 0) continue;
      ++found;
      f(static_cast<std::size_t>(pos));
    }
  }

 private:
  const SearchProblem& p_;
  const bool symmetric_;
  std::vector<double> obs_, reward_;  // observation time and reward per node
  // Node w's objects, nearest first, sorted on first use: the O(n^2 log n) set-up of every row
  // took seconds at 5000 objects before the search (and its deadline) began.
  const int* nearestObjects(int w) const;
  mutable std::vector<std::vector<int>> nearest_objects_;  // per node, empty until used (long tours only)
  // A restricted index filters the full index's rows (its own rows are built from them on use).
  const TourIndex* full_ = nullptr;
  std::vector<int> node_to_full_, local_object_;  // sub node -> full node; full object -> sub object or -1
  std::vector<int> position_of_object_;           // in the tour last indexed, -1 if not in it
  std::vector<int> indexed_objects_;
  std::vector<double> edge_time_;  // travel time into each position of that tour
};

// ---- route moves: the same objects, a faster tour

/// Reverses segments while that shortens the tour (long tours: only the reversals that make a
/// node adjacent to one of its kMoveNeighbours nearest tour objects). True when it changed t.
bool twoOpt(TourIndex& index, Tour& t, ThrottledDeadline& deadline);
/// Moves segments of 1-3 nodes to their best other place while that shortens the tour.
bool orOpt(TourIndex& index, Tour& t, ThrottledDeadline& deadline);
/// Exact viewpoint re-selection for t's object order (fasterViewpoints): taken when strictly
/// faster and never lower in reward. True when it changed t.
bool reselectViewpoints(const SearchProblem& problem, Tour& t);
/// 2-opt, or-opt, viewpoint re-selection until none gains.
void shorten(TourIndex& index, Tour& t, ThrottledDeadline& deadline);

// ---- object moves: other objects, within the budget

/// Drops the objects that save the most time per reward lost until t fits `budget` (never one
/// of `keep` (per node) while others are left; `keep` empty: none kept). Removing a viewpoint can
/// make a tour longer when times break the triangle inequality, so every removal ends here.
void fitBudget(const SearchProblem& problem, double budget, Tour& t, std::vector<char> keep = {});

class ObjectMoves {
 public:
  ObjectMoves(TourIndex& index, double budget, ThrottledDeadline& deadline, std::mt19937& rng)
      : ix_(index),
        p_(index.problem()),
        budget_(budget),
        deadline_(deadline),
        rng_(rng),
        slot_of_node_(index.problem().numNodes()) {}

  /// Cheapest insertions of unvisited objects while the budget allows, best reward per added
  /// second first (scores perturbed by up to `noise` after a shake). True when it added any.
  bool insertAll(Tour& t, double noise = 0.0);
  /// Replaces one visited object by an unvisited one: more reward within the budget, or the
  /// same reward faster. True when it changed t (then better(t, before)).
  bool swapIn(Tour& t);
  /// Replaces two visited objects by one unvisited object worth at least as much, within the
  /// budget. True when it changed t (then better(t, before)).
  bool swapTwoForOne(Tour& t);
  /// Forces up to k random unvisited objects in (cheapest slot), then drops the objects that save
  /// the most time per reward lost until the tour fits the budget.
  void forceIn(Tour& t, int k);

 private:
  struct TwoForOne {
    double reward = 0.0, time = 0.0;
    std::size_t i = 0, j = 0, pos = 0;
    int w = -1;
  };
  std::vector<int> applied(const Tour& t, const TwoForOne& m) const;

  TourIndex& ix_;
  const SearchProblem& p_;
  const double budget_;
  ThrottledDeadline& deadline_;
  std::mt19937& rng_;
  std::vector<int> slots_tour_;  // the tour insertAll left slot_of_node_ for
  std::vector<Slot> slot_of_node_;
};

}  // namespace osp::vns
