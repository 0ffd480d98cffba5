// dynamic_reconfigure and /diagnostics of the planner node (issue 26 part 6): the descriptions
// list every row of the parameter table, a set request changes what the next call uses (and
// rosparam agrees), a bad value is refused whole, and /diagnostics reports the map, the last
// solve and faults.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <dynamic_reconfigure/ConfigDescription.h>
#include <dynamic_reconfigure/Reconfigure.h>
#include <gtest/gtest.h>
#include <object_search_planner/PlanSearch.h>
#include <ros/ros.h>

#include <map>
#include <string>

#include "object_search_planner/io/parameter_table.h"
#include "ros_test_support.h"

namespace {

using object_search_planner::PlanSearch;
using osp_test::Shared;
using osp_test::waitFor;

const std::string kPlanner = "/object_search_planner";

dynamic_reconfigure::Config doubleConfig(const std::string& name, double value) {
  dynamic_reconfigure::Config c;
  dynamic_reconfigure::DoubleParameter p;
  p.name = name;
  p.value = value;
  c.doubles.push_back(p);
  return c;
}

double doubleIn(const dynamic_reconfigure::Config& c, const std::string& name) {
  for (const auto& p : c.doubles)
    if (p.name == name) return p.value;
  ADD_FAILURE() << name << " not in the config";
  return -1;
}

dynamic_reconfigure::Config set(const dynamic_reconfigure::Config& c) {
  dynamic_reconfigure::Reconfigure srv;
  srv.request.config = c;
  EXPECT_TRUE(ros::service::waitForService(kPlanner + "/set_parameters", ros::Duration(60)));
  EXPECT_TRUE(ros::service::call(kPlanner + "/set_parameters", srv));
  return srv.response.config;
}

// The latest status of `name` on /diagnostics (key -> value, plus "level" and "message").
std::map<std::string, std::string> statusOf(const diagnostic_msgs::DiagnosticArray& a, const std::string& name) {
  std::map<std::string, std::string> kv;
  for (const auto& s : a.status)
    if (s.name.find(name) != std::string::npos) {
      for (const auto& v : s.values) kv[v.key] = v.value;
      kv["level"] = std::to_string(static_cast<int>(s.level));
      kv["message"] = s.message;
    }
  return kv;
}

TEST(PlannerReconfigure, DescribesEveryParameterOfTheTable) {
  ros::NodeHandle nh;
  Shared<std::optional<dynamic_reconfigure::ConfigDescription>> got;
  ros::Subscriber sub = nh.subscribe<dynamic_reconfigure::ConfigDescription>(
      kPlanner + "/parameter_descriptions", 1,
      [&](const dynamic_reconfigure::ConfigDescription::ConstPtr& m) { got.set(*m); });
  ASSERT_TRUE(waitFor([&] { return got.get().has_value(); }, 60));
  const dynamic_reconfigure::ConfigDescription d = *got.get();
  ASSERT_EQ(d.groups.size(), 1u);
  std::map<std::string, std::string> types;
  for (const auto& p : d.groups[0].parameters) types[p.name] = p.type;
  for (const osp::ParamSpec& spec : osp::plannerParamTable()) {
    ASSERT_TRUE(types.count(spec.name)) << spec.name;
    const char* expected = spec.type == osp::ParamType::Bool     ? "bool"
                           : spec.type == osp::ParamType::Int    ? "int"
                           : spec.type == osp::ParamType::Double ? "double"
                                                                 : "str";
    EXPECT_EQ(types[spec.name], expected) << spec.name;
  }
  EXPECT_EQ(types.size(), osp::plannerParamTable().size());
}

TEST(PlannerReconfigure, ASetRequestChangesTheNextCallAndABadOneChangesNothing) {
  const dynamic_reconfigure::Config applied = set(doubleConfig("planning_timeout", 7.5));
  EXPECT_DOUBLE_EQ(doubleIn(applied, "planning_timeout"), 7.5);
  double on_server = 0;
  ASSERT_TRUE(ros::param::get(kPlanner + "/planning_timeout", on_server));
  EXPECT_DOUBLE_EQ(on_server, 7.5);
  // Out of range (must be > 0): refused whole, the old value stays.
  dynamic_reconfigure::Config bad = doubleConfig("planning_timeout", -1.0);
  bad.doubles.push_back(doubleConfig("speed", 0.25).doubles[0]);
  const dynamic_reconfigure::Config after = set(bad);
  EXPECT_DOUBLE_EQ(doubleIn(after, "planning_timeout"), 7.5);
  EXPECT_DOUBLE_EQ(doubleIn(after, "speed"), 0.5);
  // A changed problem-building parameter reaches the next plan: a slower robot needs longer.
  PlanSearch srv;
  srv.request.time_budget = 300;
  ASSERT_TRUE(ros::service::waitForService(kPlanner + "/plan_search", ros::Duration(60)));
  ASSERT_TRUE(waitFor([&] { return ros::service::call(kPlanner + "/plan_search", srv) && srv.response.success; }, 60))
      << srv.response.message;
  const double fast = srv.response.plan.mission_time;
  const std::size_t fast_objects = srv.response.plan.viewpoints.size();
  set(doubleConfig("speed", 0.25));
  ASSERT_TRUE(ros::service::call(kPlanner + "/plan_search", srv));
  ASSERT_TRUE(srv.response.success) << srv.response.message;
  EXPECT_TRUE(srv.response.plan.viewpoints.size() < fast_objects || srv.response.plan.mission_time > fast)
      << "speed 0.25: " << srv.response.plan.mission_time << " s for " << srv.response.plan.viewpoints.size()
      << " objects; speed 0.5: " << fast << " s for " << fast_objects;
  set(doubleConfig("speed", 0.5));
}

TEST(PlannerReconfigure, DiagnosticsReportTheMapTheLastSolveAndAMissingMap) {
  ros::NodeHandle nh;
  Shared<diagnostic_msgs::DiagnosticArray> latest;
  ros::Subscriber sub = nh.subscribe<diagnostic_msgs::DiagnosticArray>(
      "/diagnostics", 20, [&](const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
        latest.update([&](diagnostic_msgs::DiagnosticArray& a) {
          for (const auto& s : m->status) {  // keep the newest status per name
            bool replaced = false;
            for (auto& old : a.status)
              if (old.name == s.name) old = s, replaced = true;
            if (!replaced) a.status.push_back(s);
          }
        });
      });
  PlanSearch srv;
  srv.request.time_budget = 120;
  ASSERT_TRUE(ros::service::waitForService(kPlanner + "/plan_search", ros::Duration(60)));
  ASSERT_TRUE(waitFor([&] { return ros::service::call(kPlanner + "/plan_search", srv) && srv.response.success; }, 60));
  ASSERT_TRUE(waitFor(
      [&] {
        const auto kv = statusOf(latest.get(), "object_search_planner: planner");
        return kv.count("last solve: status") && kv.at("last solve: status") == srv.response.plan.status;
      },
      30));
  const auto ok = statusOf(latest.get(), "object_search_planner: planner");
  EXPECT_EQ(ok.at("level"), "0") << ok.at("message");
  EXPECT_NE(ok.at("map"), "none yet");
  EXPECT_GT(std::stod(ok.at("peak memory [MB]")), 0.0);
  EXPECT_NE(ok.at("candidates"), "0");
  ASSERT_TRUE(waitFor([&] { return statusOf(latest.get(), "planner_nomap: planner").count("map"); }, 30));
  const auto nomap = statusOf(latest.get(), "planner_nomap: planner");
  EXPECT_EQ(nomap.at("map"), "none yet");
  EXPECT_EQ(nomap.at("level"), "2");  // ERROR
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_planner_reconfigure");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  return RUN_ALL_TESTS();
}
