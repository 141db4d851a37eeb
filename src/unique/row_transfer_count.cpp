#include "unique/row_transfer_count.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <chrono>
#include <cstring>
#include <functional>
#include <mutex>
#include <thread>

#include <fmt/format.h>

#include "core/rotation.hpp"
#include "support/input_error.hpp"
#include "support/progress.hpp"
#include "unique/arrangement_search.hpp"
#include "unique/cap_bound.hpp"

namespace swarmform::unique {

namespace {

// Rows are bit masks, bit j = column j of a strip `width` columns wide, rows taken North to
// South. A row state is what the rows still to come can depend on (docs/unique.md, "Counting by
// rows"): the last two rows (the one before last is needed for the states of the last one's
// robots), which robots of the last row are already joined through the rows above, and whether
// the strip's two walls have been touched. How many robots are placed is not part of it: the
// states form one graph whatever the count, and the count is carried along it.
constexpr int kRowBits = 28;
constexpr int kWallShift = 2 * kRowBits;
constexpr int kHeightShift = kWallShift + 2;  // rows so far, up to the strip's least height (5 bits)
constexpr std::uint64_t kRowMask = (std::uint64_t{1} << kRowBits) - 1;
constexpr int kMaxRuns = 14;  // runs of a row of <= 28 cells; 4 bits of label each

struct RowKey {
  std::uint64_t rows = 0;    // previous | last << 28 | walls << 56 | min(rows so far, least height) << 58
  std::uint64_t labels = 0;  // component label (0..13) of each run of the last row, 4 bits each
  friend bool operator==(const RowKey&, const RowKey&) = default;
};
struct RowKeyHash {
  std::size_t operator()(const RowKey& k) const {
    std::uint64_t h = k.rows * 0x9e3779b97f4a7c15ULL ^ (k.labels + 0x632be59bd9b4e019ULL) * 0xff51afd7ed558ccdULL;
    return static_cast<std::size_t>(h ^ (h >> 29));
  }
};
// The ids themselves: a layer's states are a spread subset of ids handed out in order, so they
// seldom collide, and the layer's pass then reads the states and their edges in about the
// order they were made (12 % faster than a mixing hash on triangle25 alt3, width 11).
struct IdHash {
  std::size_t operator()(std::uint32_t id) const { return id; }
};

// Open addressing with linear probing; `free` is a key that never occurs.
template <class Key, class Value, class Hash>
class FlatMap {
 public:
  explicit FlatMap(Key free) : free_(free) {}
  std::size_t size() const { return size_; }
  // The value of `key`, value-initialised when new (then `fresh`); valid until the next insert.
  Value& at(const Key& key, bool& fresh) {
    if ((size_ + 1) * 2 > slots_.size()) grow();
    std::size_t i = Hash{}(key) & (slots_.size() - 1);
    while (true) {
      Slot& s = slots_[i];
      if (s.key == free_) {
        s.key = key;
        s.value = Value{};
        ++size_;
        fresh = true;
        return s.value;
      }
      if (s.key == key) {
        fresh = false;
        return s.value;
      }
      i = (i + 1) & (slots_.size() - 1);
    }
  }
  // Starts loading the slot where `key` would be looked up first (the tables are far larger
  // than the caches: a lookup's time is mostly the wait for its slot).
  void prefetch(const Key& key) const {
    if (!slots_.empty()) __builtin_prefetch(&slots_[Hash{}(key) & (slots_.size() - 1)]);
  }
  template <class F>
  void for_each(F&& f) const {
    for (const auto& s : slots_)
      if (!(s.key == free_)) f(s.key, s.value);
  }
  void release() {
    std::vector<Slot>().swap(slots_);
    size_ = 0;
  }

 private:
  struct Slot {
    Key key;
    Value value;
  };
  void grow() {
    std::vector<Slot> old = std::move(slots_);
    slots_.assign(std::max<std::size_t>(64, old.size() * 2), Slot{free_, Value{}});
    size_ = 0;
    bool fresh = false;
    for (const auto& s : old)
      if (!(s.key == free_)) at(s.key, fresh) = s.value;
  }
  Key free_;
  std::vector<Slot> slots_;
  std::size_t size_ = 0;
};

// The three cells of row `r` around column c (bit 0: c - 1, bit 1: c, bit 2: c + 1).
inline unsigned window3(std::uint64_t r, int c) { return static_cast<unsigned>(((r << 1) >> c) & 7u); }

// The lookahead bound (docs/unique.md, "Counting by rows"): the fewest robots in the next two
// rows below a row x that make every robot of x and of the first of them static (the second
// one's robots able to be), ignoring links and walls. Found by a pass over the columns whose
// state is the cells of the two rows at the two columns before: state a1 a2 b1 b2 (cells of
// rows 1 and 2 at columns m - 1 and m) is index b1 | b2 << 1 | a1 << 2 | a2 << 3. The fewest
// robots of the 16 states are 16 bytes, advanced by a few vector operations per column.
using LookBytes = std::uint8_t __attribute__((vector_size(16)));
struct Look {
  LookBytes v;
};
constexpr std::uint8_t kLookNone = 192;  // no way; stays >= 192 and < 256 after the adds

struct LookTables {
  // blocked[context][choice]: kLookNone where the choice (the two rows' cells at column m + 1,
  // bit r - 1: row r) would leave a robot at column m unstatic, else 0; context: the row above
  // x and x at m - 1 .. m + 1.
  std::array<std::array<LookBytes, 4>, 64> blocked{};
};

// Transposed, the strip runs over the arrangements mirrored in the NW-SE diagonal: a cell at
// offset (dx, dy) of the strip is at (-dy, -dx) of the arrangement (rows become columns, West
// to East becoming North to South).
core::Offset oriented(core::Offset o, bool transposed) { return transposed ? core::Offset{-o.y, -o.x} : o; }

// What the layout and the static set say about a 3 x 3 window, indexed by
// up3 | west << 3 | east << 4 | down3 << 5 (up3, down3 as window3, West to East).
struct WindowTables {
  std::array<bool, 256> is_static{};    // the centre robot's state is static
  std::array<bool, 32> can_be_static{};  // some row below makes it static (index without down3)
  std::array<std::uint8_t, 32> rows_below{};  // the rows below (down3 values, as bits) that make it static
  std::array<bool, 3> links_down{};     // a robot links the robot below it at column offset d - 1
  // The layout and the static set are the same mirrored East-West: a state and its mirror image
  // have the same completions (walls swapped), so they are counted as one.
  bool mirror_symmetric = false;
  LookTables look;
};

LookTables look_tables(const WindowTables& t) {
  LookTables lt;
  for (unsigned ctx = 0; ctx < 64; ++ctx)
    for (int st = 0; st < 16; ++st)
      for (int ch = 0; ch < 4; ++ch) {
        // window[r]: row r's cells at m - 1, m, m + 1 (r = 0: the row above x, 1: x, 2 and 3:
        // the two rows below)
        std::array<unsigned, 4> window{ctx & 7u, ctx >> 3 & 7u};
        for (int r = 0; r < 2; ++r)
          window[r + 2] = static_cast<unsigned>((st >> (r + 2) & 1) | (st >> r & 1) << 1 | (ch >> r & 1) << 2);
        bool ok = true;
        for (int r = 1; r <= 3 && ok; ++r) {
          if (!(window[r] >> 1 & 1u)) continue;
          const unsigned index = window[r - 1] | (window[r] & 1u) << 3 | (window[r] >> 2 & 1u) << 4;
          ok = r <= 2 ? t.is_static[index | window[r + 1] << 5] : t.can_be_static[index];
        }
        if (!ok) lt.blocked[ctx][ch][st] = kLookNone;
      }
  return lt;
}

// The lookahead past column m of x (context: the row above x and x at m - 1 .. m + 1):
// the robots at column m checked, the two rows' cells at m + 1 chosen (none when m + 1 is
// past the strip's East wall: `last`).
Look advance_look(const LookTables& lt, const Look& cur, unsigned context, bool last) {
  const auto& blocked = lt.blocked[context];
  const LookBytes none = LookBytes{} + kLookNone;
  std::array<LookBytes, 4> by_choice;
  for (int ch = 0; ch < 4; ++ch) {
    if (last && ch > 0) {
      by_choice[ch] = none;
      continue;
    }
    LookBytes m = cur.v > blocked[ch] ? cur.v : blocked[ch];
    // The fewest over a1 a2 (the index's high bits): bytes 0..3 by b1 b2.
    LookBytes h = __builtin_shufflevector(m, m, 8, 9, 10, 11, 12, 13, 14, 15, 8, 9, 10, 11, 12, 13, 14, 15);
    m = m < h ? m : h;
    h = __builtin_shufflevector(m, m, 4, 5, 6, 7, 4, 5, 6, 7, 4, 5, 6, 7, 4, 5, 6, 7);
    m = m < h ? m : h;
    by_choice[ch] = m + static_cast<std::uint8_t>((ch & 1) + (ch >> 1));  // a library call as std::popcount
  }
  // The new state of choice c from b1 b2 = j is c | j << 2: byte 4j + c is by_choice[c][j].
  const LookBytes p01 = __builtin_shufflevector(by_choice[0], by_choice[1], 0, 16, 1, 17, 2, 18, 3, 19, 0, 16, 1,
                                                17, 2, 18, 3, 19);
  const LookBytes p23 = __builtin_shufflevector(by_choice[2], by_choice[3], 0, 16, 1, 17, 2, 18, 3, 19, 0, 16, 1,
                                                17, 2, 18, 3, 19);
  const LookBytes next =
      __builtin_shufflevector(p01, p23, 0, 1, 16, 17, 2, 3, 18, 19, 4, 5, 20, 21, 6, 7, 22, 23);
  return Look{next < none ? next : none};
}

// The fewest robots over every state.
int look_min(const Look& l) {
  LookBytes m = l.v;
  LookBytes h = __builtin_shufflevector(m, m, 8, 9, 10, 11, 12, 13, 14, 15, 8, 9, 10, 11, 12, 13, 14, 15);
  m = m < h ? m : h;
  h = __builtin_shufflevector(m, m, 4, 5, 6, 7, 4, 5, 6, 7, 4, 5, 6, 7, 4, 5, 6, 7);
  m = m < h ? m : h;
  // The last four bytes as two 16-bit lanes, then one word: GCC builds the narrower byte
  // shuffles byte by byte on the stack, and the vector load of those bytes then waits for the
  // stores (measured: 9 % of the count).
  using Pairs = std::uint16_t __attribute__((vector_size(16)));
  Pairs p = reinterpret_cast<Pairs>(m);
  const Pairs lo = p & 0xff, hi = p >> 8;
  p = lo < hi ? lo : hi;
  std::uint32_t w = 0;
  std::memcpy(&w, &p, sizeof w);
  return static_cast<int>(std::min(w & 0xffffu, w >> 16));
}

// The lookahead before column 0 is checked: the cells west of the strip are empty, those of
// column 0 chosen.
Look look_start() {
  Look l{LookBytes{} + kLookNone};
  for (int ch = 0; ch < 4; ++ch) l.v[ch] = static_cast<std::uint8_t>(std::popcount(static_cast<unsigned>(ch)));
  return l;
}

WindowTables window_tables(const core::Layout& layout, const StaticSet& statics, bool transposed) {
  WindowTables t;
  for (unsigned w = 0; w < 256; ++w) {
    core::State s = 0;
    auto put = [&](int dx, int dy) {
      const int link = layout.link_of(oriented({dx, dy}, transposed));
      if (link >= 0) s |= layout.bit(link);
    };
    for (int k = 0; k < 3; ++k) {
      if (w >> k & 1u) put(k - 1, 1);
      if (w >> (5 + k) & 1u) put(k - 1, -1);
    }
    if (w >> 3 & 1u) put(-1, 0);
    if (w >> 4 & 1u) put(1, 0);
    t.is_static[w] = statics.contains(s);
    if (t.is_static[w]) {
      t.can_be_static[w & 31u] = true;
      t.rows_below[w & 31u] |= static_cast<std::uint8_t>(1u << (w >> 5));
    }
  }
  for (int d = -1; d <= 1; ++d) t.links_down[d + 1] = layout.linked({0, 0}, oriented({d, -1}, transposed));
  t.mirror_symmetric = true;
  for (const core::Offset o : layout.offsets()) {
    const core::Offset m = transposed ? core::Offset{o.x, -o.y} : core::Offset{-o.x, o.y};
    if (!layout.contains(m)) t.mirror_symmetric = false;
  }
  if (t.mirror_symmetric) {
    for (unsigned w = 0; w < 256; ++w) {
      // West and East swapped: the bits of each row of three reversed, and west with east.
      auto flip3 = [](unsigned r) { return (r & 1u) << 2 | (r & 2u) | (r >> 2 & 1u); };
      const unsigned m = flip3(w & 7u) | (w >> 4 & 1u) << 3 | (w >> 3 & 1u) << 4 | flip3(w >> 5 & 7u) << 5;
      if (t.is_static[w] != t.is_static[m]) t.mirror_symmetric = false;
    }
  }
  t.look = look_tables(t);
  return t;
}

// Four ints in one vector register (the cover of the row below, StripCount::advance).
using Quad = int __attribute__((vector_size(16)));
constexpr Quad lanes(int i) { return Quad{-(i & 1), -(i >> 1 & 1), -(i >> 2 & 1), -(i >> 3 & 1)}; }
// Lane b all ones when bit b of the index is set.
constexpr std::array<Quad, 16> kLanes{lanes(0), lanes(1), lanes(2),  lanes(3),  lanes(4),  lanes(5),  lanes(6),  lanes(7),
                                      lanes(8), lanes(9), lanes(10), lanes(11), lanes(12), lanes(13), lanes(14), lanes(15)};

struct Runs {
  int n = 0;
  std::array<int, kMaxRuns> first{}, last{};
};

// Columns first .. last as bits.
inline std::uint64_t run_mask(int first, int last) {
  return ((std::uint64_t{2} << last) - 1) & ~((std::uint64_t{1} << first) - 1);
}

Runs runs_of(std::uint64_t row) {
  Runs r;
  int c = 0;
  while (row >> c) {
    c += std::countr_zero(row >> c);
    const int len = std::countr_one(row >> c);
    r.first[r.n] = c;
    r.last[r.n] = c + len - 1;
    ++r.n;
    c += len;
  }
  return r;
}

// One strip width: every arrangement whose bounding box is exactly `width` columns wide, its
// top row the strip's first. The row states are found as they are reached; the ways to reach
// each with k robots are carried in order of k (every row below the top adds a robot).
class StripCount {
 public:
  // Arrangements of at least `least_height` rows only (1: all).
  // cap: the fewest robots that close off one robot (smallest_cap, cap_bound.hpp).
  // half_turns: also count the arrangements that a half turn maps onto themselves (Extra); the
  // static set must then be closed under half turns. squares: also count those exactly
  // least_height tall (Extra; the rows so far are then kept up to least_height + 1).
  StripCount(const WindowTables& tables, int width, int least_height, int robots, int cap, bool half_turns = false,
             bool squares = false)
      : t_(tables),
        width_(width),
        least_height_(least_height),
        height_cap_(squares ? least_height + 1 : least_height),
        robots_(robots),
        cap_(cap),
        half_turns_(half_turns),
        index_(RowKey{~std::uint64_t{0}, 0}) {}

  // What a run found besides its count (run's `extra`): with half_turns, the arrangements a half
  // turn keeps; with squares, those exactly least_height tall, and the half-turn ones among them.
  struct Extra {
    std::uint64_t half_turn = 0, squares = 0, half_turn_squares = 0;
  };

  // `layer_done(k, states)`, when given, is called after the states reached with k robots; when
  // it returns false the strip stops there (its arrangements are then not counted: they are
  // all found at the last layer) and run returns 0.
  // `extra`, when given, gets the Extra counts (zeros when the strip stops).
  std::uint64_t run(std::uint64_t& states, std::uint64_t& largest,
                    const std::function<bool(int, std::size_t)>& layer_done = {}, Extra* extra = nullptr) {
    Extra more;
    std::vector<FlatMap<std::uint32_t, std::uint64_t, IdHash>> ways(
        static_cast<std::size_t>(robots_) + 1, FlatMap<std::uint32_t, std::uint64_t, IdHash>(~std::uint32_t{0}));
    bool fresh = false;
    ways[0].at(node_of(RowKey{0, 0}, 0).id, fresh) = 1;  // nothing placed: the next row is the top row
    std::uint64_t found = 0;
    for (int k = 0; k <= robots_; ++k) {
      largest = std::max<std::uint64_t>(largest, ways[static_cast<std::size_t>(k)].size());
      ways[static_cast<std::size_t>(k)].for_each([&](std::uint32_t id, std::uint64_t w) {
        if (nodes_[id].first_succ == kNotExpanded) expand(id, k);
        if (half_turns_) half_turn_ways(nodes_[id], k, w, more);
        if (k == robots_) {
          if (nodes_[id].can_end) {
            found += w;
            if (height_cap_ > least_height_ && height_of(nodes_[id].key) == least_height_) more.squares += w;
          }
          return;
        }
        const Node& node = nodes_[id];
        for (std::uint32_t e = node.first_succ; e < node.end_succ; ++e)
          if (k + succ_cost_[e] <= robots_) ways[static_cast<std::size_t>(k + succ_weight_[e])].prefetch(succ_[e]);
        for (std::uint32_t e = node.first_succ; e < node.end_succ; ++e)
          if (k + succ_cost_[e] <= robots_) ways[static_cast<std::size_t>(k + succ_weight_[e])].at(succ_[e], fresh) += w;
      });
      ways[static_cast<std::size_t>(k)].release();
      if (layer_done && !layer_done(k, nodes_.size())) {
        states += nodes_.size();
        if (extra) *extra = Extra{};
        return 0;
      }
    }
    states += nodes_.size();
    if (extra) *extra = more;
    return found;
  }

 private:
  static constexpr std::uint32_t kNotExpanded = ~std::uint32_t{0};
  struct Node {
    RowKey key;
    std::uint32_t first_succ = kNotExpanded, end_succ = 0;
    bool can_end = false;    // the arrangement may end with this state's last row
    // half_turns: the kinds of middle this state can be (kMiddleRow, kMiddleBetween, and the
    // same when the arrangement is then exactly least_height tall) and the robots of its last row.
    std::uint8_t middles = 0, last_robots = 0;
  };
  static constexpr std::uint8_t kMiddleRow = 1, kMiddleBetween = 2, kSquareRow = 4, kSquareBetween = 8;
  static int height_of(const RowKey& k) { return static_cast<int>(k.rows >> kHeightShift); }
  // A state's id and the robots still needed below it, at least (robots_still_needed), kept in
  // the index: an edge's cost is known without loading its state.
  struct Indexed {
    std::uint32_t id = 0;
    std::uint8_t need = 0;
  };

  Indexed node_of(const RowKey& key, int need) {
    bool fresh = false;
    Indexed& at = index_.at(key, fresh);
    if (fresh) {
      at = Indexed{static_cast<std::uint32_t>(nodes_.size()), static_cast<std::uint8_t>(need)};
      Node node;
      node.key = key;
      nodes_.push_back(node);
    }
    return at;
  }

  // Finds every next row X that keeps every robot of the last row static, and every robot of X
  // able to be static, with at most robots_ - placed robots (placed: the fewest this state is
  // reached with, the first time it is expanded), and the state each leads to.
  void expand(std::uint32_t id, int placed) {
    const RowKey k = nodes_[id].key;
    prev_ = k.rows & kRowMask;
    last_ = (k.rows >> kRowBits) & kRowMask;
    walls_ = static_cast<unsigned>(k.rows >> kWallShift) & 3u;
    height_ = static_cast<int>(k.rows >> kHeightShift);
    rows_after_ = std::max(0, least_height_ - height_ - 1);
    top_ = last_ == 0;
    placed_ = placed;
    runs_ = runs_of(last_);
    reach_.fill(0);
    labels_ = 0;
    const std::uint64_t strip = (std::uint64_t{1} << width_) - 1;
    for (int i = 0; i < runs_.n; ++i) {
      const int label = static_cast<int>((k.labels >> (4 * i)) & 15u);
      labels_ = std::max(labels_, label + 1);
      const std::uint64_t run = run_mask(runs_.first[i], runs_.last[i]);
      // The cells of the next row that a robot of this run links: at column offset d below it.
      std::uint64_t& r = reach_[static_cast<std::size_t>(label)];
      if (t_.links_down[0]) r |= run >> 1;
      if (t_.links_down[1]) r |= run;
      if (t_.links_down[2]) r |= (run << 1) & strip;
    }
    can_end_ = false;
    const auto first = static_cast<std::uint32_t>(succ_.size());
    suffix_table();
    choose(0, 0, 0, kCoverStart, kLookStartState, 0);
    // The next states are looked up together, their slots loaded first.
    for (const Pending& p : pending_) index_.prefetch(p.key);
    for (const Pending& p : pending_) {
      const Indexed to = node_of(p.key, p.need);
      succ_.push_back(to.id);
      succ_weight_.push_back(p.added);
      succ_cost_.push_back(static_cast<std::uint8_t>(p.added + to.need));
    }
    pending_.clear();
    Node& node = nodes_[id];
    node.first_succ = first;
    node.end_succ = static_cast<std::uint32_t>(succ_.size());
    node.can_end = can_end_;
    if (half_turns_) {
      node.middles = half_turn_middles(k);
      node.last_robots = static_cast<std::uint8_t>(std::popcount(last_));
    }
  }

  // Half turns (docs/unique.md, "Without North, by rows"). An arrangement that a half turn
  // maps onto itself turns about the centre of its bounding box, the strip's centre: column c
  // goes to width - 1 - c and the rows are taken in reverse order. Its rows down to the middle
  // are a path of row states like any other (the bounds only drop what no arrangement of N
  // robots completes), and the rest is that path turned. The middle is a row (an odd number of
  // rows: this state's last row, its own turn, with the turn of the row before it below it)
  // or between two rows (an even number: below this state's last row comes that row turned).
  // The ways to reach such a state with k robots are arrangements of 2k - m robots (m in the
  // middle row) or 2k robots.
  void half_turn_ways(const Node& node, int k, std::uint64_t ways, Extra& more) const {
    if ((node.middles & kMiddleRow) && 2 * k - node.last_robots == robots_) {
      more.half_turn += ways;
      if (node.middles & kSquareRow) more.half_turn_squares += ways;
    }
    if ((node.middles & kMiddleBetween) && 2 * k == robots_) {
      more.half_turn += ways;
      if (node.middles & kSquareBetween) more.half_turn_squares += ways;
    }
  }

  // The middles this state (being expanded: prev_, last_, runs_, reach_) can be: the robots of
  // the middle rows static, the whole arrangement one piece (each piece of the rows so far meets
  // the last row; the turned rows' pieces are those turned), its bounding box the strip (the
  // rows so far touch a wall: the turned rows touch the other one) and at least the least height.
  std::uint8_t half_turn_middles(const RowKey& k) const {
    if (top_ || walls_ == 0) return 0;
    std::array<int, kMaxRuns> run_label{};
    std::array<int, kRowBits> run_at{};  // the run of the last row at each of its robots' columns
    for (int i = 0; i < runs_.n; ++i) {
      run_label[i] = static_cast<int>((k.labels >> (4 * i)) & 15u);
      for (int c = runs_.first[i]; c <= runs_.last[i]; ++c) run_at[c] = i;
    }
    // Union-find over the pieces of the rows so far (0 .. labels_ - 1) and their turns (labels_ + l).
    std::array<int, 2 * kMaxRuns> parent;
    const auto find = [&](int a) {
      while (parent[a] != a) a = parent[a] = parent[parent[a]];
      return a;
    };
    const auto one_piece = [&](auto&& join) {
      for (int i = 0; i < 2 * labels_; ++i) parent[i] = i;
      join([&](int a, int b) { parent[find(a)] = find(b); });
      for (int i = 1; i < 2 * labels_; ++i)
        if (find(i) != find(0)) return false;
      return true;
    };
    const bool tall = height_ >= least_height_;  // the rows so far alone reach the least height
    // Exactly least_height tall in all (counted with squares only; the rows so far are then
    // exact up to least_height).
    const bool squares = height_cap_ > least_height_;
    std::uint8_t kinds = 0;
    // The middle row: it is its own turn; each run is in a piece of the rows above and, turned,
    // in the turn of the piece its turned run is in.
    if ((tall || 2 * height_ - 1 >= least_height_) && reverse_columns(last_) == last_) {
      const std::uint64_t below = reverse_columns(prev_);
      bool ok = true;
      for (std::uint64_t r = last_; r && ok; r &= r - 1)
        ok = t_.is_static[around_last(std::countr_zero(r)) | window3(below, std::countr_zero(r)) << 5];
      if (ok && one_piece([&](auto&& unite) {
            for (int i = 0; i < runs_.n; ++i)
              unite(run_label[i], labels_ + run_label[runs_.n - 1 - i]);
          }))
        kinds |= kMiddleRow | (squares && 2 * height_ - 1 == least_height_ ? kSquareRow : 0);
    }
    // Between rows: below the last row comes its turn, whose robot at column c is the turn of the
    // last row's robot at width - 1 - c.
    if (tall || 2 * height_ >= least_height_) {
      const std::uint64_t below = reverse_columns(last_);
      bool ok = true;
      for (std::uint64_t r = last_; r && ok; r &= r - 1)
        ok = t_.is_static[around_last(std::countr_zero(r)) | window3(below, std::countr_zero(r)) << 5];
      if (ok && one_piece([&](auto&& unite) {
            for (int l = 0; l < labels_; ++l)
              for (std::uint64_t hits = below & reach_[l]; hits; hits &= hits - 1)
                unite(l, labels_ + run_label[run_at[width_ - 1 - std::countr_zero(hits)]]);
          }))
        kinds |= kMiddleBetween | (squares && 2 * height_ == least_height_ ? kSquareBetween : 0);
    }
    return kinds;
  }

  // The strip's columns in reverse order (rows < 2^32).
  std::uint64_t reverse_columns(std::uint64_t r) const {
    auto v = static_cast<std::uint32_t>(r);
    v = (v >> 1 & 0x55555555u) | (v & 0x55555555u) << 1;
    v = (v >> 2 & 0x33333333u) | (v & 0x33333333u) << 2;
    v = (v >> 4 & 0x0f0f0f0fu) | (v & 0x0f0f0f0fu) << 4;
    v = (v >> 8 & 0x00ff00ffu) | (v & 0x00ff00ffu) << 8;
    v = v >> 16 | v << 16;
    return std::uint64_t{v} >> (32 - width_);
  }

  // The fewest robots of the row below the next row that make the next row's robots decided so
  // far static, by the last two cells of that row (a | b << 1: cells c - 1 and c); kNone when
  // impossible. Advanced one column at a time while the next row is chosen.
  // (Four ints in one vector register: built in an array, they went through the stack, and the
  // load of the stored halves waited for the stores.) No way is kNone or more.
  static constexpr int kNone = 1 << 20;
  using Cover = Quad;
  static constexpr Cover kCoverStart{0, kNone, 1, kNone};  // the cell west of the strip is empty
  inline static const Look kLookStartState = look_start();

  // The cover after the robot (or empty cell) of the next row at column m, whose row below must
  // be one of `allowed` (down3 values as bits); the row below ends at the strip's East wall.
  // From state ab (the row below's cells at m - 1 and m), the cell e at m + 1 leads to state
  // ab >> 1 | e << 1 with e more robots, when bit ab | e << 2 of `allowed` is set.
  Cover advance(Cover best, int m, std::uint8_t allowed) const {
    const Cover none = Cover{} + kNone;
    const Cover keep0 = kLanes[allowed & 15u];
    const Cover keep1 = m + 1 < width_ ? kLanes[allowed >> 4] : Cover{};
    const Cover e0 = (best & keep0) | (none & ~keep0);
    const Cover e1 = ((best + 1) & keep1) | (none & ~keep1);
    const Cover lo = __builtin_shufflevector(e0, e1, 0, 2, 4, 6);
    const Cover hi = __builtin_shufflevector(e0, e1, 1, 3, 5, 7);
    return lo < hi ? lo : hi;
  }
  static int fewest(Cover c) { return std::min(std::min(c[0], c[1]), std::min(c[2], c[3])); }

  // Decides column c of the next row x (columns < c decided, `added` robots in them). The robot
  // of the last row at c - 1 is complete once column c is decided, and the robot of x at c - 1
  // has its row above and its West and East neighbours: the rows below that make it static are
  // known, and the cover of the row below and the lookahead advance past it. A branch ends as
  // soon as the robots added, the fewest that the rest of x needs (rest_of_row_) and the larger
  // of two bounds exceed the robots left: the cover and the empty columns towards an untouched
  // West wall, or the lookahead (both count robots of the rows below x only).
  // `open`: the robots of x at columns < c - 1 that need a robot below (arms).
  void choose(int c, std::uint64_t x, int added, Cover cover, Look look, std::uint64_t open) {
    if (c == width_) {
      if (!last_robot_ok(c, x)) return;
      const std::uint8_t allowed = rows_below(c - 1, x);
      const int below = fewest(advance(cover, c - 1, allowed));
      if (below >= kNone) return;
      const int further = look_min(advance_look(t_.look, look, context(c - 1, x), true));
      if (further >= kLookNone || placed_ + added + further + std::max(0, rows_after_ - 2) > robots_) return;
      emit(x, added, below, further, open | std::uint64_t{(allowed & 1u) ^ 1u} << (c - 1));
      return;
    }
    for (int v = 0; v <= 1; ++v) {
      if (v == 1 && placed_ + added == robots_) break;
      const std::uint64_t nx = x | (std::uint64_t{static_cast<unsigned>(v)} << c);
      if (c == 0) {
        choose(1, nx, added + v, cover, look, open);
        continue;
      }
      if (!last_robot_ok(c, nx)) continue;
      const std::uint8_t allowed = rows_below(c - 1, nx);
      if (allowed == 0) continue;
      const int rest = rest_of_row_[c][(nx >> (c - 1)) & 3u];
      if (rest >= kNone) continue;
      const Cover next = advance(cover, c - 1, allowed);
      const int below = fewest(next);
      const int west = (walls_ & 1u) || nx == 0 ? 0 : std::max(0, std::countr_zero(nx) - 1);
      const int in_x = placed_ + added + v + rest;
      if (below >= kNone || in_x + below + std::max(west, rows_after_ - 1) > robots_) continue;
      const Look ahead = advance_look(t_.look, look, context(c - 1, nx), false);
      const int further = look_min(ahead);
      if (further >= kLookNone || in_x + further + std::max(0, rows_after_ - 2) > robots_) continue;
      choose(c + 1, nx, added + v, next, ahead, open | std::uint64_t{(allowed & 1u) ^ 1u} << (c - 1));
    }
  }

  // rest_of_row_[c][a | b << 1]: with x's cells at columns c - 1 and c being a and b, the fewest
  // robots of x at columns c + 1 .. that keep every robot of the last row at columns c .. static
  // and every robot of x at c .. able to be (kNone: no way). One pass from the East wall per
  // state expanded; it ends the branches of x that the rest of the row cannot complete.
  void suffix_table() {
    rest_of_row_[static_cast<std::size_t>(width_)] = {0, 0, kNone, kNone};  // no cell at width_
    for (int c = width_ - 1; c >= 1; --c) {
      for (unsigned ab = 0; ab < 4; ++ab) {
        const unsigned a = ab & 1u, b = ab >> 1;
        int best = kNone;
        for (unsigned e = 0; e <= (c + 1 < width_ ? 1u : 0u); ++e) {
          if ((last_ >> c & 1u) && !t_.is_static[around_last(c) | (a | b << 1 | e << 2) << 5]) continue;
          if (b && !t_.can_be_static[above_x(c, a, e)]) continue;
          const int r = rest_of_row_[static_cast<std::size_t>(c) + 1][b | e << 1];
          if (r < kNone) best = std::min(best, r + static_cast<int>(e));
        }
        rest_of_row_[static_cast<std::size_t>(c)][ab] = best;
      }
    }
  }

  // The lookahead's context at column m: the last row's and x's cells at m - 1 .. m + 1.
  unsigned context(int m, std::uint64_t x) const { return window3(last_, m) | window3(x, m) << 3; }

  // The robot of the last row at column c - 1, if any, is static with x below it.
  bool last_robot_ok(int c, std::uint64_t x) const {
    const int m = c - 1;
    return !(last_ >> m & 1u) || t_.is_static[around_last(m) | window3(x, m) << 5];
  }

  // The rows below under which the cell of x at column m is static (every row when it is empty).
  std::uint8_t rows_below(int m, std::uint64_t x) const {
    if (!(x >> m & 1u)) return 0xff;
    return t_.rows_below[above_x(m, ((x << 1) >> m) & 1u, (x >> (m + 1)) & 1u)];
  }

  // The window index (WindowTables) of the last row's cell at column m without the row below:
  // the row before it and its West and East neighbours.
  unsigned around_last(int m) const {
    return window3(prev_, m) | (((last_ << 1) >> m) & 1u) << 3 | ((last_ >> (m + 1)) & 1u) << 4;
  }
  // The same for x's cell at column m, with its West and East neighbours `west` and `east`.
  unsigned above_x(int m, unsigned west, unsigned east) const { return window3(last_, m) | west << 3 | east << 4; }

  void emit(std::uint64_t x, int added, int below, int further, std::uint64_t open) {
    if (x == 0) {
      // The arrangement may end with the last row: one piece, both walls touched.
      if (!top_ && labels_ == 1 && walls_ == 3u && height_ >= least_height_) can_end_ = true;
      return;
    }
    for (int l = 0; l < labels_; ++l)
      if (!(x & reach_[static_cast<std::size_t>(l)])) return;  // a piece closed while the arrangement goes on
    const Runs xr = runs_of(x);
    // Union-find over the last row's labels (0 .. labels_-1) and the new runs (kMaxRuns + i).
    std::array<int, 2 * kMaxRuns> parent;
    for (int i = 0; i < labels_; ++i) parent[i] = i;
    for (int i = 0; i < xr.n; ++i) parent[kMaxRuns + i] = kMaxRuns + i;
    auto find = [&](int a) {
      while (parent[a] != a) a = parent[a] = parent[parent[a]];
      return a;
    };
    for (int l = 0; l < labels_; ++l) {
      const std::uint64_t hits = x & reach_[static_cast<std::size_t>(l)];
      for (int i = 0; i < xr.n; ++i) {
        if (!(hits & run_mask(xr.first[i], xr.last[i]))) continue;
        const int a = find(l), b = find(kMaxRuns + i);
        if (a != b) parent[a] = b;
      }
    }
    // The new runs' labels, numbered in order of first appearance (whatever the order of the
    // unions above: the pieces decide them).
    std::array<int, 2 * kMaxRuns> renamed;
    renamed.fill(-1);
    std::array<int, kMaxRuns> label;
    int next = 0;
    for (int i = 0; i < xr.n; ++i) {
      const int root = find(kMaxRuns + i);
      if (renamed[root] < 0) renamed[root] = next++;
      label[i] = renamed[root];
    }
    const unsigned walls = walls_ | static_cast<unsigned>(x & 1u) | static_cast<unsigned>((x >> (width_ - 1)) & 1u) << 1;
    const int height = std::min(height_ + 1, height_cap_);
    // rows_after_ rows still to come below x, one robot each, on top of the next row's robots
    // (below) or the next two rows' (further): bound (d).
    const int need = std::max({robots_still_needed(xr, label, next, walls, below), rows_after_, arms(x, open),
                               below + std::max(0, rows_after_ - 1), further + std::max(0, rows_after_ - 2)});
    if (placed_ + added + need > robots_) return;
    std::uint64_t labels = 0;
    for (int i = 0; i < xr.n; ++i) labels |= static_cast<std::uint64_t>(label[i]) << (4 * i);
    const std::uint64_t rows = last_ | x << kRowBits | static_cast<std::uint64_t>(walls) << kWallShift |
                               static_cast<std::uint64_t>(height) << kHeightShift;
    RowKey key{rows, labels};
    if (t_.mirror_symmetric)
      key = std::min(key, mirrored(last_, x, walls, height, xr, label), [](const RowKey& a, const RowKey& b) {
      return a.rows != b.rows ? a.rows < b.rows : a.labels < b.labels;
    });
    pending_.push_back(Pending{key, static_cast<std::uint8_t>(need), static_cast<std::uint8_t>(added)});
  }

  // A lower bound from the robots of x that need a robot below ("open": no static state with
  // the row below empty), as the search's closing bound (docs/unique.md): the robots below that
  // serve them form pieces; a piece next to one robot of x only is a cap (at least cap_
  // robots), a piece next to an open robot o and another robot of x at distance d has at
  // least d - 1, and a piece serving open robots from column a to column b at least b - a - 1.
  // Pieces whose column ranges overlap cost no less merged, so the cheapest split of the open
  // robots, in column order, into runs served by one piece each is a lower bound.
  // `open_robots`: those robots as bits.
  int arms(std::uint64_t x, std::uint64_t open_robots) const {
    if (open_robots == 0) return 0;
    std::array<int, kRowBits> open;
    int m = 0;
    for (std::uint64_t r = open_robots; r; r &= r - 1) open[m++] = std::countr_zero(r);
    std::array<int, kRowBits + 1> best;
    best[0] = 0;
    for (int i = 1; i <= m; ++i) {
      const int o = open[i - 1];
      // Alone: a cap, or a piece reaching the nearest other robot of x.
      int nearest = width_;
      const std::uint64_t others = x & ~(std::uint64_t{1} << o);
      if (const std::uint64_t east = others >> o; east) nearest = std::min(nearest, std::countr_zero(east));
      if (const std::uint64_t west = others & ((std::uint64_t{1} << o) - 1); west)
        nearest = std::min(nearest, o - (63 - std::countl_zero(west)));
      best[i] = best[i - 1] + std::min(cap_, std::max(0, nearest - 1));
      // With the open robots j + 1 .. i - 1 before it, one piece.
      for (int j = i - 2; j >= 0; --j) best[i] = std::min(best[i], best[j] + std::max(1, o - open[j] - 1));
    }
    return best[m];
  }

  // The state of the same two rows mirrored East-West (runs in reverse order, labels renumbered
  // in their new order of first appearance, the walls swapped).
  RowKey mirrored(std::uint64_t prev, std::uint64_t last, unsigned walls, int height, const Runs& runs,
                  const std::array<int, kMaxRuns>& label) const {
    const auto reverse = [&](std::uint64_t r) { return reverse_columns(r); };
    std::array<int, kMaxRuns> renamed;
    renamed.fill(-1);
    std::uint64_t labels = 0;
    int next = 0;
    for (int i = 0; i < runs.n; ++i) {
      const int old = label[runs.n - 1 - i];
      if (renamed[old] < 0) renamed[old] = next++;
      labels |= static_cast<std::uint64_t>(renamed[old]) << (4 * i);
    }
    const unsigned w = (walls & 1u) << 1 | (walls >> 1 & 1u);
    return RowKey{reverse(prev) | reverse(last) << kRowBits | static_cast<std::uint64_t>(w) << kWallShift |
                      static_cast<std::uint64_t>(height) << kHeightShift,
                  labels};
  }

  // A lower bound on the robots the rows below must still add (docs/unique.md, "Counting by
  // rows"), the larger of two:
  // - one in every column between the row's outermost robots and a wall not yet touched, and
  //   in every column of each gap that separates pieces (no label on both sides of it): those
  //   columns are empty in this row, and a path of linked robots steps one column per robot;
  // - the fewest robots the next row needs for every robot of this row to be static, plus the
  //   columns of the first kind that are not next to a robot of this row (cells the next row's
  //   robots that serve this row cannot be in).
  int robots_still_needed(const Runs& xr, const std::array<int, kMaxRuns>& label, int labels, unsigned walls,
                          int below) const {
    int span = 0, far = 0;
    auto columns = [&](int n) {
      span += n;
      far += std::max(0, n - 1);
    };
    if (!(walls & 1u)) columns(xr.first[0]);
    if (!(walls & 2u)) columns(width_ - 1 - xr.last[xr.n - 1]);
    if (labels > 1) {
      std::array<int, kMaxRuns> final_run{};
      for (int i = 0; i < xr.n; ++i) final_run[label[i]] = i;
      int reach = -1;  // the last run that a label seen so far appears in
      for (int i = 0; i + 1 < xr.n; ++i) {
        reach = std::max(reach, final_run[label[i]]);
        if (reach == i) {
          const int gap = xr.first[i + 1] - xr.last[i] - 1;
          span += gap;
          far += std::max(0, gap - 2);
        }
      }
    }
    return std::max(span, far + below);
  }

  const WindowTables& t_;
  int width_, least_height_, height_cap_, robots_, cap_;
  bool half_turns_ = false;
  FlatMap<RowKey, Indexed, RowKeyHash> index_;
  std::vector<Node> nodes_;
  std::vector<std::uint32_t> succ_;
  std::vector<std::uint8_t> succ_weight_;  // robots of the edge's new row
  std::vector<std::uint8_t> succ_cost_;    // those and the robots still needed below its state
  struct Pending {
    RowKey key;
    std::uint8_t need, added;
  };
  std::vector<Pending> pending_;  // the next states of the state being expanded
  // The state being expanded.
  std::uint64_t prev_ = 0, last_ = 0;
  int placed_ = 0, labels_ = 0, height_ = 0;
  int rows_after_ = 0;  // rows the arrangement still needs below the next row (its least height)
  unsigned walls_ = 0;
  bool top_ = true, can_end_ = false;
  Runs runs_;
  std::array<std::uint64_t, kMaxRuns> reach_{};  // by label: the next row's cells its robots link
  std::array<std::array<int, 4>, kRowBits + 1> rest_of_row_{};
};

// The layout and the static set are the same turned by a quarter turn.
bool closed_under_quarter_turns(const core::Layout& layout, const StaticSet& statics) {
  return core::quarter_turn_problem(layout.offsets(), layout.name()).empty() &&
         first_unturned(layout, statics, 1) == 0;
}

}  // namespace

std::string row_count_unsupported(const core::Layout& layout, std::size_t robots) {
  if (layout.reach() != 1) return fmt::format("layout {} reaches beyond one cell", layout.name());
  if (!layout.linked({0, 0}, {1, 0}))
    return fmt::format("layout {} does not link East-West neighbours", layout.name());
  if (robots > kRowCountMaxRobots) return fmt::format("more than {} robots", kRowCountMaxRobots);
  return "";
}

RowCountResult count_arrangements_by_rows(const core::Layout& layout, const StaticSet& statics, std::size_t robots,
                                          const RowCountOptions& options) {
  if (const std::string why = row_count_unsupported(layout, robots); !why.empty())
    throw support::InputError("counting by rows: " + why);
  if (robots < 1) throw support::InputError("counting by rows: at least 1 robot");
  if (options.split_width < 0 || options.split_height < 0)
    throw support::InputError("counting by rows: the split is a number of columns or rows, 0 or more");
  const auto start = std::chrono::steady_clock::now();
  const int n = static_cast<int>(robots);
  // By default each arrangement in the orientation of its shorter side (docs/unique.md: with a
  // least height every row still to come costs a robot on top of the next rows' bounds, which
  // makes a strip with a long least height cheap). Otherwise the arrangements at most `split`
  // wide in strips of their width, the wider ones at most `tall` high transposed, in strips as
  // wide as they are tall, and the ones wide and tall by the search (cut by their extent).
  const bool can_transpose = layout.linked({0, 0}, {0, 1});
  const bool shorter = options.split_width == 0 && can_transpose && n > 1;
  // By the shorter side every width and every height has its strip.
  const int split = shorter || options.split_width == 0 ? n : std::min(options.split_width, n);
  const int tall = shorter ? n : split < n ? std::min(options.split_height > 0 ? options.split_height : n, n) : 0;
  if (split < n && !can_transpose)
    throw support::InputError(fmt::format("counting by rows: layout {} does not link North-South neighbours, so "
                                          "its arrangements cannot be counted transposed",
                                          layout.name()));
  if (options.half_turns) {
    for (const core::Offset o : layout.offsets())
      if (!layout.contains(-o))
        throw support::InputError(fmt::format("counting by rows: half turns need a layout closed under them ({} has "
                                              "({},{}) but not ({},{}))",
                                              layout.name(), o.x, o.y, -o.x, -o.y));
    if (const core::State s = first_unturned(layout, statics, 2))
      throw support::InputError(fmt::format("counting by rows: half turns need a static set closed under them "
                                            "({} is static, its half turn {} is not)",
                                            s, core::turn_state(layout, s, 2)));
  }
  if (options.half_turns && split < n && tall < n)
    throw support::InputError("counting by rows: half turns are not counted in a split that leaves the wide and tall "
                              "arrangements to the search (split_height below N)");
  const WindowTables tables = window_tables(layout, statics, false);
  const int cap = smallest_cap(layout, statics, 5);
  const WindowTables transposed = tall > 0 ? window_tables(layout, statics, true) : WindowTables{};
  RowCountResult result;
  result.shorter_side = shorter;
  result.split_width = shorter ? 0 : split;
  result.split_height = shorter ? 0 : tall;
  result.by_width.assign(static_cast<std::size_t>(split) + 1, 0);
  result.wide_by_height.assign(tall > 0 ? static_cast<std::size_t>(tall) + 1 : 0, 0);
  struct Job {
    bool transposed;
    int width;
    int least_height;  // rows, at least
  };
  std::vector<Job> jobs;
  // By the shorter side with a static set that quarter turns keep: a quarter turn maps the
  // arrangements h tall and wider than h one to one onto those h wide and taller than h, so
  // the transposed strips need not run: strip w counts those w wide at least w tall and, apart,
  // those exactly w tall (docs/unique.md, "By the shorter side").
  const bool by_turns = shorter && options.turn_symmetry && closed_under_quarter_turns(layout, statics);
  for (int w = 1; w <= split; ++w) jobs.push_back({false, w, shorter ? w : 1});
  // Transposed, the strip's width is the arrangement's height and its rows are columns.
  if (!by_turns)
    for (int h = 1; h <= tall; ++h) jobs.push_back({true, h, shorter ? h + 1 : split + 1});
  // The wide strips take longest (a strip costs about twice the one a column narrower on
  // triangle25 alt3 with the least height 1): hand them out first.
  std::stable_sort(jobs.begin(), jobs.end(), [](const Job& a, const Job& b) { return a.width > b.width; });
  std::atomic<std::size_t> next{0};
  std::atomic<std::uint64_t> found{0}, half_turn_found{0};
  std::mutex mutex;
  // A time limit stops every strip at its next layer; the strips done are counted (a lower bound).
  const auto deadline = options.max_seconds > 0 ? start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                              std::chrono::duration<double>(options.max_seconds))
                                                : std::chrono::steady_clock::time_point::max();
  std::atomic<bool> stopped{false};
  // The strips are uneven (the wide ones take longest): progress says which strip is at which
  // robot count, not an eta from the strips done.
  support::Progress progress("unique: rows: strips", jobs.size(), !options.progress);
  progress.hide_count_eta();
  auto worker = [&] {
    std::uint64_t states = 0, largest = 0;
    struct Counted {
      Job job;
      std::uint64_t count;
      StripCount::Extra extra;
    };
    std::vector<Counted> counts;
    for (std::size_t i; !stopped.load() && (i = next.fetch_add(1)) < jobs.size();) {
      const Job job = jobs[i];
      StripCount strip(job.transposed ? transposed : tables, job.width, job.least_height, n, cap, options.half_turns,
                       by_turns);
      StripCount::Extra extra;
      const std::uint64_t c = strip.run(states, largest, [&](int k, std::size_t seen) {
        progress.advance(0, fmt::format("{} arrangements; {} {}: {} of {} robots, {} row states",
                                        found.load(), job.transposed ? "transposed strip" : "strip", job.width, k, n,
                                        seen));
        if (std::chrono::steady_clock::now() >= deadline) stopped = true;
        return !stopped.load();
      }, &extra);
      if (stopped.load()) break;  // this strip was cut short: not counted
      found += c;
      half_turn_found += extra.half_turn;
      counts.push_back({job, c, extra});
      if (by_turns) {
        // The turned ones: h = width tall and wider (the strip's own less the squares).
        found += c - extra.squares;
        half_turn_found += extra.half_turn - extra.half_turn_squares;
      }
      progress.advance(1, fmt::format("{} arrangements", found.load()));
    }
    std::lock_guard lock(mutex);
    for (const Counted& c : counts) {
      const auto w = static_cast<std::size_t>(c.job.width);
      (c.job.transposed ? result.wide_by_height : result.by_width)[w] = c.count;
      if (by_turns) result.wide_by_height[w] = c.count - c.extra.squares;
    }
    result.states += states;
    result.largest_layer = std::max(result.largest_layer, largest);
  };
  const int threads = std::max(1, options.threads);
  std::vector<std::thread> pool;
  for (int i = 1; i < threads; ++i) pool.emplace_back(worker);
  worker();
  for (auto& th : pool) th.join();
  progress.finish();
  for (auto c : result.by_width) result.count += c;
  for (auto c : result.wide_by_height) result.count += c;
  result.complete = !stopped.load();
  result.half_turn_symmetric = half_turn_found.load();
  if (split < n && tall < n && robots >= 2 && result.complete) {
    ArrangementSearchOptions search;
    if (options.max_seconds > 0) {
      const double left = std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
      search.max_seconds = std::max(left, 1e-3);
    }
    search.threads = threads;
    search.max_kept = 0;
    search.progress = options.progress;
    search.least_width = split + 1;
    search.least_height = tall + 1;
    const ArrangementSearchResult wide = search_arrangements(layout, statics, robots, nullptr, search);
    result.wide_and_tall = wide.fixed_count;
    result.complete = wide.complete;
    result.search_nodes = wide.nodes;
    result.count += wide.fixed_count;
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace swarmform::unique
