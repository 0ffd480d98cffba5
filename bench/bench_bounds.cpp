// The reward bounds side by side on bench_missions' random robot missions: how far each lies
// above the proven optimum (dp, where it finishes) or above the heuristic's reward, and its time.
//   bench_bounds [--sizes 20x4,50x8,...] [--time-limit S (each bound)] [--dp-limit S] [--seeds K]
//                [--cbc-args '-cuts off ...'] [--variants
//                objects-lp,objects-milp,arcends-lp,arcends-milp,viewpoints-lp,viewpoints-milp]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "object_search_planner/core/random_problem.h"
#include "object_search_planner/core/solvers/bounds.h"
#include "object_search_planner/core/solvers/insertion.h"
#include "object_search_planner/core/solvers/solver.h"

using namespace osp;

namespace {

double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  std::string sizes = "20x4,20x8,20x12,50x4,50x8,50x12";
  double limit = 60.0, dp_limit = 60.0;
  int seeds = 1;
  std::vector<std::string> cbc_args;
  // objects-lp, objects-milp, arcends-lp, arcends-milp, viewpoints-lp, viewpoints-milp
  std::string variant_list = "objects-milp,arcends-lp,arcends-milp,viewpoints-lp,viewpoints-milp";
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--sizes"))
      sizes = argv[i + 1];
    else if (!std::strcmp(argv[i], "--time-limit"))
      limit = std::atof(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--dp-limit"))
      dp_limit = std::atof(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--seeds"))
      seeds = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--variants"))
      variant_list = argv[i + 1];
    else if (!std::strcmp(argv[i], "--cbc-args")) {
      std::stringstream a(argv[i + 1]);
      std::string w;
      while (a >> w) cbc_args.push_back(w);
    }
  }
  std::vector<std::string> variants;
  {
    std::stringstream vs(variant_list);
    std::string v;
    while (std::getline(vs, v, ',')) variants.push_back(v);
  }
  std::printf("| objects x viewpoints | seed | reference | lpRewardBound |");
  for (const auto& v : variants) std::printf(" %s |", v.c_str());
  std::printf("\n|---|---|---|---|");
  for (std::size_t i = 0; i < variants.size(); ++i) std::printf("---|");
  std::printf("\n");
  std::stringstream list(sizes);
  std::string item;
  while (std::getline(list, item, ',')) {
    int n = 0, m = 0;
    if (std::sscanf(item.c_str(), "%dx%d", &n, &m) != 2) continue;
    for (int k = 0; k < seeds; ++k) {
      const SearchProblem p = gridMission(n, m, benchMissionSeed(n, m, k));
      SolveOptions o;
      o.budget = gridMissionBudget(p);
      // The reference: dp's optimum where it proves one, else the heuristic's reward (10 s).
      o.time_limit_s = 10.0;
      const SolveResult h = makeSolver("heuristic")->solve(p, o);
      double ref = h.reward;
      std::string ref_name = "heuristic";
      if (n <= 64 && dp_limit > 0) {
        SolveOptions d = o;
        d.time_limit_s = dp_limit;
        d.initial_plan = h.plan;
        try {
          const SolveResult dp = makeSolver("dp")->solve(p, d);
          if (dp.status == SolveStatus::Optimal) ref = dp.reward, ref_name = "dp optimum";
        } catch (const std::exception&) {}
      }
      std::printf("| %d x %d | %u | %s %.2f |", n, m, 100 * n + m + 7919 * k, ref_name.c_str(), ref);
      auto cell = [&](const std::optional<LpBound>& b, double t) {
        if (!b) return std::printf(" none (%.1f s) |", t), void();
        std::printf(" %.2f (+%.1f%%, %.1f s%s) |", b->value, 100.0 * (b->value - ref) / ref, t,
                    b->branched ? (b->proven ? ", solved" : ", stopped") : (b->converged ? "" : ", unconverged"));
      };
      auto t0 = std::chrono::steady_clock::now();
      const std::optional<LpBound> lp = lpRewardBound(p, o.budget, limit);
      cell(lp, seconds(t0));
      for (const std::string& v : variants) {
        ObjectBoundSettings s;
        s.model = v[0] == 'o'   ? ObjectBoundModel::Objects
                  : v[0] == 'a' ? ObjectBoundModel::ArcEnds
                                : ObjectBoundModel::Viewpoints;
        s.branch_and_cut = v.find("milp") != std::string::npos;
        s.start = h.plan;
        s.cbc_args = cbc_args;
        t0 = std::chrono::steady_clock::now();
        const std::optional<LpBound> b = objectRewardBound(p, o.budget, limit, s);
        cell(b, seconds(t0));
      }
      std::printf("\n");
      std::fflush(stdout);
    }
  }
  return 0;
}
