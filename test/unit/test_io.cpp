#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include <filesystem>
#include <sstream>

#include "object_search_planner/core/errors.h"
#include "object_search_planner/core/solvers/dp.h"
#include "object_search_planner/io/plan_json.h"
#include "object_search_planner/io/problem_file.h"
#include "object_search_planner/io/problem_yaml.h"
#include "object_search_planner/io/sop_format.h"
#include "object_search_planner/io/team_file.h"
#include "object_search_planner/io/top_format.h"
#include "test_support.h"

using namespace osp;

namespace {

const char* kSmall = R"(
name: small
budget: 12.5
start: {x: 1.0, y: 2.0}
objects:
  - id: mug
    viewpoints:
      - {x: 1.0, y: 3.0}
      - {x: 2.0, y: 2.0, yaw: 0.5, observe_time: 1.5, p_success: 0.25}
  - id: 7
    reward: 3
    viewpoints:
      - {x: 0.0, y: 0.0}
travel_time:
  - [0, 1, 2, 3]
  - [1, 0, 4, 5]
  - [2, 4, 0, 6]
  - [3, 5, 6.5, 0]
)";

void expectYamlError(const std::string& text, const std::string& needle) {
  EXPECT_TRUE(osp::test::throwsInputError([&] { parseProblemYaml(text, "bad.yaml"); }, {needle})) << text;
  const std::string msg = osp::test::inputErrorMessage([&] { parseProblemYaml(text, "bad.yaml"); });
  EXPECT_EQ(msg.rfind("bad.yaml", 0), 0u) << "message must start with the source: " << msg;
}

void expectSopError(const std::string& text, const std::string& needle) {
  EXPECT_TRUE(osp::test::throwsInputError([&] { parseSop(text, "bad.sop"); }, {needle}));
}

const char* kSop = R"(NAME: tiny
TYPE: TSP
DIMENSION: 4
TMAX: 10
SETS: 3
EDGE_WEIGHT_TYPE: CEIL_2D
NODE_COORD_SECTION
1 0.0 0.0
2 3.0 4.0
3 1.0 1.0
4 0.0 2.5
GTSP_SET_SECTION: set_id set_profit id-vertex-list
0 0 1
1 5 2 3
2 2 4
)";

}  // namespace

TEST(ProblemYaml, ReadsFieldsAndDefaults) {
  const SearchProblem p = parseProblemYaml(kSmall, "small.yaml");
  EXPECT_EQ(p.name, "small");
  ASSERT_TRUE(p.budget.has_value());
  EXPECT_DOUBLE_EQ(*p.budget, 12.5);
  EXPECT_DOUBLE_EQ(p.start.y, 2.0);
  EXPECT_DOUBLE_EQ(p.start.yaw, 0.0);
  ASSERT_EQ(p.objects.size(), 2u);
  EXPECT_EQ(p.objects[1].id, "7");
  EXPECT_DOUBLE_EQ(p.objects[0].reward, 1.0);
  EXPECT_DOUBLE_EQ(p.objects[1].reward, 3.0);
  EXPECT_DOUBLE_EQ(p.objects[0].viewpoints[0].p_success, 1.0);
  EXPECT_DOUBLE_EQ(p.objects[0].viewpoints[0].observe_time, 0.0);
  EXPECT_DOUBLE_EQ(p.objects[0].viewpoints[1].p_success, 0.25);
  EXPECT_DOUBLE_EQ(p.travel(3, 2), 6.5);
  EXPECT_DOUBLE_EQ(p.travel(2, 3), 6.0);
}

TEST(ProblemYaml, EuclideanWhenNoMatrix) {
  const SearchProblem p = parseProblemYaml(
      "speed: 2\nstart: {x: 0, y: 0}\nobjects:\n  - id: a\n    viewpoints: [{x: 6, y: 8}]\n", "e.yaml");
  EXPECT_DOUBLE_EQ(p.travel(0, 1), 5.0);
  EXPECT_FALSE(p.budget.has_value());
}

TEST(ProblemYaml, RoundTripsThroughTheWriter) {
  std::mt19937 rng(1);
  for (int i = 0; i < 20; ++i) {
    SearchProblem p = osp::test::randomProblem(rng);
    p.budget = 17.25;
    std::ostringstream os;
    writeProblemYaml(p, os);
    const SearchProblem q = parseProblemYaml(os.str(), "roundtrip.yaml");
    ASSERT_EQ(q.numNodes(), p.numNodes());
    EXPECT_EQ(q.travelMatrix(), p.travelMatrix());
    for (std::size_t o = 0; o < p.numObjects(); ++o) {
      EXPECT_EQ(q.objects[o].id, p.objects[o].id);
      EXPECT_EQ(q.objects[o].reward, p.objects[o].reward);
      for (std::size_t v = 0; v < p.objects[o].viewpoints.size(); ++v) {
        EXPECT_EQ(q.objects[o].viewpoints[v].p_success, p.objects[o].viewpoints[v].p_success);
        EXPECT_EQ(q.objects[o].viewpoints[v].observe_time, p.objects[o].viewpoints[v].observe_time);
        EXPECT_EQ(q.objects[o].viewpoints[v].pose.x, p.objects[o].viewpoints[v].pose.x);
      }
    }
    EXPECT_EQ(*q.budget, 17.25);
  }
}

// Large problems keep their matrix in a binary side file: it reads back bit for bit, and every
// way the file can be wrong is an InputError naming the file.
TEST(ProblemYaml, BinaryMatrixSideFileRoundTripsAndIsChecked) {
  const osp::test::TempDir temp("tt");
  const std::string dir = temp.path().string();
  std::mt19937 rng(3);
  SearchProblem p = osp::test::randomProblem(rng);
  p.budget = 9.5;
  const std::string yaml = dir + "/big.yaml";
  writeProblemYamlFile(p, yaml, MatrixEncoding::Binary);
  ASSERT_TRUE(std::filesystem::exists(dir + "/big.travel_time.bin"));
  const SearchProblem q = readProblemYaml(yaml);
  EXPECT_EQ(q.travelMatrix(), p.travelMatrix());
  EXPECT_EQ(q.numNodes(), p.numNodes());
  EXPECT_LT(std::filesystem::file_size(yaml), 200u * (p.numNodes() + 2));  // no matrix inline
  auto expectError = [&](const std::string& what) {
    EXPECT_TRUE(osp::test::throwsInputError([&] { readProblemYaml(yaml); }, {what, "travel_time_file"}));
  };
  const std::string bin = dir + "/big.travel_time.bin";
  const std::string good = readTextFile(bin);
  auto rewrite = [&](const std::string& bytes) { std::ofstream(bin, std::ios::binary) << bytes; };
  rewrite(good.substr(0, good.size() - 8));
  expectError("truncated");
  rewrite(good + "x");
  expectError("trailing bytes");
  std::string bad = good;
  bad[0] = 'X';
  rewrite(bad);
  expectError("bad header");
  bad = good;
  const double negative = -1.0;
  std::memcpy(&bad[16 + 8 * 3], &negative, sizeof negative);
  rewrite(bad);
  expectError("travel_time[0][3]");
  SearchProblem other = osp::test::randomProblem(rng);
  while (other.numNodes() == p.numNodes()) other = osp::test::randomProblem(rng);
  writeTravelTimeFile(other.travelMatrix(), other.numNodes(), bin);
  expectError("nodes");
  std::filesystem::remove(bin);
  expectError("cannot open");
  // Both keys at once is ambiguous.
  std::ostringstream both;
  writeProblemYaml(p, both);
  EXPECT_THROW(parseProblemYaml(both.str() + "travel_time_file: x.bin\n", "both.yaml"), InputError);
  // Auto keeps small problems inline (one readable file).
  writeProblemYamlFile(p, dir + "/small.yaml");
  EXPECT_FALSE(std::filesystem::exists(dir + "/small.travel_time.bin"));
  EXPECT_EQ(readProblemYaml(dir + "/small.yaml").travelMatrix(), p.travelMatrix());
  std::filesystem::remove_all(dir);
}

// Loading within max_memory_mb, refused before parsing: a YAML by its size (80 bytes of node tree
// per byte of text; a 76 MB file took 5.6 GB), a binary matrix, an SOP or TOP matrix by the
// nodes they declare; each message names the file and max_memory_mb. The same files load
// within a larger limit.
TEST(ProblemYaml, FilesThatWouldNotLoadWithinMaxMemoryMbAreRefusedBeforeParsing) {
  const osp::test::TempDir temp("mem");
  const std::string dir = temp.path().string();
  const std::string yaml = dir + "/padded.yaml";
  const std::string text = std::string(kSmall) + "# " + std::string(20'000, 'x') + "\n";  // 20 kB: 1.5 MiB parsed
  std::ofstream(yaml) << text;
  EXPECT_TRUE(osp::test::throwsInputError([&] { readProblemYaml(yaml, 1); }, {yaml, "max_memory_mb = 1"}));
  EXPECT_TRUE(osp::test::throwsInputError([&] { readProblemFile(yaml, 1); }, {yaml, "max_memory_mb = 1"}));
  EXPECT_TRUE(osp::test::throwsInputError([&] { parseProblemYaml(text, "text.yaml", "", 1); },
                                          {"text.yaml", "bytes of YAML", "max_memory_mb = 1"}));
  EXPECT_TRUE(osp::test::throwsInputError([&] { readTeamProblemFile(yaml, 1); }, {yaml, "max_memory_mb = 1"}));
  EXPECT_FALSE(isTeamProblemFile(yaml, 1));  // not parsed to look for robots either
  EXPECT_EQ(readProblemYaml(yaml, 2).numViewpoints(), 3u);
  EXPECT_EQ(readProblemFile(yaml).numViewpoints(), 3u);

  // A binary matrix of 1500 nodes (17 MiB): within the limit the YAML's text needs, not its own.
  SearchProblem big;
  for (int i = 0; i < 1499; ++i) big.objects.push_back({"o" + std::to_string(i), 1.0, {{{1.0 * i, 0, 0}, 0.0, 1.0}}});
  big.finalize(1.0);
  big.budget = 10;
  const std::string big_yaml = dir + "/big.yaml";
  writeProblemYamlFile(big, big_yaml, MatrixEncoding::Binary);
  const std::size_t limit =
      static_cast<std::size_t>(std::filesystem::file_size(big_yaml) * kYamlBytesPerTextByte / (1 << 20)) + 2;
  ASSERT_LT(limit, 17u);
  EXPECT_TRUE(
      osp::test::throwsInputError([&] { readProblemYaml(big_yaml, limit); },
                                  {"travel_time_file", "1500 x 1500", "max_memory_mb = " + std::to_string(limit)}));
  EXPECT_EQ(readProblemYaml(big_yaml, 64).numNodes(), 1500u);

  // SOP: 400 nodes declared, a 1.2 MiB matrix.
  std::string sop =
      "NAME: wide\nTYPE: TSP\nDIMENSION: 400\nTMAX: 10\nSETS: 400\nEDGE_WEIGHT_TYPE: CEIL_2D\n"
      "NODE_COORD_SECTION\n";
  for (int i = 1; i <= 400; ++i) sop += std::to_string(i) + " " + std::to_string(i) + ".0 0.0\n";
  sop += "GTSP_SET_SECTION: set_id set_profit id-vertex-list\n0 0 1\n";
  for (int i = 2; i <= 400; ++i) sop += std::to_string(i - 1) + " 1 " + std::to_string(i) + "\n";
  EXPECT_TRUE(osp::test::throwsInputError([&] { parseSop(sop, "wide.sop", 1); },
                                          {"wide.sop", "400 nodes", "max_memory_mb = 1"}));
  EXPECT_EQ(parseSop(sop, "wide.sop", 2).numNodes(), 400u);

  // TOP: n 400 declared, refused before its points are read.
  const std::string top = "n 400\nm 2\ntmax 10\n";
  EXPECT_TRUE(osp::test::throwsInputError([&] { parseTop(top, "wide.txt", 1); }, {"wide.txt", "max_memory_mb = 1"}));
}

TEST(ProblemYaml, MalformedInputsNameTheField) {
  const std::string base = "start: {x: 0, y: 0}\nspeed: 1\n";
  expectYamlError("start: {x: 0, y: [\n", "malformed YAML");
  expectYamlError("- 1\n- 2\n", "expected a mapping");
  expectYamlError("speed: 1\nobjects: []\n", "start: missing");
  expectYamlError("start: {x: 0}\nspeed: 1\nobjects: []\n", "start.y: missing");
  expectYamlError("start: {x: abc, y: 0}\nspeed: 1\nobjects: []\n", "start.x: expected a number, got 'abc'");
  expectYamlError(base, "objects: missing");
  expectYamlError(base + "objects: 3\n", "objects: expected a list");
  expectYamlError(base + "objects:\n  - {reward: 1, viewpoints: []}\n", "objects[0].id: missing");
  expectYamlError(base + "objects:\n  - {id: a, viewpoints: []}\n  - {id: a, viewpoints: []}\n", "duplicate object id");
  expectYamlError(base + "objects:\n  - {id: a, reward: -1, viewpoints: []}\n", "objects[0].reward: must be > 0");
  expectYamlError(base + "objects:\n  - {id: a, viewpoints: [{x: 1, y: .nan}]}\n", "objects[0].viewpoints[0].y");
  expectYamlError(base + "objects:\n  - {id: a, viewpoints: [{x: 1, y: 1, p_success: 0}]}\n",
                  "p_success: must be in (0, 1]");
  expectYamlError(base + "objects:\n  - {id: a, viewpoints: [{x: 1, y: 1, p_success: 1.01}]}\n", "p_success");
  expectYamlError(base + "objects:\n  - {id: a, viewpoints: [{x: 1, y: 1, observe_time: -2}]}\n",
                  "observe_time: must be >= 0");
  expectYamlError(base + "objects:\n  - {id: a, viewpoints: [{x: 1, y: 1, obsrve_time: 2}]}\n",
                  "obsrve_time: unknown key");
  expectYamlError(base + "budget: -5\nobjects: []\n", "budget: must be >= 0");
  expectYamlError(base + "budget: .inf\nobjects: []\n", "budget: must be a finite number");
  expectYamlError("start: {x: 0, y: 0}\nobjects: []\n", "speed: required when travel_time is absent");
  expectYamlError("start: {x: 0, y: 0}\nspeed: 0\nobjects: []\n", "speed: must be > 0");
  expectYamlError(base + "speed: 2\nobjects: []\n", "speed: duplicate key");
  const std::string one = "start: {x: 0, y: 0}\nobjects:\n  - {id: a, viewpoints: [{x: 1, y: 1}]}\n";
  expectYamlError(one + "travel_time: [[0, 1]]\n", "travel_time: expected 2 rows");
  expectYamlError(one + "travel_time: [[0, 1], [1]]\n", "travel_time[1]: expected 2 columns");
  expectYamlError(one + "travel_time: [[0, 1], [1, -1]]\n", "travel_time[1][1]: must be >= 0");
  expectYamlError(one + "travel_time: [[0, 1], [1, x]]\n", "travel_time[1][1]: expected a number");
}

TEST(ProblemYaml, ErrorsCarryLineNumbers) {
  const std::string msg = osp::test::inputErrorMessage([] {
    parseProblemYaml("start: {x: 0, y: 0}\nspeed: 1\nobjects:\n  - id: a\n    reward: zero\n    viewpoints: []\n",
                     "f.yaml");
  });
  EXPECT_EQ(msg.rfind("f.yaml:5:", 0), 0u) << msg;
}

TEST(ProblemFile, ReadsExamplesAndRejectsUnknownExtensions) {
  for (const auto& entry : std::filesystem::directory_iterator(OSP_CONFIG_DIR "/examples")) {
    const SearchProblem p = readProblemFile(entry.path().string());
    EXPECT_GT(p.numObjects(), 0u) << entry.path();
    EXPECT_TRUE(p.budget.has_value()) << entry.path();
  }
  EXPECT_THROW(readProblemFile("problem.txt"), InputError);
  EXPECT_THROW(readProblemFile("/nonexistent/problem.yaml"), InputError);
}

TEST(Sop, ParsesSetsAsObjects) {
  const SearchProblem p = parseSop(kSop, "tiny.sop");
  EXPECT_EQ(p.name, "tiny");
  EXPECT_DOUBLE_EQ(*p.budget, 10.0);
  ASSERT_EQ(p.numObjects(), 2u);
  EXPECT_EQ(p.objects[0].id, "1");
  EXPECT_DOUBLE_EQ(p.objects[0].reward, 5.0);
  EXPECT_EQ(p.objects[0].viewpoints.size(), 2u);
  EXPECT_DOUBLE_EQ(p.travel(0, 1), 5.0);  // (0,0)-(3,4)
  EXPECT_DOUBLE_EQ(p.travel(0, 2), 2.0);  // ceil(1.414)
  EXPECT_DOUBLE_EQ(p.travel(2, 3), 2.0);  // ceil(1.803)
  EXPECT_DOUBLE_EQ(p.travel(0, 3), 3.0);  // ceil(2.5)
  EXPECT_EQ(p.observeTime(1), 0.0);
}

TEST(Sop, MalformedFilesNameTheProblem) {
  std::string s = kSop;
  expectSopError(std::string(kSop).replace(s.find("CEIL_2D"), 7, "GEO"), "EDGE_WEIGHT_TYPE");
  expectSopError(std::string(kSop).replace(s.find("TMAX: 10"), 8, "TMAX: x"), "TMAX: expected a number");
  expectSopError(std::string(kSop).replace(s.find("DIMENSION: 4"), 12, "DIMENSION: 5"), "DIMENSION");
  expectSopError(std::string(kSop).replace(s.find("SETS: 3"), 7, "SETS: 4"), "SETS");
  expectSopError(std::string(kSop).replace(s.find("0 0 1\n"), 6, "3 1 1\n"), "no set 0");
  expectSopError(std::string(kSop).replace(s.find("2 2 4"), 5, "2 2 9"), "node 9 has no coordinates");
  expectSopError(std::string(kSop).replace(s.find("3 1.0 1.0"), 9, "3 1.0"), "expected 'id x y'");
  expectSopError(std::string(kSop).replace(s.find("1 5 2 3"), 7, "1 -5 2 3"), "profit must be > 0");
  const std::string msg = osp::test::inputErrorMessage(
      [&] { parseSop(std::string(kSop).replace(s.find("3 1.0 1.0"), 9, "3 1.0 zz"), "bad.sop"); });
  EXPECT_EQ(msg.rfind("bad.sop:10:", 0), 0u) << msg;
  // issue 25: header errors said "line 0"; a cut last line passed as a smaller set.
  auto message = [&](const std::string& text) {
    return osp::test::inputErrorMessage([&] { parseSop(text, "bad.sop"); });
  };
  EXPECT_EQ(
      message(std::string(kSop).replace(s.find("DIMENSION: 4"), 12, "DIMENSION: 5")).rfind("bad.sop:3: DIMENSION", 0),
      0u);
  EXPECT_EQ(message(std::string(kSop).replace(s.find("TMAX: 10\n"), 9, "")).rfind("bad.sop: TMAX: missing", 0), 0u);
  EXPECT_EQ(message(std::string(kSop).replace(s.find("0 0 1\n"), 6, "3 1 1\n"))
                .rfind("bad.sop: GTSP_SET_SECTION: no set 0", 0),
            0u);
  const std::string cut = std::string(kSop).substr(0, s.size() - 3);  // "2 2 4\n" cut to "2 2"
  EXPECT_EQ(message(cut).rfind("bad.sop:15: the last line has no newline", 0), 0u) << message(cut);
}

TEST(BestKnownCsv, ReadsRowsAndNamesBadOnes) {
  const std::string header = "file,best_known,bc_upper_bound,bc_time_s,proven_optimal\n";
  const auto best = parseBestKnownCsv(header + "a.sop,264,,,0\nb.sop,13367.5,13400,12.5,1\r\n\n", "bk.csv");
  ASSERT_EQ(best.size(), 2u);
  EXPECT_EQ(best.at("a.sop").reward, 264.0);
  EXPECT_FALSE(best.at("a.sop").proven);
  EXPECT_EQ(best.at("b.sop").reward, 13367.5);
  EXPECT_TRUE(best.at("b.sop").proven);
  EXPECT_TRUE(osp::test::throwsInputError([&] { parseBestKnownCsv(header + "a.sop,264\n", "bk.csv"); },
                                          {"bk.csv:2:", "5 columns"}));
  EXPECT_TRUE(osp::test::throwsInputError([&] { parseBestKnownCsv(header + "a.sop,x,,,0\n", "bk.csv"); },
                                          {"bk.csv:2:", "best_known"}));
  EXPECT_TRUE(
      osp::test::throwsInputError([&] { parseBestKnownCsv(header + "a.sop,1,,,2\n", "bk.csv"); }, {"proven_optimal"}));
  EXPECT_TRUE(osp::test::throwsInputError([&] { readBestKnownCsv("/nonexistent/best_known.csv"); },
                                          {"/nonexistent/best_known.csv"}));
}

TEST(Sop, ReadsARealBenchmarkFile) {
  const std::string file = osp::test::sharedDir() + "/benchmarks/sop/instances/11berlin52_T40_p1.sop";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << "no " << file;
  const SearchProblem p = readSop(file);
  EXPECT_EQ(p.numObjects(), 11u);
  EXPECT_EQ(p.numViewpoints(), 51u);
  EXPECT_DOUBLE_EQ(*p.budget, 1616.0);
  EXPECT_TRUE(p.isSymmetric());
}

TEST(PlanJson, WritesTheDesignFields) {
  const SearchProblem p = parseProblemYaml(kSmall, "small.yaml");
  SolveOptions o;
  o.budget = 12.5;
  const SolveResult r = DpSolver().solve(p, o);
  const nlohmann::json j = planToJson(p, o, r);
  EXPECT_EQ(j["status"], "optimal");
  EXPECT_EQ(j["solver"], "dp");
  EXPECT_DOUBLE_EQ(j["budget"].get<double>(), 12.5);
  EXPECT_DOUBLE_EQ(j["reward"].get<double>(), r.reward);
  EXPECT_DOUBLE_EQ(j["mission_time"].get<double>(), r.mission_time);
  ASSERT_EQ(j["plan"].size(), r.plan.steps.size());
  EXPECT_EQ(j["objects"].get<std::size_t>(), r.plan.steps.size());
  ASSERT_FALSE(r.plan.steps.empty());
  double last_departure = 0.0;
  for (std::size_t k = 0; k < j["plan"].size(); ++k) {
    const auto& s = j["plan"][k];
    EXPECT_EQ(s["object"], p.objects[r.plan.steps[k].object].id);
    EXPECT_EQ(s["viewpoint"], r.plan.steps[k].viewpoint);
    EXPECT_GE(s["arrival"].get<double>(), last_departure);
    last_departure = s["departure"].get<double>();
  }
  EXPECT_LE(last_departure, r.mission_time);
  EXPECT_TRUE(j.contains("bound"));
  EXPECT_TRUE(j.contains("solve_time_s"));
  const std::string table = planToTable(p, o, r);
  EXPECT_NE(table.find("status optimal"), std::string::npos);
}

// ---------------------------------------------------------------- team problems (DESIGN.md 4)

namespace osp {
namespace {

const char* kTeamMatrix = R"(start: {x: 0, y: 0}
objects:
  - {id: a, viewpoints: [{x: 1, y: 0}]}
  - {id: b, reward: 2, viewpoints: [{x: 2, y: 0, observe_time: 1}]}
travel_time:
  - [0, 1, 2]
  - [3, 0, 4]
  - [5, 6, 0]
robots:
  - {id: first, budget: 10}
  - {id: second, budget: 7, start: {x: 9, y: 9}, travel_from_start: [7, 8], home: {x: 9, y: 9}, travel_to_home: [0.5, 0.25]}
)";

TEST(TeamYaml, MatrixRowsDefaultToNodeZeroOrComeFromTheRobot) {
  const TeamProblem t = parseTeamProblemYaml(kTeamMatrix, "t.yaml");
  ASSERT_EQ(t.numRobots(), 2u);
  EXPECT_EQ(t.robots[1].id, "second");
  EXPECT_EQ(t.robots[1].budget, 7.0);
  EXPECT_DOUBLE_EQ(t.travel(0, 0, 2), 2.0);  // node 0's row
  EXPECT_DOUBLE_EQ(t.travel(0, 2, 0), 5.0);
  EXPECT_DOUBLE_EQ(t.travel(1, 0, 2), 8.0);  // its own rows
  EXPECT_DOUBLE_EQ(t.travel(1, 2, 0), 0.25);
  EXPECT_DOUBLE_EQ(t.travel(1, 1, 2), 4.0);  // the shared matrix
  EXPECT_EQ(t.profiles.size(), 1u);
}

TEST(TeamYaml, EuclideanRobotsGetTheirSpeedsAndWithoutRobotsATeamOfOne) {
  const TeamProblem t = parseTeamProblemYaml(R"(speed: 1
start: {x: 0, y: 0}
objects: [{id: a, viewpoints: [{x: 3, y: 4}]}]
robots: [{id: slow, budget: 20}, {id: fast, budget: 20, speed: 2, home: {x: 3, y: 0}}, {id: other, budget: 1}]
)",
                                             "e.yaml");
  EXPECT_EQ(t.profiles.size(), 2u);  // speeds 1 and 2
  EXPECT_DOUBLE_EQ(t.travel(0, 0, 1), 5.0);
  EXPECT_DOUBLE_EQ(t.travel(1, 0, 1), 2.5);
  EXPECT_DOUBLE_EQ(t.travel(1, 1, 0), 2.0);
  const TeamProblem one = parseTeamProblemYaml(
      "speed: 1\nbudget: 9\nstart: {x: 0, y: 0}\nobjects: [{id: a, viewpoints: [{x: 3, y: 4}]}]\n", "o.yaml");
  ASSERT_EQ(one.numRobots(), 1u);
  EXPECT_EQ(one.robots[0].budget, 9.0);
  EXPECT_DOUBLE_EQ(one.travel(0, 1, 0), 5.0);
  // Every robot with its own start: the file needs none (a user's team file was refused).
  const TeamProblem own = parseTeamProblemYaml(R"(speed: 1
objects: [{id: a, viewpoints: [{x: 3, y: 4}]}]
robots: [{id: r, budget: 20, start: {x: 3, y: 0}}, {id: s, budget: 20, start: {x: 0, y: 4}}]
)",
                                               "s.yaml");
  EXPECT_DOUBLE_EQ(own.travel(0, 0, 1), 4.0);
  EXPECT_DOUBLE_EQ(own.travel(1, 0, 1), 3.0);
  EXPECT_TRUE(test::throwsInputError(
      [] { parseTeamProblemYaml("speed: 1\nobjects: []\nrobots: [{id: r, budget: 2}]\n", "n.yaml"); },
      {"start: missing"}));
}

TEST(TeamYaml, BadRobotsNameTheField) {
  const std::string head = "speed: 1\nstart: {x: 0, y: 0}\nobjects: [{id: a, viewpoints: [{x: 3, y: 4}]}]\n";
  auto bad = [&](const std::string& robots, const std::string& needle) {
    return test::throwsInputError([&] { parseTeamProblemYaml(head + robots, "b.yaml"); }, {needle});
  };
  EXPECT_TRUE(bad("robots: []\n", "b.yaml:4:9: robots: at least one robot is needed"));
  EXPECT_TRUE(bad("robots: [{id: r, budget: 1}, {id: r, budget: 1}]\n", "robots[1].id: duplicate robot id 'r'"));
  EXPECT_TRUE(bad("robots: [{budget: 1}]\n", "robots[0].id: missing"));
  EXPECT_TRUE(bad("robots: [{id: r}]\n", "robots[0].budget: missing"));
  EXPECT_TRUE(bad("robots: [{id: r, budget: -2}]\n", "robots[0].budget: must be >= 0"));
  EXPECT_TRUE(bad("robots: [{id: r, budget: 1, wheels: 4}]\n", "robots[0].wheels: unknown key"));
  EXPECT_TRUE(
      bad("robots: [{id: r, budget: 1, travel_to_home: [1]}]\n", "robots[0].travel_to_home: only with travel_time"));
  EXPECT_TRUE(bad("robots: [{id: r, budget: 1, motion_profile: p}, {id: s, budget: 1, speed: 3, motion_profile: p}]\n",
                  "robots[1].speed: robots of motion_profile 'p' must share one speed"));
  EXPECT_TRUE(bad("budget: 3\nrobots: [{id: r, budget: 1}]\n", "budget: with robots, each robot has its own budget"));
  std::string matrix = kTeamMatrix;
  matrix.replace(matrix.find("travel_from_start: [7, 8]"), 25, "travel_from_start: [7]");
  EXPECT_TRUE(test::throwsInputError([&] { parseTeamProblemYaml(matrix, "m.yaml"); },
                                     {"robots[1].travel_from_start: expected 2 entries (one per viewpoint), got 1"}));
  // A one-robot reader refuses a team instead of planning for its first robot.
  EXPECT_TRUE(test::throwsInputError([&] { parseProblemYaml(head + "robots: [{id: r, budget: 1}]\n", "t.yaml"); },
                                     {"robots: a team problem"}));
}

}  // namespace
}  // namespace osp
