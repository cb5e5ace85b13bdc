// urplan bench: the plots through gnuplot, and their data (src/app/bench_suite.h).
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>

#include "src/app/bench_suite.h"
#include "src/platform/atomic_file.h"

namespace urplan {

namespace fs = std::filesystem;

std::string Plots(const std::string& out, const std::vector<RunRecord>& records,
                  const nlohmann::ordered_json& results, const std::vector<std::string>& problems,
                  const std::vector<std::string>& planners) {
  const fs::path dir = fs::path(out) / "plots";
  CreateFolder(dir.string());
  // Data: a column per planner, a row per problem; and every run's time.
  std::map<std::string, std::map<std::string, nlohmann::ordered_json>> by;
  for (const auto& r : results)
    by[r["problem"].get<std::string>()][r["planner"].get<std::string>()] = r;
  auto table = [&](const char* key, double scale) {
    std::ostringstream t;
    t << "problem";
    for (const auto& planner : planners) t << "\t" << planner;
    t << "\n";
    for (const auto& p : problems) {
      t << ShortName(p);
      for (const auto& planner : planners) t << "\t" << scale * by[p][planner][key].get<double>();
      t << "\n";
    }
    return t.str();
  };
  WriteFileAtomically((dir / "success.tsv").string(), table("success_rate", 100.0));
  WriteFileAtomically((dir / "length.tsv").string(), table("median_length", 1.0));
  std::ostringstream times;
  int column = 0;
  for (const auto& p : problems) {
    for (const auto& planner : planners) {
      ++column;
      for (const RunRecord& r : records) {
        if (r.problem == p && r.planner == planner) {
          times << column << "\t" << std::max(r.stats.total_ms, 1e-3) << "\n";
        }
      }
    }
  }
  WriteFileAtomically((dir / "times.tsv").string(), times.str());
  std::ostringstream labels;
  column = 0;
  std::size_t longest = 0;
  for (const auto& p : problems) {
    for (const auto& planner : planners) {
      labels << (column ? ", " : "");
      ++column;
      const std::string label = ShortName(p) + " / " + planner;
      longest = std::max(longest, label.size());
      labels << "\"" << label << "\" " << column;
    }
  }
  // times.png: a column of 24 px per problem and planner (1400 px at least), its labels upright
  // under their columns, the bottom margin as tall as the longest label (0.6 character widths a
  // character at the tics' smaller font), so that none is cut off.
  const std::string times_width = std::to_string(std::max(1400, 200 + 24 * column));
  const std::string times_bottom = std::to_string(3 + static_cast<int>(0.6 * longest));
  const std::string n = std::to_string(planners.size() + 1);
  const std::string gp =
      "set terminal pngcairo size 1400,700 font ',10' noenhanced\n"
      "set datafile separator '\\t'\n"
      "set style data histogram\nset style histogram clustered gap 1\nset style fill solid 0.8\n"
      "set key outside right\nset xtics rotate by -30\nset grid ytics\n"
      "set output 'success.png'\nset title 'Success rate'\nset ylabel '%'\nset yrange [0:105]\n"
      "plot for [i=2:" +
      n +
      "] 'success.tsv' using i:xtic(1) title columnheader(i)\n"
      "set output 'length.png'\nset title 'Median path length after post-processing'\n"
      "set ylabel 'rad (joint space)'\nset yrange [0:*]\n"
      "plot for [i=2:" +
      n +
      "] 'length.tsv' using i:xtic(1) title columnheader(i)\n"
      "set terminal pngcairo size " +
      times_width +
      ",800 font ',10' noenhanced\n"
      "set output 'times.png'\nset title 'Planning time per run (whole call)'\nunset key\n"
      "set style data points\nset logscale y\nset ylabel 'ms'\nset yrange [*:*]\n"
      "set bmargin " +
      times_bottom + "\nset rmargin 4\nset xrange [0.5:" + std::to_string(column) +
      ".5]\n"
      "set xtics (" +
      labels.str() +
      ") rotate by 90 right font ',8'\n"
      "plot 'times.tsv' using ($1 + 0.3 * (rand(0) - 0.5)):2 with points pt 7 ps 0.5\n";
  WriteFileAtomically((dir / "plots.gp").string(), gp);
  if (system("command -v gnuplot >/dev/null 2>&1") != 0) {
    return "gnuplot is not installed (sudo apt-get install gnuplot-nox): plots/plots.gp and its "
           "data are written, not the PNGs";
  }
  const std::string command = "cd '" + dir.string() + "' && gnuplot plots.gp";
  if (system(command.c_str()) != 0) return "gnuplot failed on plots.gp";
  return "";
}

}  // namespace urplan
