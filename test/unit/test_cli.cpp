// Runs the object_search_solve binary: valid problems give exit 0 and plan JSON; bad input gives
// exit 2 and one line on stderr, never a crash.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>
#include <nlohmann/json.hpp>

#include "test_support.h"

namespace fs = std::filesystem;

namespace {

struct CliRun {
  int exit_code;
  std::string out;
  std::string err;
};

const osp::test::TempDir& cliDir() {
  static const osp::test::TempDir dir("cli");
  return dir;
}

CliRun runCli(const std::string& args) {
  const std::string out = cliDir().file("out.txt"), err = cliDir().file("err.txt");
  const std::string cmd = std::string(OSP_SOLVE_CLI) + " " + args + " >" + out + " 2>" + err;
  const int status = std::system(cmd.c_str());
  auto slurp = [](const std::string& f) {
    std::ifstream in(f);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), slurp(out), slurp(err)};
}

std::string writeTemp(const std::string& name, const std::string& text) { return cliDir().write(name, text); }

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
  expectBadInput(writeTemp("p.csv", "x"), "unknown problem format");
  expectBadInput(writeTemp("p.txt", "x"), "p.txt:1: n: ");  // .txt is a TOP file (a team)
  expectBadInput(writeTemp("broken.yaml", "start: {x: 0, y: [\n"), "malformed YAML");
  expectBadInput(writeTemp("nobudget.yaml", "start: {x: 0, y: 0}\nspeed: 1\nobjects: []\n"), "budget: missing");
  expectBadInput(kExample + " --budget -3", "--budget: must be >= 0");
  expectBadInput(kExample + " --budget nan", "--budget: expected a finite number");
  expectBadInput(kExample + " --budget inf", "--budget");
  expectBadInput(kExample + " --budget 1e", "--budget");
  expectBadInput(kExample + " --min-reward -1", "--min-reward");
  expectBadInput(kExample + " --time-limit 0", "--time-limit");
  expectBadInput(kExample + " --time-limit 1e10",
                 "time_limit: must be at most 1e6 s");  // overflowed the clock (issue 25)
  expectBadInput(kExample + " --solver magic", "unknown solver 'magic'");
  expectBadInput(kExample + " --format xml", "--format");
  expectBadInput(
      writeTemp("p.yaml",
                "start: {x: 0, y: 0}\nspeed: 1\nobjects:\n  - {id: a, viewpoints: [{x: 1, y: 1, p_success: 2}]}\n"),
      "p_success");
  expectBadInput(
      writeTemp("m.yaml",
                "start: {x: 0, y: 0}\nobjects:\n  - {id: a, viewpoints: [{x: 1, y: 1}]}\ntravel_time: [[0]]\n"),
      "travel_time");
  expectBadInput(
      writeTemp("d.yaml",
                "start: {x: 0, y: 0}\nspeed: 1\nobjects:\n  - {id: a, viewpoints: []}\n  - {id: a, viewpoints: []}\n"),
      "duplicate object id");
  expectBadInput(writeTemp("n.sop", "NAME: x\nDIMENSION: 1\n"), "EDGE_WEIGHT_TYPE");
  expectBadInput(std::string(OSP_CONFIG_DIR) + "/examples/kitchen.yaml --max-states 3 --solver dp", "max_states");
}

// --strategy is Alg. 1's: every other solver would ignore it, so it is refused for them.
TEST(Cli, StrategyOnlyForDmdpMilp) {
  for (const std::string solver : {"auto", "dp", "compact-milp", "heuristic", "dmdp-lp"})
    expectBadInput(kExample + " --solver " + solver + " --strategy bisect", "--strategy");
  const CliRun r = runCli(kExample + " --solver dmdp-milp --strategy bisect --time-limit 30");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\"strategy\": \"bisect\""), std::string::npos) << r.out;
}

// The adaptive solver's output: the policy tree, its expectations, the all-success branch as the
// plan; --max-looks only for the adaptive solvers and only a positive integer.
TEST(Cli, AdaptivePolicyJsonTableAndMaxLooks) {
  for (const std::string looks : {"", " --max-looks 1", " --max-looks 2"}) {
    const CliRun r = runCli(kExample + " --solver adaptive" + looks);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["status"], "optimal");
    const double budget = j["budget"].get<double>();
    EXPECT_LE(j["worst_mission_time"].get<double>(), budget + 1e-6);
    EXPECT_LE(j["expected_mission_time"].get<double>(), j["worst_mission_time"].get<double>() + 1e-9);
    EXPECT_GE(j["expected_reward"].get<double>(), 0.0);
    ASSERT_TRUE(j["policy"].is_object()) << looks;
    // Walk the tree: every decision has its fields, and its found-branch is the plan.
    std::size_t step = 0;
    for (auto node = j["policy"]; !node.is_null(); node = node["on_success"], ++step) {
      for (const char* key :
           {"object", "viewpoint", "x", "y", "yaw", "p_success", "arrival", "on_success", "on_failure"})
        EXPECT_TRUE(node.contains(key)) << key;
      ASSERT_LT(step, j["plan"].size());
      EXPECT_EQ(node["object"], j["plan"][step]["object"]);
      EXPECT_EQ(node["viewpoint"], j["plan"][step]["viewpoint"]);
      EXPECT_DOUBLE_EQ(node["arrival"].get<double>(), j["plan"][step]["arrival"].get<double>());
    }
    EXPECT_EQ(step, j["plan"].size());
  }
  const CliRun t = runCli(kExample + " --solver adaptive --format table");
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_NE(t.out.find("found -> "), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("missed -> "), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("worst branch"), std::string::npos) << t.out;
  expectBadInput(kExample + " --solver adaptive --max-looks 0", "--max-looks");
  expectBadInput(kExample + " --solver adaptive --max-looks -1", "--max-looks");
  expectBadInput(kExample + " --solver adaptive --max-looks 1.5", "--max-looks");
  expectBadInput(kExample + " --solver adaptive --max-looks x", "--max-looks");
  expectBadInput(kExample + " --solver adaptive --max-looks ''", "--max-looks");  // empty is not "no cap"
  expectBadInput(kExample + " --solver dp --max-looks 2", "--max-looks");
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
  const std::string cmd = std::string(OSP_MAKE_PROBLEM_CLI) + " --map " + map + " --candidates " + cands +
                          " --params " + OSP_CONFIG_DIR + "/planner.yaml --out " + out + " 2>/dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const CliRun r = runCli(out + " --budget 120");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["status"], "optimal");
  auto bad = [](const std::string& args, const std::string& needle) {
    expectBadInput(OSP_MAKE_PROBLEM_CLI, args, needle);
  };
  bad("--map /nonexistent.yaml --candidates " + cands, "cannot open");
  bad("--map " + map + " --candidates " + writeTemp("c1.yaml", "start: {x: 100, y: 0}\ncandidates: []\n"), "start");
  bad("--map " + map + " --candidates " + writeTemp("c2.yaml", "frame_id: odom\ncandidates: []\n"), "frame_id");
  bad("--map " + map + " --candidates " + writeTemp("c3.yaml", "candidates: [{id: a, x: 1}]\n"),
      "x and y are required");
  bad("--map " + map + " --candidates " + cands + " --params " + writeTemp("p.yaml", "speed: 0\n"), "speed");
  // issue 25: a map at 1e-9 m per cell hung in the snap loop (ceil(0.5 / resolution) cells).
  const std::string pgm = std::string(OSP_TEST_DATA_DIR) + "/maps/turtlebot3_office_real/map_office_raw.pgm";
  const std::string tiny = writeTemp("tiny_res.yaml", "image: " + pgm + "\nresolution: 1e-9\norigin: [0, 0, 0]\n");
  bad("--map " + tiny + " --candidates " + cands, "resolution");
}

TEST(SimViewCli, RendersAWorldAndRejectsBadInput) {
  const std::string world = std::string(OSP_CONFIG_DIR) + "/worlds/office.yaml",
                    pkg = std::string(OSP_CONFIG_DIR) + "/..";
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

// ---------------------------------------------------------------- bad flags and inputs of every CLI

namespace {

// The CLIs not passed in by CMake sit next to object_search_sim_view.
std::string toolPath(const std::string& name) { return (fs::path(OSP_SIM_VIEW_CLI).parent_path() / name).string(); }

CliRun runTool(const std::string& tool, const std::string& args) {
  const std::string out = writeTemp("tool_out.txt", ""), err = writeTemp("tool_err.txt", "");
  const int status = std::system((tool + " " + args + " >" + out + " 2>" + err + " </dev/null").c_str());
  auto slurp = [](const std::string& f) {
    std::ifstream in(f);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), slurp(out), slurp(err)};
}

// Exit 2, nothing on stdout, exactly one line on stderr: "NAME: ..." containing `needle`.
void expectRejected(const std::string& tool, const std::string& args, const std::string& needle) {
  ASSERT_TRUE(fs::exists(tool)) << tool << " is not built";
  const CliRun r = runTool(tool, args);
  const std::string name = fs::path(tool).filename().string();
  EXPECT_EQ(r.exit_code, 2) << name << " " << args << "\nstderr: " << r.err;
  EXPECT_NE(r.err.find(needle), std::string::npos) << name << " " << args << "\nstderr: " << r.err;
  EXPECT_EQ(r.err.rfind(name + ": ", 0), 0u) << name << " " << args << "\nstderr: " << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1)
      << name << " " << args << ": one line on stderr: " << r.err;
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << name << " " << args << "\nstdout: " << r.out;
}

const std::string kMap = std::string(OSP_TEST_DATA_DIR) + "/maps/turtlebot3_office_real/map_office_raw.yaml";
const std::string kCands = std::string(OSP_CONFIG_DIR) + "/candidates/office.yaml";
const std::string kImage = std::string(OSP_TEST_DATA_DIR) + "/images/coffee.png";
const std::string kCrop = std::string(OSP_TEST_DATA_DIR) + "/images/red_cup_crop.png";

// An object model (config/objects/*.yaml format) with one extra line.
std::string objectModel(const std::string& name, const std::string& line) {
  return writeTemp(name, "label: cup\nmodel_images: [" + kCrop + "]\n" + line + "\n");
}

}  // namespace

TEST(CliInputs, ADirectoryAsInputIsBadInputNamingIt) {
  const std::string dir = fs::temp_directory_path().string();
  const std::string solve = OSP_SOLVE_CLI, make = OSP_MAKE_PROBLEM_CLI, view = OSP_SIM_VIEW_CLI;
  const std::string detect = toolPath("object_search_detect"), identify = toolPath("object_search_identify");
  const std::string yaml_dir = cliDir().file("dir.yaml");
  fs::create_directories(yaml_dir);  // a directory with a problem file's extension
  expectRejected(solve, dir, dir + ": is a directory");
  expectRejected(solve, yaml_dir, "is a directory");
  expectRejected(make, "--map " + dir + " --candidates " + kCands, "--map: " + dir + ": is a directory");
  expectRejected(make, "--map " + kMap + " --candidates " + dir, "--candidates: " + dir + ": is a directory");
  expectRejected(make, "--map " + kMap + " --candidates " + kCands + " --params " + dir,
                 "--params: " + dir + ": is a directory");
  expectRejected(make, "--map " + kMap + " --candidates " + kCands + " --octomap " + dir, "--octomap");
  expectRejected(detect, "--model " + kCrop + " " + dir, dir + ": is a directory");
  expectRejected(detect, "--objects " + dir + " " + kImage, "--objects: " + dir + ": is a directory");
  expectRejected(detect, "--model " + dir + " " + kImage, "--model: " + dir + ": is a directory");
  expectRejected(detect, "--model " + kCrop + " --depth " + dir + " " + kImage, "--depth");
  expectRejected(identify, "--model " + dir + " --scene " + dir, "--model: " + dir + ": is a directory");
  expectRejected(identify, "--model " + kCrop + " --scene " + dir, "--scene: " + dir + ": is a directory");
  expectRejected(view, "--world " + dir, "--world: " + dir + ": is a directory");
}

TEST(CliInputs, NumericFlagsOutOfRangeOrNotFiniteAreBadInput) {
  const std::string detect = toolPath("object_search_detect"), identify = toolPath("object_search_identify");
  const std::string view = OSP_SIM_VIEW_CLI;
  const std::string model = "--model " + kCrop + " ";
  for (const char* t : {"-1", "0", "1", "nan", "inf", "0.5x"})
    expectRejected(detect, model + "--threshold " + t + " " + kImage, "--threshold");
  expectRejected(detect, model + "--fx 0 " + kImage, "--fx");
  expectRejected(detect, model + "--fy -5 " + kImage, "--fy");
  expectRejected(detect, model + "--fx nan " + kImage, "--fx");
  expectRejected(detect, model + "--cx inf " + kImage, "--cx");
  expectRejected(detect, model + "--cy nan " + kImage, "--cy");
  expectRejected(detect, model + "--depth " + kImage + " " + kImage, "--fx");  // depth without intrinsics
  for (const char* n : {"0", "-3", "1.5", "nan", "1e9"})
    expectRejected(identify, "--model " + kCrop + " --scene " + kImage + " --min-inliers " + n, "--min-inliers");

  const std::string base = "--world " + std::string(OSP_CONFIG_DIR) + "/worlds/office.yaml --package-dir " +
                           OSP_CONFIG_DIR + "/.. --out " + writeTemp("v.png", "") + " ";
  expectRejected(view, base + "--x 1e300 --y nan", "--x");
  expectRejected(view, base + "--x 1 --y nan", "--y");
  expectRejected(view, base + "--x 1", "--y");                // x without y would be ignored
  expectRejected(view, base + "--x 100 --y 100", "--x/--y");  // finite, but outside the map
  expectRejected(view, base + "--x 1 --y 1 --yaw inf", "--yaw");
  expectRejected(view, base + "--facing cup_desk --distance 0", "--distance");
  expectRejected(view, base + "--facing cup_desk --distance nan", "--distance");
  expectRejected(view, base + "--facing cup_desk --bearing nan", "--bearing");
  expectRejected(view, base + "--width -1", "--width");
  expectRejected(view, base + "--height 100000", "--height");
  expectRejected(view, base + "--hfov 180", "--hfov");
  expectRejected(view, base + "--camera-height nan", "--camera-height");

  const std::string kitchen = std::string(OSP_CONFIG_DIR) + "/examples/kitchen.yaml";
  expectRejected(OSP_SOLVE_CLI, kitchen + " --max-states -1", "--max-states");  // was wrapped to 2^64 - 1: no cap
  expectRejected(OSP_SOLVE_CLI, kitchen + " --seed -1", "--seed");
}

TEST(CliInputs, ObjectModelFieldsOutOfRangeAreBadInputNamingTheField) {
  const std::string detect = toolPath("object_search_detect");
  auto bad = [&](const std::string& line, const std::string& field) {
    expectRejected(detect, "--objects " + objectModel("model.yaml", line) + " " + kImage, field);
  };
  bad("histogram: {hue_bins: 1000000000}", "hue_bins");  // was a 128 GB histogram
  bad("histogram: {hue_bins: 0}", "hue_bins");
  bad("histogram: {hue_bins: 181}", "hue_bins");
  bad("histogram: {saturation_bins: 257}", "saturation_bins");
  bad("histogram: {saturation_bins: many}", "saturation_bins");  // was silently the default
  bad("histogram: {min_saturation: -1}", "min_saturation");
  bad("histogram: {min_value: 300}", "min_value");
  bad("threshold: .nan", "threshold");
  bad("min_area: -1", "min_area");
  bad("max_area: 10", "max_area");  // below min_area (150)
  bad("size: .inf", "size");
  bad("size_tolerance: 0", "size_tolerance");
  // The bundled models pass.
  const CliRun ok = runTool(detect, "--objects " + std::string(OSP_CONFIG_DIR) + "/objects/red_cup.yaml " + kImage);
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_EQ(nlohmann::json::parse(ok.out).at(0)["label"], "red_cup");
}

// scripts/demo checks every argument before setup and the build (which take minutes).
TEST(DemoScript, BadArgumentsExitTwoBeforeTheBuild) {
  const std::string demo = std::string(OSP_TEST_DATA_DIR) + "/../../scripts/demo";
  ASSERT_TRUE(fs::exists(demo));
  const std::string dir = fs::temp_directory_path().string();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--solver foo", "--solver"},
      {"--solver dmdp-lp", "--solver"},
      {"--solver", "--solver"},
      {"--budget abc", "--budget"},
      {"--budget", "--budget"},
      {"--budget 0", "--budget"},
      {"--budget -5", "--budget"},
      {"--budget nan", "--budget"},
      {"--budget inf", "--budget"},
      {"--budget 1e999", "--budget"},
      {"--budget 0x10", "--budget"},
      {"--budget --solver dp", "--budget"},
      {"--time-factor 0", "--time-factor"},
      {"--time-factor nan", "--time-factor"},
      {"--time-factor", "--time-factor"},
      {"--world " + dir, "--world"},
      {"--world /nonexistent.yaml", "--world"},
      {"--world", "--world"},
      {"--output", "--output"},
      {"--solver dp --budget 60 --time-factor x", "--time-factor"},
      {"--bogus", "--bogus"}};
  for (const auto& [args, flag] : cases) {
    const CliRun r = runTool("bash " + demo, args);
    EXPECT_EQ(r.exit_code, 2) << args << "\nstderr: " << r.err;
    EXPECT_EQ(r.err.rfind("scripts/demo: " + flag, 0), 0u) << args << "\nstderr: " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": one line on stderr: " << r.err;
    EXPECT_EQ(r.out.find("building"), std::string::npos) << args << ": started the build\n" << r.out;
    EXPECT_TRUE(r.out.empty()) << args << ": " << r.out;
  }
}

// ---------------------------------------------------------------- object_search_evaluate

TEST(EvaluateCli, PrintsTheStatisticsAndTheExactValueOfATree) {
  const std::string evaluate = OSP_EVALUATE_CLI;
  const CliRun r = runTool(evaluate, kExample + " --policy replan --solver dp --runs 30 --seed 4");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* field : {"mean_reward", "std_error", "mean_mission_time", "max_mission_time", "budget_violations",
                            "identified_fraction", "decision_time_s"})
    EXPECT_TRUE(j.contains(field)) << field;
  EXPECT_EQ(j["runs"], 30);
  EXPECT_EQ(j["budget_violations"], 0);
  EXPECT_LE(j["max_mission_time"].get<double>(), j["budget"].get<double>() + 1e-9);
  EXPECT_TRUE(j["decision_time_s"].contains("mean") && j["decision_time_s"].contains("max"));
  EXPECT_FALSE(j.contains("exact"));
  // A deterministic plan as a tree: its exact value is the plan's sum r p, beside the Monte-Carlo mean.
  const CliRun t = runTool(evaluate, kExample + " --policy adaptive --solver dp --runs 400 --budget 40 --max-looks 1");
  ASSERT_EQ(t.exit_code, 0) << t.err;
  const auto k = nlohmann::json::parse(t.out);
  const CliRun plan = runCli(kExample + " --solver dp --budget 40");
  ASSERT_EQ(plan.exit_code, 0) << plan.err;
  const double reward = nlohmann::json::parse(plan.out)["reward"].get<double>();
  EXPECT_NEAR(k["exact"]["expected_reward"].get<double>(), reward, 1e-9);
  EXPECT_LE(std::abs(k["mean_reward"].get<double>() - reward), 5 * k["std_error"].get<double>() + 1e-9);
}

TEST(EvaluateCli, AdaptiveRunsTheAdaptiveSolversTreeByDefault) {
  const CliRun r = runTool(OSP_EVALUATE_CLI, kExample + " --policy adaptive --runs 2000 --seed 9");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["solver"], "adaptive");
  EXPECT_EQ(j["tree"], "the solver's policy");
  EXPECT_EQ(j["budget_violations"], 0);
  const double exact = j["exact"]["expected_reward"].get<double>();
  EXPECT_LE(std::abs(j["mean_reward"].get<double>() - exact), 5 * j["std_error"].get<double>() + 1e-9);
  EXPECT_LE(j["max_mission_time"].get<double>(), j["exact"]["worst_mission_time"].get<double>() + 1e-9);
}

TEST(EvaluateCli, BadInputExitsTwoWithOneLine) {
  const std::string evaluate = OSP_EVALUATE_CLI;
  expectRejected(evaluate, kExample + " --policy greedy", "--policy");
  expectRejected(evaluate, kExample, "--policy");
  expectRejected(evaluate, kExample + " --policy replan --runs 0", "--runs");
  expectRejected(evaluate, kExample + " --policy replan --budget -1", "--budget");
  expectRejected(evaluate, kExample + " --policy replan --time-limit 0", "--time-limit");
  expectRejected(evaluate, kExample + " --policy replan --max-looks 0", "--max-looks");
  expectRejected(evaluate, kExample + " --policy replan --solver nope", "solver");
  expectRejected(evaluate, "/nonexistent.yaml --policy replan", "nonexistent");
}

// ---------------------------------------------------------------- teams (doc/DESIGN.md 3a, 4)

namespace {

const std::string kTwoRobots = R"(name: two
speed: 1.0
start: {x: 0, y: 0}
objects:
  - {id: a, reward: 1, viewpoints: [{x: 3, y: 4, observe_time: 1}]}
  - {id: b, reward: 2, viewpoints: [{x: -3, y: -4, p_success: 0.5}, {x: -6, y: -8}]}
  - {id: c, reward: 1, viewpoints: [{x: 6, y: 0}]}
robots:
  - {id: left, budget: 25, start: {x: -1, y: 0}}
  - {id: right, budget: 12, start: {x: 1, y: 0}, home: {x: 6, y: 0}, speed: 2.0}
)";

// The team JSON's totals are the sums of its robots' and every robot keeps its budget.
void expectTeamJson(const nlohmann::json& j, std::size_t robots) {
  ASSERT_EQ(j["robots"].size(), robots) << j.dump();
  double reward = 0, time = 0, makespan = 0;
  for (const auto& r : j["robots"]) {
    EXPECT_LE(r["mission_time"].get<double>(), r["budget"].get<double>() + 1e-9);
    reward += r["reward"].get<double>();
    time += r["mission_time"].get<double>();
    makespan = std::max(makespan, r["mission_time"].get<double>());
    for (const auto& s : r["plan"]) {
      for (const char* key : {"object", "viewpoint", "x", "y", "yaw", "p_success", "arrival", "departure"})
        EXPECT_TRUE(s.contains(key)) << key;
      EXPECT_LE(s["arrival"].get<double>(), s["departure"].get<double>());
    }
  }
  EXPECT_NEAR(j["reward"].get<double>(), reward, 1e-9);
  EXPECT_NEAR(j["mission_time"].get<double>(), time, 1e-9);
  EXPECT_NEAR(j["makespan"].get<double>(), makespan, 1e-9);
  for (const char* key : {"status", "solver", "solve_time_s"}) EXPECT_TRUE(j.contains(key)) << key;
}

}  // namespace

TEST(TeamCli, SolvesATopFileAndAYamlTeam) {
  const CliRun top =
      runCli(osp::test::sharedDir() + "/benchmarks/top/instances/p4.3.c.txt --solver heuristic --time-limit 0.5");
  ASSERT_EQ(top.exit_code, 0) << top.err;
  expectTeamJson(nlohmann::json::parse(top.out), 3);
  const CliRun yaml = runCli(writeTemp("two.yaml", kTwoRobots) + " --solver heuristic --time-limit 0.5");
  ASSERT_EQ(yaml.exit_code, 0) << yaml.err;
  const auto j = nlohmann::json::parse(yaml.out);
  expectTeamJson(j, 2);
  EXPECT_EQ(j["robots"][0]["id"], "left");
  EXPECT_EQ(j["robots"][1]["budget"], 12.0);
  // Everything fits: 'right' takes c on its way home, 'left' the others.
  EXPECT_NEAR(j["reward"].get<double>(), 4.0, 1e-9);
  const CliRun table =
      runCli(writeTemp("two.yaml", kTwoRobots) + " --solver heuristic --time-limit 0.5 --format table");
  ASSERT_EQ(table.exit_code, 0) << table.err;
  EXPECT_NE(table.out.find("robot left:"), std::string::npos) << table.out;
  EXPECT_NE(table.out.find("robot right:"), std::string::npos) << table.out;
  EXPECT_NE(table.out.find("makespan"), std::string::npos) << table.out;
}

TEST(TeamCli, RobotsFlagSplitsTheBudgetAndATeamOfOneIsTheOneRobotPlan) {
  const std::string sop = osp::test::sharedDir() + "/benchmarks/sop/instances/11berlin52_T40_p1.sop";
  const CliRun r = runCli(sop + " --robots 3 --solver heuristic --time-limit 0.5");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  expectTeamJson(j, 3);
  for (const auto& robot : j["robots"]) EXPECT_EQ(robot["budget"].get<double>(), std::ceil(1616.0 / 3)) << robot.dump();
  const CliRun one = runCli(kExample + " --solver auto");
  const CliRun team = runCli(kExample + " --solver auto --robots 1");
  ASSERT_EQ(team.exit_code, 0) << team.err;
  const auto a = nlohmann::json::parse(one.out), b = nlohmann::json::parse(team.out);
  EXPECT_EQ(a["reward"], b["reward"]);
  EXPECT_EQ(a["mission_time"], b["mission_time"]);
  EXPECT_EQ(a["plan"].size(), b["robots"][0]["plan"].size());
}

TEST(TeamCli, BadTeamInputExitsTwoNamingTheField) {
  const std::string sop = osp::test::sharedDir() + "/benchmarks/sop/instances/11berlin52_T40_p1.sop";
  const std::string top = osp::test::sharedDir() + "/benchmarks/top/instances/p4.3.c.txt";
  expectBadInput(sop + " --robots 0", "--robots");
  expectBadInput(top + " --solver dp", "solver: 'dp' plans for one robot only; for teams use");
  expectBadInput(top + " --robots 2", "--robots: ");
  expectBadInput(top + " --budget 10", "--budget: a team's budgets are per robot");
  auto yaml = [&](const std::string& name, const std::string& robots) {
    std::string text = kTwoRobots.substr(0, kTwoRobots.find("robots:"));
    return writeTemp(name, text + robots);
  };
  expectBadInput(yaml("none.yaml", "robots: []\n"), "robots: at least one robot");
  expectBadInput(yaml("dup.yaml", "robots: [{id: r, budget: 1}, {id: r, budget: 2}]\n"),
                 "robots[1].id: duplicate robot id 'r'");
  expectBadInput(yaml("nobudget.yaml", "robots: [{id: r}]\n"), "robots[0].budget: missing");
  expectBadInput(yaml("negative.yaml", "robots: [{id: r, budget: -1}]\n"), "robots[0].budget: must be >= 0");
  expectBadInput(yaml("speed.yaml", "robots: [{id: r, budget: 1, speed: 0}]\n"), "robots[0].speed: must be > 0");
  expectBadInput(writeTemp("short.txt", "n 4\nm 2\ntmax 5\n0 0 0\n1 1 1\n2 2 0\n"),
                 "n: the file has 3 points, n says 4");
}

TEST(TeamCli, EvaluateRunsATeamReplanningAndOpenLoop) {
  const std::string evaluate = OSP_EVALUATE_CLI;
  const std::string yaml = writeTemp("two_eval.yaml", kTwoRobots);
  for (const char* policy : {"replan", "open-loop"}) {
    const CliRun r = runTool(evaluate, yaml + " --policy " + policy + " --solver heuristic --runs 50 --time-limit 0.2");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["robots"], 2);
    EXPECT_EQ(j["budget_violations"], 0);
    EXPECT_GT(j["mean_reward"].get<double>(), 0.0);
    EXPECT_LE(j["mean_reward"].get<double>(), 4.0);
    if (std::string(policy) == "open-loop") {
      EXPECT_EQ(j["replans"], 0);
    }
  }
  const CliRun sop =
      runTool(evaluate, kExample + " --robots 2 --policy replan --solver heuristic --runs 20 --time-limit 0.2");
  ASSERT_EQ(sop.exit_code, 0) << sop.err;
  expectRejected(evaluate, yaml + " --policy rollout", "--policy: a team takes replan or open-loop");
  expectRejected(evaluate, kExample + " --robots 0 --policy replan", "--robots");
  expectRejected(evaluate, yaml + " --policy replan --solver dp", "solver: 'dp' plans for one robot only");
}
