// Runs the object_search_solve binary: valid problems give exit 0 and plan JSON; bad input gives
// exit 2 and one line on stderr, never a crash.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "test_support.h"

namespace fs = std::filesystem;

namespace {

struct CliRun {
  int exit_code;
  std::string out;
  std::string err;
};

CliRun runCli(const std::string& args) {
  const fs::path dir = fs::temp_directory_path() / ("osp_cli_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string out = (dir / "out.txt").string(), err = (dir / "err.txt").string();
  const std::string cmd = std::string(OSP_SOLVE_CLI) + " " + args + " >" + out + " 2>" + err;
  const int status = std::system(cmd.c_str());
  auto slurp = [](const std::string& f) {
    std::ifstream in(f);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), slurp(out), slurp(err)};
}

std::string writeTemp(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / ("osp_cli_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path f = dir / name;
  std::ofstream(f) << text;
  return f.string();
}

void expectBadInput(const std::string& args, const std::string& needle) {
  const CliRun r = runCli(args);
  EXPECT_EQ(r.exit_code, 2) << args << "\nstderr: " << r.err;
  EXPECT_NE(r.err.find(needle), std::string::npos) << args << "\nstderr: " << r.err;
  EXPECT_EQ(r.err.rfind("object_search_solve: ", 0), 0u) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line on stderr: " << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

const std::string kExample = std::string(OSP_CONFIG_DIR) + "/examples/kitchen.yaml";

}  // namespace

TEST(Cli, SolvesTheExampleAndPrintsJson) {
  const CliRun r = runCli(kExample + " --solver dp");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "optimal");
  EXPECT_EQ(j["name"], "kitchen");
  EXPECT_LE(j["mission_time"].get<double>(), j["budget"].get<double>());
  EXPECT_GT(j["objects"].get<int>(), 0);
}

TEST(Cli, BudgetAndMinRewardFlags) {
  const CliRun none = runCli(kExample + " --budget 0");
  ASSERT_EQ(none.exit_code, 0) << none.err;
  EXPECT_EQ(nlohmann::json::parse(none.out)["objects"], 0);
  const CliRun q = runCli(kExample + " --min-reward 2 --budget 1000");
  ASSERT_EQ(q.exit_code, 0) << q.err;
  const auto j = nlohmann::json::parse(q.out);
  EXPECT_EQ(j["status"], "optimal");
  EXPECT_GE(j["reward"].get<double>(), 2.0 - 1e-9);
  const CliRun inf = runCli(kExample + " --min-reward 1000");
  ASSERT_EQ(inf.exit_code, 0) << inf.err;
  EXPECT_EQ(nlohmann::json::parse(inf.out)["status"], "infeasible");
  EXPECT_TRUE(nlohmann::json::parse(inf.out)["plan"].empty());
}

TEST(Cli, TableAndOutFile) {
  const std::string out = writeTemp("plan.json", "");
  const CliRun r = runCli(kExample + " --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(out);
  EXPECT_EQ(nlohmann::json::parse(in)["name"], "kitchen");
  const CliRun t = runCli(kExample + " --format table");
  ASSERT_EQ(t.exit_code, 0);
  EXPECT_NE(t.out.find("red_mug"), std::string::npos);
}

TEST(Cli, BadInputsExitTwoWithOneLine) {
  expectBadInput("/nonexistent/p.yaml", "cannot open");
  expectBadInput(writeTemp("p.txt", "x"), "unknown problem format");
  expectBadInput(writeTemp("broken.yaml", "start: {x: 0, y: [\n"), "malformed YAML");
  expectBadInput(writeTemp("nobudget.yaml", "start: {x: 0, y: 0}\nspeed: 1\nobjects: []\n"), "budget: missing");
  expectBadInput(kExample + " --budget -3", "--budget: must be >= 0");
  expectBadInput(kExample + " --budget nan", "--budget: expected a finite number");
  expectBadInput(kExample + " --budget inf", "--budget");
  expectBadInput(kExample + " --budget 1e", "--budget");
  expectBadInput(kExample + " --min-reward -1", "--min-reward");
  expectBadInput(kExample + " --time-limit 0", "--time-limit");
  expectBadInput(kExample + " --solver magic", "unknown solver 'magic'");
  expectBadInput(kExample + " --format xml", "--format");
  expectBadInput(writeTemp("p.yaml", "start: {x: 0, y: 0}\nspeed: 1\nobjects:\n  - {id: a, viewpoints: [{x: 1, y: 1, p_success: 2}]}\n"),
                 "p_success");
  expectBadInput(writeTemp("m.yaml", "start: {x: 0, y: 0}\nobjects:\n  - {id: a, viewpoints: [{x: 1, y: 1}]}\ntravel_time: [[0]]\n"),
                 "travel_time");
  expectBadInput(writeTemp("d.yaml", "start: {x: 0, y: 0}\nspeed: 1\nobjects:\n  - {id: a, viewpoints: []}\n  - {id: a, viewpoints: []}\n"),
                 "duplicate object id");
  expectBadInput(writeTemp("n.sop", "NAME: x\nDIMENSION: 1\n"), "EDGE_WEIGHT_TYPE");
  expectBadInput(std::string(OSP_CONFIG_DIR) + "/examples/kitchen.yaml --max-states 3 --solver dp", "max_states");
}

// A tool run that must exit 2 with a one-line error containing `needle`.
void expectBadInput(const std::string& tool, const std::string& args, const std::string& needle) {
  const std::string err = writeTemp("cli_err.txt", "");
  const int status = std::system((tool + " " + args + " >/dev/null 2>" + err).c_str());
  std::ifstream in(err);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(WEXITSTATUS(status), 2) << tool << " " << args << ": " << text;
  EXPECT_NE(text.find(needle), std::string::npos) << text;
}

TEST(MakeProblemCli, BuildsAProblemTheSolverTakesAndRejectsBadInput) {
  const std::string map = std::string(OSP_TEST_DATA_DIR) + "/maps/turtlebot3_office_real/map_office_raw.yaml";
  const std::string cands = std::string(OSP_CONFIG_DIR) + "/candidates/office.yaml";
  const std::string out = writeTemp("office_problem.yaml", "");
  const std::string cmd = std::string(OSP_MAKE_PROBLEM_CLI) + " --map " + map + " --candidates " + cands + " --params " +
                          OSP_CONFIG_DIR + "/planner.yaml --out " + out + " 2>/dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const CliRun r = runCli(out + " --budget 120");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["status"], "optimal");
  auto bad = [](const std::string& args, const std::string& needle) { expectBadInput(OSP_MAKE_PROBLEM_CLI, args, needle); };
  bad("--map /nonexistent.yaml --candidates " + cands, "cannot open");
  bad("--map " + map + " --candidates " + writeTemp("c1.yaml", "start: {x: 100, y: 0}\ncandidates: []\n"), "start");
  bad("--map " + map + " --candidates " + writeTemp("c2.yaml", "frame_id: odom\ncandidates: []\n"), "frame_id");
  bad("--map " + map + " --candidates " + writeTemp("c3.yaml", "candidates: [{id: a, x: 1}]\n"), "x and y are required");
  bad("--map " + map + " --candidates " + cands + " --params " + writeTemp("p.yaml", "speed: 0\n"), "speed");
}

TEST(SimViewCli, RendersAWorldAndRejectsBadInput) {
  const std::string world = std::string(OSP_CONFIG_DIR) + "/worlds/office.yaml", pkg = std::string(OSP_CONFIG_DIR) + "/..";
  const std::string out = (fs::temp_directory_path() / "osp_view.png").string();
  fs::remove(out);
  const std::string cmd = std::string(OSP_SIM_VIEW_CLI) + " --world " + world + " --package-dir " + pkg +
                          " --facing cup_desk --width 64 --height 48 --out " + out + " >/dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_GT(fs::file_size(out), 0u);
  const std::string base = "--world " + world + " --package-dir " + pkg;
  expectBadInput(OSP_SIM_VIEW_CLI, base + " --facing no_such_object", "--facing");
  expectBadInput(OSP_SIM_VIEW_CLI, base + " --width 0", "width");
  expectBadInput(OSP_SIM_VIEW_CLI, "--world /nonexistent.yaml", "nonexistent");
  expectBadInput(OSP_SIM_VIEW_CLI, base + " --out /nonexistent_dir/v.png", "--out");
}
