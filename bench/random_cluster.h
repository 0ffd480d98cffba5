// Random-cluster SOP instances (issue 17): the node coordinates of a Set 1 file, its nodes but
// the depot assigned to the same number of sets at random (scattered, not geometric clusters),
// profits p1 (set size) or p2 (the Set 1 node profits summed per set), TMAX = floor(T% of a GTSP
// tour through every set). Everything is a function of (Set 1 file, seed, T, profit kind): the
// random numbers come from std::mt19937_64 used raw (no std:: distributions, whose output is
// implementation-defined), the GTSP tour from a fixed number of iterated local-search steps.
// Header-only: for bench/make_random_cluster.cpp and its unit test.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstdint>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "object_search_planner/core/solvers/heuristic.h"
#include "object_search_planner/core/solvers/insertion.h"
#include "object_search_planner/io/sop_format.h"

namespace osp::random_cluster {

/// The parts of a Set 1 file a random clustering keeps.
struct BaseInstance {
  std::string name;                      ///< NAME without the _T.._p. suffix, e.g. 20kroA100
  std::string edge_weight_type;          ///< CEIL_2D in Set 1
  std::vector<std::string> coord_lines;  ///< NODE_COORD_SECTION lines, verbatim, node 1 first
  std::size_t num_sets = 0;              ///< sets besides the depot's (the number in the name)
};

inline std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r"), e = s.find_last_not_of(" \t\r");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

/// Reads the coordinates and the number of sets of a Set 1 file (its own sets are dropped).
inline BaseInstance parseBase(const std::string& text) {
  BaseInstance b;
  std::istringstream in(text);
  std::string line;
  bool coords = false;
  std::size_t sets = 0, dimension = 0;
  while (std::getline(in, line)) {
    const std::string l = trim(line);
    if (l.empty()) continue;
    if (coords) {
      if (l.rfind("GTSP_SET_SECTION", 0) == 0) break;
      b.coord_lines.push_back(l);
      continue;
    }
    auto value = [&](const std::string& key) { return trim(l.substr(key.size() + 1)); };
    if (l.rfind("NAME:", 0) == 0) {
      b.name = value("NAME");
      const auto cut = b.name.find("_T");
      if (cut != std::string::npos) b.name = b.name.substr(0, cut);
    } else if (l.rfind("EDGE_WEIGHT_TYPE:", 0) == 0) {
      b.edge_weight_type = value("EDGE_WEIGHT_TYPE");
    } else if (l.rfind("SETS:", 0) == 0) {
      sets = std::stoul(value("SETS"));
    } else if (l.rfind("DIMENSION:", 0) == 0) {
      dimension = std::stoul(value("DIMENSION"));
    } else if (l.rfind("NODE_COORD_SECTION", 0) == 0) {
      coords = true;
    }
  }
  if (sets < 2 || b.coord_lines.size() != dimension || dimension < sets)
    throw std::invalid_argument("random_cluster: not a Set 1 file (SETS, DIMENSION, NODE_COORD_SECTION)");
  b.num_sets = sets - 1;  // set 0 is the depot's
  return b;
}

/// Set 1's pseudo-random node profit: 1 + (41 j mod 100) for node id j (1-based); summed per set
/// it reproduces every p2 set profit of the 204 Set 1 p2 files (11,992 sets).
inline long nodeProfitP2(int node_id) { return 1 + (41L * node_id) % 100; }

/// sets[0] = {1} (the depot, as in Set 1); nodes 2..n go to sets 1..k, the first k of a random
/// permutation one to each set (none empty), the others to a uniformly random set. Node ids are
/// 1-based and sorted within each set.
inline std::vector<std::vector<int>> randomSets(std::size_t n, std::size_t k, std::uint64_t seed) {
  if (k < 1 || n < k + 1) throw std::invalid_argument("random_cluster: need at least one node per set");
  std::mt19937_64 rng(seed);
  std::vector<int> nodes;
  for (std::size_t v = 2; v <= n; ++v) nodes.push_back(static_cast<int>(v));
  for (std::size_t i = nodes.size() - 1; i > 0; --i) std::swap(nodes[i], nodes[rng() % (i + 1)]);  // Fisher-Yates
  std::vector<std::vector<int>> sets(k + 1);
  sets[0] = {1};
  for (std::size_t i = 0; i < nodes.size(); ++i) sets[i < k ? i + 1 : 1 + rng() % k].push_back(nodes[i]);
  for (auto& s : sets) std::sort(s.begin(), s.end());
  return sets;
}

/// The seed of one clustering: FNV-1a of the instance name, mixed with the suite seed.
inline std::uint64_t clusteringSeed(const std::string& name, std::uint64_t seed) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : name) h = (h ^ c) * 1099511628211ULL;
  return h ^ (seed * 0x9E3779B97F4A7C15ULL);
}

/// The SOP text; profits p1 (profit_kind 1) or p2 (2).
inline std::string sopText(const BaseInstance& b, const std::string& file_name, const std::string& comment, double tmax,
                           const std::vector<std::vector<int>>& sets, int profit_kind) {
  std::ostringstream out;
  out << "NAME: " << file_name << "\nTYPE: TSP\nCOMMENT: " << comment << "\nDIMENSION: " << b.coord_lines.size()
      << "\nTMAX: " << static_cast<long long>(tmax) << "\nSETS: " << sets.size()
      << "\nEDGE_WEIGHT_TYPE: " << b.edge_weight_type << "\nNODE_COORD_SECTION\n";
  for (const auto& l : b.coord_lines) out << l << "\n";
  out << "GTSP_SET_SECTION: set_id set_profit id-vertex-list\n";
  for (std::size_t s = 0; s < sets.size(); ++s) {
    long profit = 0;
    if (s > 0)
      for (int v : sets[s]) profit += profit_kind == 1 ? 1 : nodeProfitP2(v);
    out << s << " " << profit;
    for (int v : sets[s]) out << " " << v;
    out << "\n";
  }
  return out.str();
}

/// Full-scan 2-opt, or-opt (segments of 1-3 nodes) and relocation of one object to its best place
/// and viewpoint on a tour with the depot fixed, then the exact viewpoint choice for the order
/// (bestViewpointsForOrder), until none shortens it. Its own code, not the heuristic's moves, so the suite's TMAX does
/// not change when the heuristic does.
inline void localSearch(const SearchProblem& p, std::vector<int>& t) {
  auto at = [&](std::ptrdiff_t i) { return i < 0 || i >= static_cast<std::ptrdiff_t>(t.size()) ? 0 : t[i]; };
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(t.size());
  for (bool changed = true; changed;) {
    changed = false;
    for (std::ptrdiff_t i = 0; i < n; ++i)  // 2-opt: reverse t[i..j] (symmetric travel times)
      for (std::ptrdiff_t j = i + 1; j < n; ++j)
        if (p.travel(at(i - 1), t[j]) + p.travel(t[i], at(j + 1)) <
            p.travel(at(i - 1), t[i]) + p.travel(t[j], at(j + 1)) - 1e-9) {
          std::reverse(t.begin() + i, t.begin() + j + 1);
          changed = true;
        }
    for (std::ptrdiff_t len = 1; len <= 3; ++len)  // or-opt: move t[i..i+len) between t[q-1], t[q]
      for (std::ptrdiff_t i = 0; i + len <= n; ++i) {
        const int first = t[i], last = t[i + len - 1], a = at(i - 1), b = at(i + len);
        const double removed = p.travel(a, first) + p.travel(last, b) - p.travel(a, b);
        for (std::ptrdiff_t q = 0; q <= n; ++q) {
          if (q >= i && q <= i + len) continue;
          const int u = at(q - 1), v = q == n ? 0 : t[q];
          if (p.travel(u, first) + p.travel(last, v) - p.travel(u, v) < removed - 1e-9) {
            std::vector<int> seg(t.begin() + i, t.begin() + i + len);
            t.erase(t.begin() + i, t.begin() + i + len);
            const std::ptrdiff_t to = q > i ? q - len : q;
            t.insert(t.begin() + to, seg.begin(), seg.end());
            changed = true;
            break;
          }
        }
      }
    for (std::ptrdiff_t i = 0; i < n; ++i) {  // relocate: one object to its best place and viewpoint
      const int a = at(i - 1), b = at(i + 1), object = p.objectOf(t[i]);
      const double removed = p.travel(a, t[i]) + p.travel(t[i], b) - p.travel(a, b);
      std::vector<int> rest(t);
      rest.erase(rest.begin() + i);
      double best_add = removed - 1e-9;
      int best_w = -1;
      std::size_t best_q = 0;
      for (std::size_t v = 0; v < p.objects[object].viewpoints.size(); ++v) {
        const int w = p.node(object, static_cast<int>(v));
        for (std::size_t q = 0; q <= rest.size(); ++q) {
          const int u = q == 0 ? 0 : rest[q - 1], x = q == rest.size() ? 0 : rest[q];
          const double add = p.travel(u, w) + p.travel(w, x) - p.travel(u, x);
          if (add < best_add) best_add = add, best_w = w, best_q = q;
        }
      }
      if (best_w < 0) continue;
      rest.insert(rest.begin() + static_cast<std::ptrdiff_t>(best_q), best_w);
      t = std::move(rest);
      changed = true;
    }
    std::vector<int> order;
    for (int w : t) order.push_back(p.objectOf(w));
    std::vector<int> best = bestViewpointsForOrder(p, order);
    if (tourTime(p, best) < tourTime(p, t) - 1e-9) t = std::move(best), changed = true;
  }
}

/// A short GTSP tour through every object of p (travel time, the depot fixed): greedy insertion,
/// then `iterations` steps of iterated local search (double-bridge kick and one random viewpoint,
/// then localSearch), keeping the shortest. Deterministic: no clock, random numbers from
/// mt19937_64 used raw.
inline double gtspTourTime(const SearchProblem& p, int iterations, std::uint64_t seed,
                           std::vector<int>* tour = nullptr) {
  std::vector<int> best = greedyInsertion(p, std::numeric_limits<double>::infinity());
  if (best.size() != p.numObjects()) throw std::logic_error("random_cluster: greedy insertion missed a set");
  localSearch(p, best);
  double best_time = tourTime(p, best);
  std::mt19937_64 rng(seed);
  const std::size_t m = best.size();
  for (int it = 0; it < iterations && m >= 8; ++it) {
    std::size_t cut[3];
    for (auto& c : cut) c = 1 + rng() % (m - 1);
    std::sort(cut, cut + 3);
    if (cut[0] == cut[1] || cut[1] == cut[2]) continue;
    std::vector<int> kicked(best.begin(), best.begin() + cut[0]);  // A B C D -> A C B D
    kicked.insert(kicked.end(), best.begin() + cut[1], best.begin() + cut[2]);
    kicked.insert(kicked.end(), best.begin() + cut[0], best.begin() + cut[1]);
    kicked.insert(kicked.end(), best.begin() + cut[2], best.end());
    const std::size_t at = rng() % m;
    const int object = p.objectOf(kicked[at]);
    kicked[at] = p.node(object, static_cast<int>(rng() % p.objects[object].viewpoints.size()));
    localSearch(p, kicked);
    const double time = tourTime(p, kicked);
    if (time < best_time - 1e-9) best = std::move(kicked), best_time = time;
  }
  if (tour) *tour = best;
  return best_time;
}

/// One random-cluster file: the text with TMAX = floor(t_percent% of the GTSP tour); the tour
/// time is returned in gtsp_time.
inline std::string makeFile(const BaseInstance& b, std::uint64_t seed, int t_percent, int profit_kind,
                            int gtsp_iterations, double* gtsp_time = nullptr) {
  const auto sets = randomSets(b.coord_lines.size(), b.num_sets, clusteringSeed(b.name, seed));
  const std::string file_name =
      b.name + "_rc" + std::to_string(seed) + "_T" + std::to_string(t_percent) + "_p" + std::to_string(profit_kind);
  // The tour does not depend on T or the profits: all sets, travel time only.
  const SearchProblem all = parseSop(sopText(b, file_name, "", 1e12, sets, profit_kind), file_name);
  const double tour = gtspTourTime(all, gtsp_iterations, seed);
  if (gtsp_time) *gtsp_time = tour;
  const double tmax = std::floor(t_percent * tour / 100.0 + 1e-9);
  std::ostringstream comment;
  comment << "random clustering of " << b.name << " (bench/make_random_cluster, seed " << seed
          << "); TMAX = " << t_percent << "% of a GTSP tour of " << static_cast<long long>(tour) << " ("
          << gtsp_iterations << " local-search iterations)";
  return sopText(b, file_name, comment.str(), tmax, sets, profit_kind);
}

}  // namespace osp::random_cluster
