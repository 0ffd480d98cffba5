#include "object_search_planner/core/team.h"

#include <cmath>
#include <map>
#include <set>

#include "object_search_planner/core/errors.h"

namespace osp {

namespace {

double euclid(const Pose2D& a, const Pose2D& b) { return std::hypot(a.x - b.x, a.y - b.y); }

const Pose2D& homeOf(const RobotSpec& r) { return r.home ? *r.home : r.start; }

}  // namespace

void TeamProblem::finalize() {
  indexNodes(objects, node_object_, first_node_);
  if (!profiles.empty()) return;
  // Euclidean times: one profile per motion_profile name, at that profile's first robot's speed.
  const std::size_t nv = numViewpoints();
  std::map<std::string, int> profile_of;
  robot_travel.assign(robots.size(), {});
  for (std::size_t k = 0; k < robots.size(); ++k) {
    const RobotSpec& r = robots[k];
    if (!(r.speed > 0.0) || !std::isfinite(r.speed))
      throw InputError("robots[" + std::to_string(k) + "].speed: must be a finite number > 0");
    auto it = profile_of.find(r.motion_profile);
    if (it == profile_of.end()) {
      it = profile_of.emplace(r.motion_profile, static_cast<int>(profiles.size())).first;
      TravelProfile p;
      p.name = r.motion_profile.empty() ? "default" : r.motion_profile;
      p.between.assign(nv * nv, 0.0);
      for (std::size_t a = 0; a < nv; ++a)
        for (std::size_t b = 0; b < nv; ++b)
          p.between[a * nv + b] =
              euclid(viewpointAt(static_cast<int>(a + 1)).pose, viewpointAt(static_cast<int>(b + 1)).pose) / r.speed;
      profiles.push_back(std::move(p));
    }
    RobotTravel& rt = robot_travel[k];
    rt.profile = it->second;
    rt.from_start.resize(nv);
    rt.to_home.resize(nv);
    for (std::size_t v = 0; v < nv; ++v) {
      const Pose2D& pose = viewpointAt(static_cast<int>(v + 1)).pose;
      rt.from_start[v] = euclid(r.start, pose) / r.speed;
      rt.to_home[v] = euclid(pose, homeOf(r)) / r.speed;
    }
    rt.start_to_home = euclid(r.start, homeOf(r)) / r.speed;
  }
}

SearchProblem TeamProblem::robotProblem(int robot) const {
  SearchProblem p;
  p.name = name;
  p.start = robots[robot].start;
  p.budget = robots[robot].budget;
  p.objects = objects;
  const std::size_t n = numNodes();
  std::vector<double>& m = p.travelMatrix();
  m.resize(n * n);
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b) m[a * n + b] = travel(robot, static_cast<int>(a), static_cast<int>(b));
  p.finalize();
  return p;
}

double TeamProblem::maxReward() const { return maxRewardOf(objects); }

TeamProblem teamOfOne(const SearchProblem& problem, double budget, const std::string& id) {
  TeamProblem t;
  t.name = problem.name;
  t.objects = problem.objects;
  RobotSpec r;
  r.id = id;
  r.budget = budget;
  r.start = problem.start;
  t.robots.push_back(r);
  const std::size_t n = problem.numNodes();
  const std::size_t nv = n - 1;
  TravelProfile prof;
  prof.name = "default";
  prof.between.resize(nv * nv);
  for (std::size_t a = 1; a < n; ++a)
    for (std::size_t b = 1; b < n; ++b)
      prof.between[(a - 1) * nv + (b - 1)] = problem.travel(static_cast<int>(a), static_cast<int>(b));
  t.profiles.push_back(std::move(prof));
  RobotTravel rt;
  rt.from_start.resize(nv);
  rt.to_home.resize(nv);
  for (std::size_t v = 1; v < n; ++v) {
    rt.from_start[v - 1] = problem.travel(0, static_cast<int>(v));
    rt.to_home[v - 1] = problem.travel(static_cast<int>(v), 0);
  }
  rt.start_to_home = problem.travel(0, 0);
  t.robot_travel.push_back(std::move(rt));
  t.finalize();
  return t;
}

TeamProblem identicalRobots(const SearchProblem& problem, int m, double budget) {
  if (m < 1) throw InputError("robots: must be at least 1, got " + std::to_string(m));
  TeamProblem t = teamOfOne(problem, budget);
  for (int k = 1; k < m; ++k) {
    RobotSpec r = t.robots[0];
    r.id = "robot_" + std::to_string(k);
    t.robots.push_back(r);
    t.robot_travel.push_back(t.robot_travel[0]);
  }
  return t;
}

void validateTeamProblem(const TeamProblem& p) {
  validateObjects(p.objects);
  if (p.robots.empty()) throw InputError("robots: at least one robot is needed");
  std::set<std::string> ids;
  for (std::size_t k = 0; k < p.robots.size(); ++k) {
    const RobotSpec& r = p.robots[k];
    const std::string where = "robots[" + std::to_string(k) + "]";
    if (r.id.empty()) throw InputError(where + ".id: must be a non-empty string");
    if (!ids.insert(r.id).second) throw InputError(where + ".id: duplicate robot id '" + r.id + "'");
    if (!std::isfinite(r.budget) || r.budget < 0) throw InputError(where + ".budget: must be a finite number >= 0");
    if (!std::isfinite(r.speed) || !(r.speed > 0)) throw InputError(where + ".speed: must be a finite number > 0");
    if (!std::isfinite(r.angular_speed) || r.angular_speed < 0)
      throw InputError(where + ".angular_speed: must be a finite number >= 0");
    for (const Pose2D* pose : {&r.start, r.home ? &*r.home : &r.start})
      if (!std::isfinite(pose->x) || !std::isfinite(pose->y) || !std::isfinite(pose->yaw))
        throw InputError(where + (pose == &r.start ? ".start" : ".home") + ": must be finite numbers");
  }
  // Objects, viewpoints and the first robot's matrix through the one-robot rules.
  if (p.robot_travel.size() != p.robots.size())
    throw InputError("robots: " + std::to_string(p.robots.size()) + " robots but travel times for " +
                     std::to_string(p.robot_travel.size()));
  const std::size_t nv = p.numViewpoints();
  for (std::size_t k = 0; k < p.robot_travel.size(); ++k) {
    const RobotTravel& rt = p.robot_travel[k];
    const std::string where = "robots[" + std::to_string(k) + "]";
    if (rt.profile < 0 || rt.profile >= static_cast<int>(p.profiles.size()))
      throw InputError(where + ": no travel profile " + std::to_string(rt.profile));
    if (rt.from_start.size() != nv || rt.to_home.size() != nv)
      throw InputError(where + ": start and home travel times must have one entry per viewpoint (" +
                       std::to_string(nv) + ")");
    auto check = [&](double t, const std::string& what) {
      if (!std::isfinite(t) || t < 0) throw InputError(where + "." + what + ": must be a finite number >= 0");
    };
    check(rt.start_to_home, "start_to_home");
    for (std::size_t v = 0; v < nv; ++v) {
      check(rt.from_start[v], "from_start[" + std::to_string(v) + "]");
      check(rt.to_home[v], "to_home[" + std::to_string(v) + "]");
    }
  }
  for (std::size_t q = 0; q < p.profiles.size(); ++q) {
    const TravelProfile& prof = p.profiles[q];
    if (prof.between.size() != nv * nv)
      throw InputError("profiles[" + std::to_string(q) + "]: expected a " + std::to_string(nv) + "x" +
                       std::to_string(nv) + " viewpoint matrix");
    for (std::size_t i = 0; i < prof.between.size(); ++i)
      if (!std::isfinite(prof.between[i]) || prof.between[i] < 0)
        throw InputError("profiles[" + std::to_string(q) + "][" + std::to_string(i / nv) + "][" +
                         std::to_string(i % nv) + "]: must be a finite number >= 0");
  }
}

TeamPlanEvaluation evaluateTeamPlan(const TeamProblem& p, const TeamPlan& plan) {
  TeamPlanEvaluation ev;
  if (plan.tours.size() != p.numRobots()) {
    ev.valid = false;
    ev.error =
        "plan has " + std::to_string(plan.tours.size()) + " tours for " + std::to_string(p.numRobots()) + " robots";
    return ev;
  }
  std::vector<int> taken_by(p.numObjects(), -1);
  for (std::size_t k = 0; k < plan.tours.size(); ++k) {
    const Plan& tour = plan.tours[k];
    PlanEvaluation re;
    int here = 0;
    double t = 0.0;
    for (std::size_t s = 0; s < tour.steps.size(); ++s) {
      const PlanStep& st = tour.steps[s];
      const std::string where = "robot '" + p.robots[k].id + "' step " + std::to_string(s);
      if (st.object < 0 || st.object >= static_cast<int>(p.numObjects()) || st.viewpoint < 0 ||
          st.viewpoint >= static_cast<int>(p.objects[st.object].viewpoints.size())) {
        ev.valid = false;
        ev.error = where + ": no such object/viewpoint";
        return ev;
      }
      if (taken_by[st.object] >= 0) {
        ev.valid = false;
        ev.error = where + ": object '" + p.objects[st.object].id + "' already visited by robot '" +
                   p.robots[taken_by[st.object]].id + "'";
        return ev;
      }
      taken_by[st.object] = static_cast<int>(k);
      const int node = p.node(st.object, st.viewpoint);
      t += p.travel(static_cast<int>(k), here, node);
      re.arrival.push_back(t);
      t += p.observeTime(node);
      re.departure.push_back(t);
      re.reward += p.nodeReward(node);
      here = node;
    }
    t += p.travel(static_cast<int>(k), here, 0);
    re.mission_time = tour.steps.empty() ? 0.0 : t;
    ev.reward += re.reward;
    ev.mission_time += re.mission_time;
    ev.makespan = std::max(ev.makespan, re.mission_time);
    ev.within_budget.push_back(fitsBudget(re.mission_time, p.robots[k].budget));
    ev.robots.push_back(std::move(re));
  }
  return ev;
}

}  // namespace osp
