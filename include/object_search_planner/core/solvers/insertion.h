// Cheapest-insertion construction shared by the MILP warm starts and the heuristic.
#pragma once

#include <vector>

#include "object_search_planner/core/problem.h"

namespace osp {

/// Mission time of a node sequence (start excluded), as evaluatePlan defines it.
double tourTime(const SearchProblem& problem, const std::vector<int>& nodes);
double tourReward(const SearchProblem& problem, const std::vector<int>& nodes);

/// Greedy insertion: repeatedly inserts the unvisited object's viewpoint, at the position, with
/// the best reward per added second, while the mission time stays within the budget.
std::vector<int> greedyInsertion(const SearchProblem& problem, double budget, std::vector<int> nodes = {});

/// Extends a tour (ignoring any budget) by cheapest reward-per-time insertions until its reward
/// reaches min_reward. Returns false when even all objects cannot reach it.
bool extendToReward(const SearchProblem& problem, std::vector<int>& nodes, double min_reward);

}  // namespace osp
