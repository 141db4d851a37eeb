#pragma once
// Reading a trace (docs/trace-format.md): a grid trace (`swarmform grid --trace`: a header,
// one record per move, an end record) or a continuous trace (`swarmform sim --trace`: a
// header, one frame per interval, an end record). Grid traces are replayed and checked
// (each move starts where its robot stands, lands on an empty cell, and the final
// arrangement matches the end record), so the viewer never shows an inconsistent story.
#include <array>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/cell.hpp"
#include "core/state.hpp"

namespace swarmform {

struct GridMove {
  std::size_t robot = 0;
  Cell from, to;
  int action = -1;  // -1 when the record has none
};

struct ContinuousFrame {
  double t = 0;
  std::vector<std::array<double, 2>> pos;
  std::vector<int> acting;    // empty when the trace has none
  std::vector<State> state;   // empty when the trace has none
};

struct Trace {
  std::string source;
  std::string kind;           // "grid" or "continuous"
  nlohmann::json header;
  nlohmann::json end;         // the end record
  std::string outcome;        // end["end"]
  std::size_t robots = 0;
  // grid
  std::vector<Cell> start;
  std::vector<GridMove> moves;
  // continuous
  std::vector<ContinuousFrame> frames;

  // grid: the start plus one frame per move; continuous: the frame records.
  std::size_t frame_count() const { return kind == "grid" ? moves.size() + 1 : frames.size(); }
  // Robot cells at grid frame i (replaying the moves).
  std::vector<Cell> grid_positions(std::size_t frame) const;
};

// Parses trace text; every problem is an InputError "SOURCE:LINE: what is wrong".
Trace parse_trace(std::string_view text, const std::string& source);
Trace read_trace(const std::filesystem::path& path);

}  // namespace swarmform
