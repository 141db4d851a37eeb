#include "report/run_directory.hpp"

#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "report/html_page.hpp"
#include "sim/runner/batch.hpp"
#include "support/input_error.hpp"

namespace swarmform::report {

using support::InputError;
using sim::parse_csv_line;
using sim::read_manifest;

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

bool is_run_directory(const fs::path& path) {
  std::error_code ec;
  return fs::is_directory(path, ec) && fs::exists(path / "manifest.json", ec);
}

json read_run_directory(const fs::path& dir) {
  json run;
  run["dir"] = dir.string();
  run["manifest"] = read_manifest(dir);
  run["summary"] = nullptr;
  if (fs::exists(dir / "summary.json")) {
    try {
      run["summary"] = json::parse(read_file(dir / "summary.json"));
    } catch (const json::exception& e) {
      throw InputError(fmt::format("{}: malformed summary.json ({})", (dir / "summary.json").string(), e.what()));
    }
  }
  json trials = {{"header", json::array()}, {"rows", json::array()}};
  std::ifstream csv(dir / "trials.csv");
  std::string line;
  if (csv && std::getline(csv, line)) {
    trials["header"] = parse_csv_line(line);
    const std::size_t columns = trials["header"].size();
    while (std::getline(csv, line)) {
      if (line.empty()) continue;
      auto cells = parse_csv_line(line);
      if (cells.size() != columns) continue;  // a row cut off by an interrupted batch
      trials["rows"].push_back(cells);
    }
  }
  run["trials"] = trials;
  json figures = json::array();
  for (const char* name : {"steps.svg", "times.svg", "trajectories.svg"})
    if (fs::exists(dir / name)) figures.push_back({{"file", name}, {"svg", inline_svg(read_file(dir / name))}});
  // Any other figures the simulators add, in name order.
  std::vector<std::string> others;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    if (e.path().extension() == ".svg" && n != "steps.svg" && n != "times.svg" && n != "trajectories.svg")
      others.push_back(n);
  }
  std::sort(others.begin(), others.end());
  for (const auto& n : others) figures.push_back({{"file", n}, {"svg", inline_svg(read_file(dir / n))}});
  run["figures"] = figures;
  std::size_t traces = 0;
  std::error_code ec;
  if (fs::is_directory(dir / "traces", ec))
    for (const auto& e : fs::directory_iterator(dir / "traces"))
      if (e.path().extension() == ".jsonl") ++traces;
  run["traces"] = traces;
  return run;
}

}  // namespace swarmform::report
