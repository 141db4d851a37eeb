#pragma once
// Counting the all-static arrangements row by row (docs/unique.md, "Counting by rows"): a
// transfer-matrix count, as polyomino and polygon counts are made, in place of visiting every
// arrangement. It gives the number only; the depth-first search (arrangement_search.hpp) lists
// arrangements. Exact: tests compare it with the search.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/layout.hpp"
#include "unique/static_set.hpp"

namespace swarmform::unique {

// Largest N the row count takes (its state packs a row of at most N cells into 28 bits).
inline constexpr std::size_t kRowCountMaxRobots = 28;

// Why the row count cannot take this layout or size ("" when it can): it needs a layout of reach
// 1 that links East-West neighbours (moore, vonneumann and their like), N <= kRowCountMaxRobots.
std::string row_count_unsupported(const core::Layout& layout, std::size_t robots);

struct RowCountOptions {
  int threads = 1;
  bool progress = false;  // progress on stderr (support/progress.hpp)
  // How the arrangements are shared out (docs/unique.md, "Counting by rows"). split_width 0 (the
  // default): each in the orientation of its shorter side, the ones at least as tall as wide in
  // strips of their width, at least that many rows long, and the wider ones transposed, in
  // strips of their height, at least one row longer than that. split_width S > 0: in three
  // parts, the arrangements at most S wide in strips of their width; the wider ones at most
  // split_height tall transposed (in strips of their height, at least S + 1 rows long); those
  // wider and taller than both by the search, which cuts every branch whose bounding box cannot
  // grow that big (ArrangementSearchOptions::least_width). S = N or more: all in strips of
  // their width. split_height 0 or N: all the wider ones transposed, none searched. Counting
  // transposed needs a layout that links North-South neighbours; without one the default is
  // everything in strips of its width.
  int split_width = 0;
  int split_height = 0;
  // > 0: stop after this many seconds (each strip at its next robot count); the result is then
  // incomplete and counts only the strips finished, a lower bound.
  double max_seconds = 0;
  // Also count the arrangements that a half turn maps onto themselves (RowCountResult::
  // half_turn_symmetric), for the classes under turns (docs/unique.md, "Without North, by
  // rows"). The layout and the static set must be closed under half turns (InputError).
  // Not with a split that leaves arrangements to the search (split_width S, split_height < N).
  bool half_turns = false;
  // By the shorter side, when the layout and the static set are closed under quarter turns: the
  // arrangements wider than tall are counted as the turns of those taller than wide (the same
  // numbers, the transposed strips not run). False only to compare (tests, benchmarks).
  bool turn_symmetry = true;
};

struct RowCountResult {
  std::uint64_t count = 0;                // connected all-static arrangements up to translation
  // By the shorter side (split_width 0 asked for on a layout that can transpose): then split_width
  // and split_height are 0, by_width[w] counts those w wide and at least w tall, and
  // wide_by_height[h] those h tall and wider than h.
  bool shorter_side = false;
  int split_width = 0, split_height = 0;  // the split used (RowCountOptions, resolved)
  std::vector<std::uint64_t> by_width;    // by_width[w], w <= split_width: those w columns wide
  std::vector<std::uint64_t> wide_by_height;  // wide_by_height[h], h <= split_height: those wider than split_width, h rows tall
  std::uint64_t wide_and_tall = 0;        // those wider than split_width and taller than split_height (the search's)
  std::uint64_t states = 0;               // row states found, over every strip
  std::uint64_t largest_layer = 0;        // most states reached with one robot count, in one strip
  std::uint64_t search_nodes = 0;         // the search's nodes, for the wide and tall ones
  // half_turns: those of `count` that a half turn maps onto themselves (up to translation).
  std::uint64_t half_turn_symmetric = 0;
  double seconds = 0;
  bool complete = true;                   // false: stopped by max_seconds, count is a lower bound
};

// Every connected arrangement of `robots` robots in which each robot's state lies in `statics`,
// counted up to translation (the search's fixed_count). InputError when row_count_unsupported
// says why not.
RowCountResult count_arrangements_by_rows(const core::Layout& layout, const StaticSet& statics, std::size_t robots,
                                          const RowCountOptions& options);

}  // namespace swarmform::unique
