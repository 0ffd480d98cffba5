#include "object_search_planner/session/planning_session.h"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "object_search_planner/core/errors.h"
#include "object_search_planner/core/stochastic/team_simulate.h"

namespace osp {
namespace {

// A failed look reported without a view id is matched by its pose: the planner's own plans put
// viewpoints on a grid far coarser than this.
constexpr double kSamePoseM = 0.05;
// What planTeamJob keeps back from the solver for composing and publishing the answer.
constexpr double kComposeReserveS = 0.05;
// Share of the time left that building may use (the solver gets the rest), as the one-robot call.
constexpr double kBuildShare = 0.5;

bool finite(const Pose2D& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.yaw); }

bool failedIn(const std::set<std::string>& ids, const std::vector<std::pair<std::string, Pose2D>>& poses,
              const std::string& object_id, const Viewpoint& v) {
  const std::string id = viewIdOf(object_id, v);
  if (!id.empty() && ids.count(id)) return true;
  return std::any_of(poses.begin(), poses.end(), [&](const auto& f) {
    return f.first == object_id && std::hypot(f.second.x - v.pose.x, f.second.y - v.pose.y) < kSamePoseM;
  });
}

// The k of "robots[k]" in a build error (the robot it names), or npos.
std::size_t robotIndexIn(const std::string& message) {
  const std::string key = "robots[";
  const std::size_t at = message.find(key);
  if (at == std::string::npos) return std::string::npos;
  std::size_t k = 0, i = at + key.size();
  if (i >= message.size() || !std::isdigit(static_cast<unsigned char>(message[i]))) return std::string::npos;
  for (; i < message.size() && std::isdigit(static_cast<unsigned char>(message[i])); ++i)
    k = 10 * k + (message[i] - '0');
  return k;
}

std::string joined(const std::vector<std::string>& ids) {
  std::string s;
  for (const std::string& id : ids) s += (s.empty() ? "" : ", ") + id;
  return s;
}

}  // namespace

std::string viewIdOf(const std::string& object_id, const Viewpoint& v) {
  return v.sample < 0 ? std::string() : object_id + "#" + std::to_string(v.sample);
}

bool PlanningSession::knowsCandidate(const std::string& id) const {
  return std::any_of(candidates_.begin(), candidates_.end(), [&](const Candidate& c) { return c.id == id; });
}

const RobotSession* PlanningSession::robot(const std::string& id) const {
  for (const RobotSession& r : robots_)
    if (r.id == id) return &r;
  return nullptr;
}

void PlanningSession::startTeam(const std::vector<TeamRobotRequest>& robots, const std::set<std::string>& exclude,
                                double now) {
  if (robots.empty()) throw InputError("robots: at least one robot");
  std::set<std::string> ids;
  for (std::size_t k = 0; k < robots.size(); ++k) {
    const TeamRobotRequest& r = robots[k];
    const std::string field = "robots[" + std::to_string(k) + "]";
    if (r.id.empty()) throw InputError(field + ".id: empty");
    if (!ids.insert(r.id).second) throw InputError(field + ".id: '" + r.id + "' appears twice");
    if (!std::isfinite(r.budget) || !(r.budget > 0))
      throw InputError(field + ".time_budget: must be a finite number > 0 (robot '" + r.id + "')");
    if (!finite(r.start)) throw InputError(field + ": its start pose is not finite (robot '" + r.id + "')");
    if (r.home && (!std::isfinite(r.home->x) || !std::isfinite(r.home->y)))
      throw InputError(field + ".home: not finite (robot '" + r.id + "')");
  }
  robots_.clear();
  for (const TeamRobotRequest& r : robots) {
    RobotSession s;
    s.id = r.id;
    s.budget = r.budget;
    s.mission_start = now;
    // Without a home the plan ends where the robot is at the call (as a one-robot call does).
    s.home = r.home ? *r.home : Point2{r.start.x, r.start.y};
    s.pose = r.start;
    s.pose_time = now;
    robots_.push_back(std::move(s));
  }
  exclude_ = exclude;
  lost_since_last_plan_.clear();
  given_back_since_last_plan_.clear();
  plans_ = 0;
}

void PlanningSession::updatePose(const std::string& robot_id, const Pose2D& pose, double now) {
  for (RobotSession& r : robots_)
    if (r.id == robot_id && finite(pose)) r.pose = pose, r.pose_time = now;
}

std::string PlanningSession::onResult(const ObservationEvent& e) {
  if (!knowsCandidate(e.object_id)) return "unknown candidate id '" + e.object_id + "'";
  RobotSession* robot = nullptr;
  for (RobotSession& r : robots_)
    if (!e.robot_id.empty() && r.id == e.robot_id) robot = &r;
  if (!e.robot_id.empty() && teamActive() && !robot) return "robot '" + e.robot_id + "' is not in the team mission";
  // A robot out of the mission may still report its last look: the result counts, no plan changes.
  if (robot && robot->status != RobotStatus::Active) robot = nullptr;

  if (!e.view_id.empty() && e.view_id.rfind(e.object_id + "#", 0) != 0)
    return "viewpoint_id '" + e.view_id + "' is not a view of '" + e.object_id + "'";
  // The view the result is about: the one it names, else the robot's planned view of that object.
  std::string view_id = e.view_id;
  std::optional<Pose2D> where = e.where;
  if (robot)
    for (const PlannedView& v : robot->plan)
      if (v.object_id == e.object_id) {
        if (view_id.empty()) view_id = v.view_id;
        if (!where) where = v.pose;
        break;
      }

  switch (e.kind) {
    case ResultKind::Identified:
    case ResultKind::Rejected:
      finished_.insert(e.object_id);
      if (robot && e.kind == ResultKind::Identified) robot->identified.push_back(e.object_id);
      break;
    case ResultKind::Failed:
    case ResultKind::Unreached:
      if (!view_id.empty())
        failed_views_.insert(view_id);
      else if (where)
        failed_poses_.push_back({e.object_id, *where});
      break;
  }
  if (robot) {
    robot->unreached_in_a_row = e.kind == ResultKind::Unreached ? robot->unreached_in_a_row + 1 : 0;
    auto it = std::find_if(robot->plan.begin(), robot->plan.end(),
                           [&](const PlannedView& v) { return v.object_id == e.object_id; });
    if (it != robot->plan.end()) robot->plan.erase(it);
    if (e.kind != ResultKind::Unreached && e.where) robot->pose = *e.where, robot->pose_time = e.time;
    if (robot->unreached_in_a_row >= options_.max_unreached)
      loseRobot(robot->id, "its goal was unreached " + std::to_string(robot->unreached_in_a_row) + " times in a row");
  }
  // A finished object leaves every plan (it was in one at most; this keeps the plans honest).
  if (finished_.count(e.object_id))
    for (RobotSession& r : robots_)
      r.plan.erase(std::remove_if(r.plan.begin(), r.plan.end(),
                                  [&](const PlannedView& v) { return v.object_id == e.object_id; }),
                   r.plan.end());
  return "";
}

std::vector<std::string> PlanningSession::loseRobot(const std::string& robot_id, const std::string& reason, bool done) {
  std::vector<std::string> given;
  for (RobotSession& r : robots_) {
    if (r.id != robot_id || r.status != RobotStatus::Active) continue;
    r.status = done ? RobotStatus::Done : RobotStatus::Lost;
    r.lost_reason = reason;
    for (const PlannedView& v : r.plan)
      if (!finished_.count(v.object_id)) given.push_back(v.object_id);
    r.plan.clear();
    lost_since_last_plan_.push_back(r.id + (done ? " done (" : " (") + reason + ")");
    given_back_since_last_plan_.insert(given_back_since_last_plan_.end(), given.begin(), given.end());
  }
  return given;
}

std::vector<std::string> PlanningSession::loseSilentRobots(double now) {
  std::vector<std::string> lost;
  if (!(options_.robot_timeout > 0)) return lost;
  for (RobotSession& r : robots_)
    if (r.status == RobotStatus::Active && now - r.pose_time > options_.robot_timeout) lost.push_back(r.id);
  for (const std::string& id : lost) {
    char reason[64];
    std::snprintf(reason, sizeof reason, "no pose for %.1f s", options_.robot_timeout);
    loseRobot(id, reason);
  }
  return lost;
}

bool PlanningSession::viewFailed(const std::string& object_id, const Viewpoint& v) const {
  return failedIn(failed_views_, failed_poses_, object_id, v);
}

void PlanningSession::reset() {
  finished_.clear();
  failed_views_.clear();
  failed_poses_.clear();
  robots_.clear();
  exclude_.clear();
  lost_since_last_plan_.clear();
  given_back_since_last_plan_.clear();
  plans_ = 0;
}

PlanningSession::TeamJob PlanningSession::prepareTeam(double now) {
  loseSilentRobots(now);
  TeamJob job;
  job.now = now;
  std::set<std::string> taken;  // objects a robot is heading to: never given to another
  for (std::size_t k = 0; k < robots_.size(); ++k) {
    const RobotSession& r = robots_[k];
    if (r.status != RobotStatus::Active) continue;
    RobotSpec spec;
    spec.id = r.id;
    spec.start = r.pose;
    double wait = 0.0;
    std::optional<PlannedView> goal;
    if (r.goal()) {
      goal = *r.goal();
      // It leaves its goal when its plan said, or now if it is late (it is looking already).
      wait = std::max(0.0, r.plan_origin + goal->departure - now);
      goal->arrival = std::max(0.0, r.plan_origin + goal->arrival - now);
      goal->departure = wait;
      spec.start = goal->pose;
      taken.insert(goal->object_id);
    }
    spec.budget = std::max(0.0, r.budgetLeft(now) - wait);
    if (r.home) spec.home = Pose2D{r.home->x, r.home->y, 0.0};
    job.robot_index.push_back(k);
    job.specs.push_back(spec);
    job.goals.push_back(goal);
    job.goal_wait.push_back(wait);
  }
  for (const Candidate& c : candidates_)
    if (!finished_.count(c.id) && !exclude_.count(c.id) && !taken.count(c.id)) job.open.push_back(c);
  job.first = plans_ == 0;
  job.lost = lost_since_last_plan_;
  job.given_back = given_back_since_last_plan_;
  job.failed_views = failed_views_;
  job.failed_poses = failed_poses_;
  return job;
}

TeamAnswer PlanningSession::planTeamJob(const TeamJob& job, const ProblemBuilder& builder, const std::string& solver,
                                        TeamSolveOptions options, Deadline deadline) {
  TeamAnswer a;
  a.origin = job.now;
  a.solver = solver;
  a.lost_robots = job.lost;
  a.given_back = job.given_back;
  std::string notes;
  if (!job.lost.empty()) notes += " [out of the mission: " + joined(job.lost) + "]";
  if (!job.given_back.empty()) notes += " [given back to the team: " + joined(job.given_back) + "]";
  if (job.specs.empty()) {
    a.message = "no robot left in the team mission" + notes;
    return a;
  }
  const std::size_t m = job.specs.size();
  // The robots planned: a robot whose pose the map refuses (off the map, in an obstacle: a
  // localisation jump) is left out of this replan, named, instead of stalling the whole team.
  std::vector<std::size_t> kept(m);
  for (std::size_t j = 0; j < m; ++j) kept[j] = j;
  TeamProblem problem;
  const Deadline build = deadline.within(kBuildShare * deadline.secondsLeft());
  for (;;) {  // with no open candidate too: the legs home are what an empty plan's mission time says
    std::vector<RobotSpec> specs;
    for (std::size_t j : kept) {
      specs.push_back(job.specs[j]);
      specs.back().speed = builder.options().speed;
      specs.back().angular_speed = builder.options().angular_speed;
    }
    try {
      a.report = ProblemBuildReport{};
      problem = builder.buildTeam(specs, job.open, {}, a.report, nullptr, build.end());
      break;
    } catch (const InputError& e) {
      const std::size_t q = robotIndexIn(e.what());
      if (job.first || q >= kept.size() || kept.size() == 1) {
        a.message = std::string("cannot build the team problem: ") + e.what() + notes;
        return a;
      }
      std::string why = e.what();
      why = why.substr(why.find(':') + 1);
      notes += " [" + job.specs[kept[q]].id + " not planned this time:" + why + "]";
      kept.erase(kept.begin() + static_cast<std::ptrdiff_t>(q));
    } catch (const std::exception& e) {
      a.message = std::string("cannot build the team problem: ") + e.what() + notes;
      return a;
    }
  }
  for (const auto& [id, why] : a.report.skipped) notes += " [skipped " + id + ": " + why + "]";
  for (const std::string& w : a.report.warnings) notes += " [" + w + "]";
  {
    // Failed views are used up.
    std::vector<char> used(problem.numNodes(), 0), done(problem.numObjects(), 0);
    bool any_used = false;
    for (std::size_t i = 0; i < problem.numObjects(); ++i)
      for (std::size_t v = 0; v < problem.objects[i].viewpoints.size(); ++v)
        if (failedIn(job.failed_views, job.failed_poses, problem.objects[i].id, problem.objects[i].viewpoints[v]))
          used[problem.node(static_cast<int>(i), static_cast<int>(v))] = 1, any_used = true;
    if (any_used) problem = restartedTeam(problem, std::vector<RobotState>(kept.size()), done, used).problem;
  }
  std::vector<Plan> tours(kept.size());
  if (problem.numObjects() > 0) {
    options.base.time_limit_s = std::max(0.01, deadline.secondsLeft() - kComposeReserveS);
    if (!options.base.cancel) options.base.cancel = deadline.cancelFlag();
    try {
      a.result = makeTeamSolver(solver)->solve(problem, options);
    } catch (const std::exception& e) {
      a.message = std::string("team solver '") + solver + "': " + e.what() + notes;
      return a;
    }
    a.status = toString(a.result.status);
    if (a.result.plan.tours.size() == kept.size()) tours = a.result.plan.tours;
    if (!a.result.message.empty()) notes += " [" + a.result.message + "]";
  } else {
    a.status = toString(SolveStatus::Optimal);  // nothing to plan but the goals kept
  }
  a.success = a.status != toString(SolveStatus::Infeasible);
  const TeamPlanEvaluation eval =
      problem.numObjects() > 0 ? evaluateTeamPlan(problem, TeamPlan{tours}) : TeamPlanEvaluation{};
  for (std::size_t j = 0; j < m; ++j) {
    RobotPlanOut out;
    out.robot_id = job.specs[j].id;
    out.budget_left = job.specs[j].budget + job.goal_wait[j];
    const auto at = std::find(kept.begin(), kept.end(), j);
    if (at == kept.end()) {  // not planned this time: no plan until its pose is on the map again
      a.plans.push_back(std::move(out));
      continue;
    }
    const std::size_t q = static_cast<std::size_t>(at - kept.begin());
    const double wait = job.goal_wait[j];
    if (job.goals[j]) {
      out.views.push_back(*job.goals[j]);
      out.kept_goal = true;
      out.expected_reward += job.goals[j]->reward * job.goals[j]->p_success;
    }
    // An empty tour's mission time is 0 by the model (doc/DESIGN.md section 3: the robot stays);
    // mid-mission it drives home from where it is, and that is what its executor must budget.
    if (problem.numObjects() > 0 && q < eval.robots.size() && eval.robots[q].valid && !tours[q].steps.empty()) {
      const PlanEvaluation& pe = eval.robots[q];
      for (std::size_t s = 0; s < tours[q].steps.size(); ++s) {
        const PlanStep& st = tours[q].steps[s];
        const SearchObject& o = problem.objects[st.object];
        const Viewpoint& v = o.viewpoints[st.viewpoint];
        PlannedView pv;
        pv.object_id = o.id;
        pv.view_id = viewIdOf(o.id, v);
        pv.pose = v.pose;
        pv.observe_time = v.observe_time;
        pv.p_success = v.p_success;
        pv.reward = o.reward;
        pv.arrival = wait + pe.arrival[s];
        pv.departure = wait + pe.departure[s];
        out.views.push_back(pv);
        out.expected_reward += o.reward * v.p_success;
      }
      out.mission_time = wait + pe.mission_time;
    } else {
      // No tour: from the kept goal (or from where it is) straight home.
      out.mission_time = wait + problem.travel(static_cast<int>(q), 0, 0);
    }
    a.expected_reward += out.expected_reward;
    a.objects += out.views.size();
    a.makespan = std::max(a.makespan, out.mission_time);
    a.plans.push_back(std::move(out));
  }
  char head[160];
  std::snprintf(head, sizeof head, "%s: %zu robot(s), %zu object(s), expected reward %.3f, makespan %.1f s",
                a.status.c_str(), m, a.objects, a.expected_reward, a.makespan);
  a.message = (a.success ? std::string(head) : "no team plan (" + std::string(head) + ")") + notes;
  return a;
}

void PlanningSession::commitTeam(const TeamJob& job, TeamAnswer& a) {
  std::vector<RobotPlanOut> all;
  for (std::size_t j = 0; j < job.robot_index.size() && j < a.plans.size(); ++j) {
    RobotSession& r = robots_[job.robot_index[j]];
    RobotPlanOut& out = a.plans[j];
    if (r.status != RobotStatus::Active) {
      out.views.clear();  // lost during the solve: the next replan gives its objects away
    } else {
      // Results that came in during the solve: the goal it reported is done, finished objects and
      // failed views leave the plan (the replan those results asked for comes next).
      const std::string goal_view = out.kept_goal ? out.views.front().view_id : std::string();
      out.views.erase(std::remove_if(out.views.begin(), out.views.end(),
                                     [&](const PlannedView& v) {
                                       return finished_.count(v.object_id) > 0 || failed_views_.count(v.view_id) > 0;
                                     }),
                      out.views.end());
      out.kept_goal = out.kept_goal && !out.views.empty() && out.views.front().view_id == goal_view;
      out.expected_reward = 0.0;
      for (const PlannedView& v : out.views) out.expected_reward += v.reward * v.p_success;
      r.plan = out.views;
      r.plan_origin = job.now;
    }
  }
  // Every robot of the mission appears, lost ones with empty plans, in call order.
  for (const RobotSession& r : robots_) {
    auto it = std::find_if(a.plans.begin(), a.plans.end(), [&](const RobotPlanOut& p) { return p.robot_id == r.id; });
    if (it != a.plans.end()) {
      all.push_back(*it);
    } else {
      RobotPlanOut lost;
      lost.robot_id = r.id;
      all.push_back(lost);
    }
  }
  a.plans = std::move(all);
  a.objects = 0;
  a.expected_reward = 0.0;
  for (const RobotPlanOut& p : a.plans) a.objects += p.views.size(), a.expected_reward += p.expected_reward;
  a.lost_robots.clear();
  for (const RobotSession& r : robots_)
    if (r.status == RobotStatus::Lost) a.lost_robots.push_back(r.id);
  // What this answer reported is no longer news.
  auto drop = [](std::vector<std::string>& v, const std::vector<std::string>& said) {
    for (const std::string& s : said) {
      auto it = std::find(v.begin(), v.end(), s);
      if (it != v.end()) v.erase(it);
    }
  };
  drop(lost_since_last_plan_, job.lost);
  drop(given_back_since_last_plan_, job.given_back);
  a.replans = plans_++;
}

TeamAnswer PlanningSession::planTeam(const ProblemBuilder& builder, const std::string& solver, TeamSolveOptions options,
                                     Deadline deadline, double now) {
  const TeamJob job = prepareTeam(now);
  TeamAnswer a = planTeamJob(job, builder, solver, options, deadline);
  commitTeam(job, a);
  return a;
}

}  // namespace osp
