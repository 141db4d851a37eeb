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
  // The count in three parts (docs/unique.md, "Counting by rows"): the arrangements at most
  // split_width wide in strips of their width; the wider ones at most split_height tall
  // transposed (in strips of their height, at least split_width + 1 rows long; the layout must
  // link North-South neighbours); those wider and taller than both by the search, which cuts
  // every branch whose bounding box cannot grow that big (ArrangementSearchOptions::least_width).
  // split_width 0: automatic (default_row_split), N or more: all in strips of their width.
  // split_height 0 or N: all the wider ones transposed, none searched (the default: counted
  // transposed, they are the cheap part, since they must be more than split_width rows long).
  int split_width = 0;
  int split_height = 0;
};

// The split_width the row count takes by default for N robots on this layout: (N + 3) / 2
// (measured on triangle16, triangle25 and the fixed polyplets of 11 and 12: docs/unique.md);
// N (no split) when the layout does not link North-South neighbours.
int default_row_split(const core::Layout& layout, std::size_t robots);

struct RowCountResult {
  std::uint64_t count = 0;                // connected all-static arrangements up to translation
  int split_width = 0, split_height = 0;  // the split used (RowCountOptions, resolved)
  std::vector<std::uint64_t> by_width;    // by_width[w], w <= split_width: those w columns wide
  std::vector<std::uint64_t> wide_by_height;  // wide_by_height[h], h <= split_height: those wider than split_width, h rows tall
  std::uint64_t wide_and_tall = 0;        // those wider than split_width and taller than split_height (the search's)
  std::uint64_t states = 0;               // row states found, over every strip
  std::uint64_t largest_layer = 0;        // most states reached with one robot count, in one strip
  std::uint64_t search_nodes = 0;         // the search's nodes, for the wide and tall ones
  double seconds = 0;
};

// Every connected arrangement of `robots` robots in which each robot's state lies in `statics`,
// counted up to translation (the search's fixed_count). InputError when row_count_unsupported
// says why not.
RowCountResult count_arrangements_by_rows(const core::Layout& layout, const StaticSet& statics, std::size_t robots,
                                          const RowCountOptions& options);

}  // namespace swarmform::unique
