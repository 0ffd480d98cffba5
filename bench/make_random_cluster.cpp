// Writes the random-cluster SOP suite (issue 17, bench/README.randomcluster.md): for every Set 1
// instance of at most --max-nodes nodes (its T40 p1 file read for the coordinates), two random
// clusterings: seed 1 with p1 and seed 2 with p2, the T level rotating over 40/60/80 by instance
// (sorted by name) so that each level gets a third of the files. Deterministic: the same command
// writes the same bytes (random_cluster.h).
#include <CLI/CLI.hpp>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "random_cluster.h"

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  CLI::App app{"random-cluster SOP suite"};
  std::string shared = OSP_SHARED_DIR, out_dir;
  int max_nodes = 200, iterations = 10000;
  app.add_option("--shared", shared);
  app.add_option("--out", out_dir, "folder for the .sop files and index.csv")->required();
  app.add_option("--max-nodes", max_nodes);
  app.add_option("--gtsp-iterations", iterations, "local-search steps of the GTSP tour behind TMAX");
  CLI11_PARSE(app, argc, argv);

  std::vector<std::pair<std::string, fs::path>> bases;  // name -> its T40 p1 file
  for (const auto& e : fs::directory_iterator(shared + "/benchmarks/sop/instances")) {
    const std::string f = e.path().filename().string();
    const auto cut = f.find("_T40_p1.sop");
    if (cut != std::string::npos && cut + 11 == f.size()) bases.push_back({f.substr(0, cut), e.path()});
  }
  std::sort(bases.begin(), bases.end());
  fs::create_directories(out_dir);
  std::ofstream index(out_dir + "/index.csv");
  index << "file,nodes,sets,seed,t_percent,profit,gtsp_tour,tmax\n";
  const int levels[3] = {40, 60, 80};
  int i = 0, written = 0;
  for (const auto& [name, path] : bases) {
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    const auto base = osp::random_cluster::parseBase(text.str());
    if (static_cast<int>(base.coord_lines.size()) > max_nodes) continue;
    for (int seed = 1; seed <= 2; ++seed) {
      const int t = levels[(i + seed - 1) % 3], profit = seed;
      double tour = 0;
      const std::string sop = osp::random_cluster::makeFile(base, seed, t, profit, iterations, &tour);
      const std::string file =
          name + "_rc" + std::to_string(seed) + "_T" + std::to_string(t) + "_p" + std::to_string(profit) + ".sop";
      std::ofstream(out_dir + "/" + file) << sop;
      index << file << "," << base.coord_lines.size() << "," << base.num_sets << "," << seed << "," << t << ",p"
            << profit << "," << tour << "," << static_cast<long long>(std::floor(t * tour / 100.0 + 1e-9)) << "\n";
      std::cout << file << " tour " << tour << "\n" << std::flush;
      ++written;
    }
    ++i;
  }
  std::cout << written << " files in " << out_dir << "\n";
  return 0;
}
