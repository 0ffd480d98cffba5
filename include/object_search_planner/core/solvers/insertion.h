// Cheapest-insertion construction shared by the MILP warm starts and the heuristic.
#pragma once

#include <functional>
#include <vector>

#include "object_search_planner/core/problem.h"

namespace osp {

/// Mission time of a node sequence (start excluded), as evaluatePlan defines it.
double tourTime(const SearchProblem& problem, const std::vector<int>& nodes);
double tourReward(const SearchProblem& problem, const std::vector<int>& nodes);

/// Added mission time of inserting node w before position pos (start at both ends of the tour).
double insertionDelta(const SearchProblem& problem, const std::vector<int>& nodes, int w, std::size_t pos);
/// Mission time saved by removing the node at position i.
double removalSaving(const SearchProblem& problem, const std::vector<int>& nodes, std::size_t i);

/// Greedy insertion: repeatedly inserts the unvisited object's viewpoint, at the position, with
/// the best reward per added second, while the mission time stays within the budget. `stop`
/// (polled once per viewpoint considered) ends it early with the tour built so far: its
/// O(objects^3) steps took seconds at 5000 objects.
std::vector<int> greedyInsertion(const SearchProblem& problem, double budget, std::vector<int> nodes = {},
                                 const std::function<bool()>& stop = {});

/// Extends a tour (ignoring any budget) by cheapest reward-per-time insertions until its reward
/// reaches min_reward. Returns false when even all objects cannot reach it.
bool extendToReward(const SearchProblem& problem, std::vector<int>& nodes, double min_reward);

}  // namespace osp
