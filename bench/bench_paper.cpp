// Reproduces the paper's Fig. 2 (MILP.7 solve time against R_min for 6 and 7 candidate objects
// and 1..6 viewpoints per object) with CBC, compares the Alg. 1 strategies and the DP on the same
// instances, and writes the Fig. 3 plans (one instance, every R_min) as CSV for plotting.
#include <CLI/CLI.hpp>

#include <chrono>
#include <fstream>
#include <iostream>

#include "object_search_planner/core/iterative.h"
#include "object_search_planner/core/random_problem.h"
#include "object_search_planner/core/solvers/dmdp_milp.h"
#include "object_search_planner/core/solvers/dp.h"

using namespace osp;

int main(int argc, char** argv) {
  CLI::App app{"Fig. 2 / Fig. 3 of Boussard & Miura with CBC"};
  std::string out_dir = "bench/results";
  int seeds = 3, max_vps = 6;
  double time_limit = 60, budget_fraction = 0.5;
  app.add_option("--out", out_dir);
  app.add_option("--seeds", seeds);
  app.add_option("--max-viewpoints", max_vps);
  app.add_option("--time-limit", time_limit, "per MILP");
  app.add_option("--budget-fraction", budget_fraction,
                 "budget for the strategy runs, as a fraction of the all-objects tour");
  std::vector<int> object_counts{6, 7};
  bool append = false;
  app.add_option("--objects", object_counts, "candidate object counts to run");
  app.add_flag("--append", append, "append to the CSV files instead of starting them anew");
  CLI11_PARSE(app, argc, argv);

  const auto mode = append ? std::ios::app : std::ios::trunc;
  std::ofstream fig2(out_dir + "/fig2_milp_time.csv", mode), strat(out_dir + "/fig2_strategies.csv", mode);
  std::ofstream fig3;
  if (!append) fig3.open(out_dir + "/fig3_plans.csv");
  if (!append) {
    fig2 << "objects,viewpoints,seed,states,state_actions,min_reward,status,mission_time,solve_time_s\n";
    strat << "objects,viewpoints,seed,budget,solver,strategy,status,reward,mission_time,milps,total_time_s\n";
  }
  for (int n : object_counts)
    for (int m = 1; m <= max_vps; ++m)
      for (int seed = 1; seed <= seeds; ++seed) {
        RandomMissionSpec spec;
        spec.objects = n;
        spec.viewpoints_per_object = m;
        spec.seed = static_cast<unsigned>(1000 * n + 10 * m + seed);
        const SearchProblem p = makeRandomMission(spec);
        DmdpMilp milp(p, 1'000'000);
        // Fig. 2: one MILP per R_min, no budget row, as the paper timed it.
        double all_objects_time = 0;
        for (int r = 1; r <= n; ++r) {
          milp.setMinReward(r);
          const DmdpMilp::Solution s = milp.solve(time_limit, nullptr, false);
          const double t = evaluatePlan(p, s.plan).mission_time;
          if (r == n) all_objects_time = t;
          fig2 << n << "," << m << "," << seed << "," << milp.dmdp().states().size() << ","
               << milp.dmdp().actions().size() << "," << r << ","
               << (s.status == MilpStatus::Optimal ? "optimal" : "limit") << "," << t << "," << s.seconds << "\n"
               << std::flush;
          if (n == 6 && m == 3 && seed == 1) {
            const auto nodes = nodesOfPlan(p, s.plan);
            fig3 << r << ",start," << p.start.x << "," << p.start.y << "\n";
            for (int w : nodes)
              fig3 << r << "," << p.objects[p.objectOf(w)].id << "," << p.poseOf(w).x << "," << p.poseOf(w).y << "\n";
            fig3 << r << ",start," << p.start.x << "," << p.start.y << "\n";
          }
        }
        if (n == 6 && m == 3 && seed == 1) {
          std::ofstream vps(out_dir + "/fig3_viewpoints.csv");
          vps << "object,x,y\n";
          for (const auto& o : p.objects)
            for (const auto& v : o.viewpoints) vps << o.id << "," << v.pose.x << "," << v.pose.y << "\n";
        }
        // Strategies and DP with a budget that fits about half the objects.
        SolveOptions o;
        o.budget = budget_fraction * all_objects_time;
        o.time_limit_s = 10 * time_limit;
        o.max_states = 1'000'000;
        for (const std::string& name : std::vector<std::string>{"dp", "ascending", "descending", "bisect", "direct"}) {
          const auto t0 = std::chrono::steady_clock::now();
          SolveResult r;
          if (name == "dp") {
            SolveOptions od = o;
            od.max_states = 0;
            r = DpSolver().solve(p, od);
          } else {
            o.strategy = name;
            r = DmdpMilpSolver().solve(p, o);
          }
          const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          strat << n << "," << m << "," << seed << "," << o.budget << "," << (name == "dp" ? "dp" : "dmdp-milp") << ","
                << (name == "dp" ? "" : name) << "," << toString(r.status) << "," << r.reward << "," << r.mission_time
                << "," << r.iterations.size() << "," << secs << "\n"
                << std::flush;
        }
        std::cerr << "done " << n << "x" << m << " seed " << seed << "\n";
      }
  return 0;
}
