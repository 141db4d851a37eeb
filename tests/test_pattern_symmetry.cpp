// The grid's eight symmetries and "is this the desired pattern turned or mirrored?",
// against turning and mirroring the ASCII picture by hand.
#include <set>

#include <gtest/gtest.h>

#include "core/pattern.hpp"
#include "core/pattern_symmetry.hpp"

using namespace swarmform::core;

namespace {

Pattern from_rows(const std::vector<std::string>& rows) {
  std::vector<Cell> cells;
  const int h = static_cast<int>(rows.size());
  for (int r = 0; r < h; ++r)
    for (int x = 0; x < static_cast<int>(rows[r].size()); ++x)
      if (rows[r][x] == '#') cells.push_back({x, h - 1 - r});
  return Pattern(cells);
}

// Turning the picture a quarter clockwise: the new top row is the old left column read
// from the bottom up.
std::vector<std::string> turn_clockwise(const std::vector<std::string>& rows) {
  const std::size_t h = rows.size(), w = rows[0].size();
  std::vector<std::string> out(w, std::string(h, '.'));
  for (std::size_t r = 0; r < h; ++r)
    for (std::size_t c = 0; c < w; ++c) out[c][h - 1 - r] = rows[r][c];
  return out;
}

std::vector<std::string> mirror_east_west(std::vector<std::string> rows) {
  for (auto& r : rows) std::reverse(r.begin(), r.end());
  return rows;
}

}  // namespace

TEST(PatternSymmetry, EightDistinctImagesOfAnAsymmetricShape) {
  // An L with a tail: no symmetry maps it onto itself, so its eight images are distinct.
  const std::vector<std::string> l_rows = {"#...", "####", "...#", "...#"};
  std::set<std::vector<Cell>> images;
  for (const auto& s : grid_symmetries()) images.insert(transformed(from_rows(l_rows), s).cells());
  EXPECT_EQ(images.size(), 8u);
}

TEST(PatternSymmetry, MatchesTheHandTurnedPicture) {
  const std::vector<std::string> rows = {"#...", "####", "...#", "...#"};
  const Pattern p = from_rows(rows);
  const auto& sym = grid_symmetries();
  // Turns: one, two, three quarter turns clockwise of the picture.
  auto r1 = turn_clockwise(rows), r2 = turn_clockwise(r1), r3 = turn_clockwise(r2);
  EXPECT_EQ(transformed(p, sym[1]), from_rows(r1));
  EXPECT_EQ(transformed(p, sym[2]), from_rows(r2));
  EXPECT_EQ(transformed(p, sym[3]), from_rows(r3));
  EXPECT_EQ(symmetry_relation(from_rows(r1), p), "the desired pattern rotated 90 degrees clockwise");
  EXPECT_EQ(symmetry_relation(from_rows(r2), p), "the desired pattern rotated 180 degrees");
  EXPECT_EQ(symmetry_relation(from_rows(r3), p), "the desired pattern rotated 90 degrees anticlockwise");
  // Mirror images: East-West by reversing rows; North-South by reversing the row order.
  EXPECT_EQ(transformed(p, sym[4]), from_rows(mirror_east_west(rows)));
  std::vector<std::string> flipped(rows.rbegin(), rows.rend());
  EXPECT_EQ(transformed(p, sym[5]), from_rows(flipped));
  EXPECT_EQ(symmetry_relation(from_rows(flipped), p), "the desired pattern mirrored North-South (about an East-West axis)");
  // The rest: a mirror followed by turns gives the other mirror images.
  std::set<std::vector<Cell>> hand{from_rows(rows).cells(), from_rows(r1).cells(), from_rows(r2).cells(),
                                   from_rows(r3).cells()};
  for (auto m = mirror_east_west(rows); hand.size() < 8; m = turn_clockwise(m)) hand.insert(from_rows(m).cells());
  std::set<std::vector<Cell>> code;
  for (const auto& s : grid_symmetries()) code.insert(transformed(p, s).cells());
  EXPECT_EQ(code, hand);
}

TEST(PatternSymmetry, TriangleRelations) {
  const Pattern triangle9 = from_rows({"..#..", ".###.", "#####"});
  EXPECT_EQ(symmetry_relation(triangle9, triangle9), "the desired pattern");
  // Mirrored East-West the triangle is itself; upside down it is a turned copy.
  EXPECT_EQ(symmetry_relation(from_rows({"#####", ".###.", "..#.."}), triangle9), "the desired pattern rotated 180 degrees");
  EXPECT_EQ(symmetry_relation(from_rows({"#..", "##.", "###", "##.", "#.."}), triangle9),
            "the desired pattern rotated 90 degrees clockwise");
  // Not an image: same size, other shape; other size.
  EXPECT_FALSE(symmetry_relation(from_rows({"#########"}), triangle9).has_value());
  EXPECT_FALSE(symmetry_relation(from_rows({"..#..", ".###.", "####."}), triangle9).has_value());
}

// compose(outer, inner) is applying inner, then outer, on every cell of a grid patch; the
// eight are closed under it, and same_map ignores the name.
TEST(PatternSymmetry, ComposeIsApplyingOneAfterTheOther) {
  const auto& all = grid_symmetries();
  for (const auto& outer : all)
    for (const auto& inner : all) {
      const GridSymmetry c = compose(outer, inner);
      EXPECT_NE(std::string(c.name), "") << outer.name << " after " << inner.name;
      for (int x = -2; x <= 2; ++x)
        for (int y = -2; y <= 2; ++y) EXPECT_EQ(c.apply({x, y}), outer.apply(inner.apply({x, y})));
    }
  GridSymmetry unnamed = all[5];
  unnamed.name = "";
  EXPECT_TRUE(same_map(unnamed, all[5]));
  EXPECT_FALSE(same_map(all[4], all[5]));
  EXPECT_TRUE(same_map(compose(all[1], all[3]), all[0]));  // a quarter turn each way
}
