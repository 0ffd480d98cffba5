#include "object_search_planner/core/random_problem.h"

#include <cmath>
#include <random>

#include "object_search_planner/core/solvers/insertion.h"

namespace osp {

SearchProblem makeRandomMission(const RandomMissionSpec& s) {
  std::mt19937 rng(s.seed);
  std::uniform_real_distribution<double> pos(0.0, s.width_m), angle(-M_PI, M_PI), u01(0.0, 1.0);
  SearchProblem p;
  p.name = "mission_" + std::to_string(s.objects) + "x" + std::to_string(s.viewpoints_per_object) + "_s" +
           std::to_string(s.seed);
  p.start = {s.width_m / 2, s.width_m / 2, 0.0};
  for (int i = 0; i < s.objects; ++i) {
    SearchObject o;
    o.id = "obj" + std::to_string(i);
    o.reward = s.unit_rewards ? 1.0 : 1.0 + std::floor(3 * u01(rng));
    const double ox = pos(rng), oy = pos(rng);
    for (int j = 0; j < s.viewpoints_per_object; ++j) {
      const double a = angle(rng), r = 0.8 + 1.2 * u01(rng);
      Viewpoint v;
      v.pose = {ox + r * std::cos(a), oy + r * std::sin(a), std::atan2(-std::sin(a), -std::cos(a))};
      v.observe_time = s.observe_time;
      v.p_success = s.unit_rewards ? 1.0 : 0.5 + 0.5 * u01(rng);
      o.viewpoints.push_back(v);
    }
    p.objects.push_back(o);
  }
  p.finalize(s.speed);
  if (s.grid_like) {
    // Walls force detours: each leg costs its Manhattan length times a random factor per
    // ordered pair (one-way doors, slopes), so the matrix is asymmetric and non-metric.
    const std::size_t n = p.numNodes();
    for (std::size_t a = 0; a < n; ++a)
      for (std::size_t b = 0; b < n; ++b) {
        if (a == b) continue;
        const Pose2D& pa = p.poseOf(static_cast<int>(a));
        const Pose2D& pb = p.poseOf(static_cast<int>(b));
        const double manhattan = std::abs(pa.x - pb.x) + std::abs(pa.y - pb.y);
        p.setTravel(static_cast<int>(a), static_cast<int>(b), manhattan * (1.0 + 0.5 * u01(rng)) / s.speed);
      }
  }
  return p;
}

SearchProblem gridMission(int objects, int viewpoints, unsigned seed) {
  RandomMissionSpec spec;
  spec.objects = objects;
  spec.viewpoints_per_object = viewpoints;
  spec.width_m = 10.0 * std::sqrt(objects);
  spec.grid_like = true;
  spec.unit_rewards = false;
  spec.seed = seed;
  return makeRandomMission(spec);
}

unsigned benchMissionSeed(int objects, int viewpoints, int extra_seed) {
  return static_cast<unsigned>(100 * objects + viewpoints + 7919 * extra_seed);
}

double gridMissionBudget(const SearchProblem& p) { return 0.4 * tourTime(p, greedyInsertion(p, 1e18)); }

}  // namespace osp
