#include <random>
#include <set>

#include <gtest/gtest.h>

#include "core/pattern_file.hpp"
#include "support/input_error.hpp"

using namespace swarmform::support;
using namespace swarmform::core;

namespace {

std::string error_of(const std::string& text, const Layout& layout = Layout::moore()) {
  try {
    parse_pattern_text(text, "p.txt", layout);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

// The obviously correct connectivity check: grow the set reached from cells()[0] by trying
// every pair of robots, until nothing is added; the first robot not reached, or -1.
int first_unconnected_by_pairs(const Pattern& p, const Layout& layout) {
  const auto& cells = p.cells();
  if (cells.empty()) return -1;
  std::vector<bool> reached(cells.size(), false);
  reached[0] = true;
  for (bool grew = true; grew;) {
    grew = false;
    for (std::size_t i = 0; i < cells.size(); ++i)
      for (std::size_t j = 0; j < cells.size(); ++j)
        if (reached[i] && !reached[j] && layout.linked(cells[i], cells[j])) reached[j] = grew = true;
  }
  for (std::size_t j = 0; j < cells.size(); ++j)
    if (!reached[j]) return static_cast<int>(j);
  return -1;
}

}  // namespace

TEST(PatternFile, ParsesRobotsCommentsAndSpaces) {
  const auto p = parse_pattern_text("; a comment\n X.\r\nox\n", "p.txt", Layout::moore());
  EXPECT_EQ(p.pattern.size(), 3u);
  EXPECT_EQ(p.pattern.ascii(), ".#\n##\n");
  // Positions map back to the file: the first robot in row-major order is line 2, column 2.
  EXPECT_EQ(p.positions[0].line, 2);
  EXPECT_EQ(p.positions[0].column, 2);
}

TEST(PatternFile, ByteOrderMarkIsNotPartOfThePicture) {
  const auto plain = parse_pattern_text(".#.\n###\n", "p.txt", Layout::moore());
  const auto bom = parse_pattern_text("\xEF\xBB\xBF.#.\n###\n", "p.txt", Layout::moore());
  EXPECT_EQ(bom.pattern, plain.pattern);
  EXPECT_EQ(bom.pattern.ascii(), plain.pattern.ascii());
  // Only at the start: elsewhere its bytes are not allowed.
  EXPECT_THROW(parse_pattern_text(".#.\n\xEF\xBB\xBF###\n", "p.txt", Layout::moore()), InputError);
  // A mark and nothing else is an empty file.
  EXPECT_THROW(parse_pattern_text("\xEF\xBB\xBF", "p.txt", Layout::moore()), InputError);
}

TEST(PatternFile, EqualUpToTranslation) {
  const auto a = parse_pattern_text("..#\n.##\n", "a", Layout::moore());
  const auto b = parse_pattern_text(".#\n##\n\n\n", "b", Layout::moore());
  EXPECT_EQ(a.pattern, b.pattern);
  const auto c = parse_pattern_text("##\n#.\n", "c", Layout::moore());
  EXPECT_FALSE(a.pattern == c.pattern);
}

TEST(PatternFile, ErrorsNameFileLineAndColumn) {
  EXPECT_EQ(error_of(""), "p.txt: empty pattern file");
  EXPECT_EQ(error_of("; only a comment\n...\n"), "p.txt: no robots in the pattern");
  EXPECT_EQ(error_of("##\n#z\n"),
            "p.txt:2:2: 'z' is not allowed (a robot is '#', 'X', 'x' or 'o'; empty is '.' or ' '; comment lines "
            "start with ';')");
  EXPECT_NE(error_of("#\t#\n").find("p.txt:1:2: a tab is not allowed"), std::string::npos);
  EXPECT_EQ(error_of("..\n.#\n"), "p.txt:2:2: the pattern has a single robot; it needs at least 2");
  EXPECT_EQ(error_of("#.#\n"),
            "p.txt:1:3: the pattern is not connected under layout moore: this robot cannot be reached from the robot "
            "at line 1, column 1");
}

TEST(PatternFile, ConnectivityDependsOnLayout) {
  EXPECT_EQ(error_of("#.\n.#\n"), "no error");
  EXPECT_NE(error_of("#.\n.#\n", Layout::von_neumann()).find("not connected under layout vonneumann"),
            std::string::npos);
  EXPECT_EQ(error_of("#.#\n", Layout::moore(2)), "no error");
}

TEST(PatternFile, SizeLimits) {
  std::string row(1025, '#');
  EXPECT_NE(error_of(row + "\n").find("p.txt:1:1025: line is 1025 columns wide; the limit is 1024 columns"),
            std::string::npos);
  std::string many;
  for (int i = 0; i < 33; ++i) many += std::string(32, '#') + "\n";  // 1056 robots
  EXPECT_NE(error_of(many).find("more than 1024 robots; the limit is 1024 robots"), std::string::npos);
  std::string tall;
  for (int i = 0; i < 1025; ++i) tall += "#\n";
  EXPECT_EQ(error_of(tall), "p.txt: 1025 rows; the limit is 1024 rows");
}

TEST(PatternFile, MissingFile) {
  try {
    load_pattern_file("/nonexistent/x.txt", Layout::moore());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/x.txt: pattern file not found");
  }
}

TEST(PatternFile, ConnectivityAgreesWithPairwiseSearch) {
  const Layout layouts[] = {Layout::moore(), Layout::von_neumann(), Layout::moore(2),
                            Layout::parse("offsets:1,0;0,2;-1,1")};  // one that is not symmetric
  std::mt19937 rng(16);
  int connected = 0, unconnected = 0;
  for (int trial = 0; trial < 400; ++trial) {
    std::set<Cell> cells;
    if (trial % 4 == 3) {
      // Every fourth: a long diagonal, maybe with a gap.
      const int length = 80 + trial % 40;
      for (int i = 0; i < length; ++i) cells.insert({i, (trial % 8 == 3 ? 2 : 1) * i});
      if (rng() % 2) cells.erase(Cell{length / 2, (trial % 8 == 3 ? 2 : 1) * (length / 2)});
    } else {
      const int side = 2 + trial % 9;
      std::uniform_int_distribution<int> coord(0, side - 1);
      const int robots = 2 + static_cast<int>(rng() % static_cast<unsigned>(side * side - 1));
      while (static_cast<int>(cells.size()) < robots) cells.insert({coord(rng), coord(rng)});
    }
    const Pattern p(std::vector<Cell>(cells.begin(), cells.end()));
    for (const auto& layout : layouts) {
      const int expected = first_unconnected_by_pairs(p, layout);
      ASSERT_EQ(p.first_unconnected(layout), expected) << layout.name() << "\n" << p.ascii();
      ++(expected < 0 ? connected : unconnected);
    }
  }
  EXPECT_GT(connected, 100);  // both answers are exercised
  EXPECT_GT(unconnected, 100);
}

TEST(PatternFile, AsciiDrawsNorthRowFirst) {
  const auto file = parse_pattern_text("; a comment\n.#.\n##\n..#\n", "p.txt");
  EXPECT_EQ(file.pattern.ascii(), ".#.\n##.\n..#\n");
  EXPECT_EQ(Pattern().ascii(), "");
}
