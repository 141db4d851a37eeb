#include <gtest/gtest.h>

#include "core/layout.hpp"
#include "core/local_state.hpp"
#include "support/input_error.hpp"

using namespace swarmform::support;
using namespace swarmform::core;

TEST(Layout, MooreOrderIsClockwiseFromNorth) {
  const Layout m = Layout::moore();
  ASSERT_EQ(m.size(), 8);
  const std::vector<Offset> expected{{0, 1}, {1, 1}, {1, 0}, {1, -1}, {0, -1}, {-1, -1}, {-1, 0}, {-1, 1}};
  EXPECT_EQ(m.offsets(), expected);
  EXPECT_TRUE(m.symmetric());
}

TEST(Layout, StateIdPutsFirstLinkInMostSignificantBit) {
  const Layout m = Layout::moore();
  // Neighbours N, E, W = 10100010b = 162 (docs/method.md §1).
  EXPECT_EQ(m.state_of({{0, 1}, {1, 0}, {-1, 0}}), 162u);
  EXPECT_EQ(m.bit(0), 128u);
  EXPECT_EQ(m.bit(7), 1u);
  EXPECT_EQ(m.state_count(), 255u);
  const auto occ = m.occupied_offsets(162);
  EXPECT_EQ(occ, (std::vector<Offset>{{0, 1}, {1, 0}, {-1, 0}}));
}

TEST(Layout, MooreRadiusTwoRingsClockwise) {
  const Layout m2 = Layout::parse("moore:2");
  ASSERT_EQ(m2.size(), 24);
  for (int k = 0; k < 8; ++k) EXPECT_EQ(m2.offset(k), Layout::moore().offset(k));
  EXPECT_EQ(m2.offset(8), (Offset{0, 2}));
  EXPECT_EQ(m2.offset(9), (Offset{1, 2}));
  EXPECT_EQ(m2.offset(10), (Offset{2, 2}));
  EXPECT_EQ(m2.offset(11), (Offset{2, 1}));
  EXPECT_EQ(m2.offset(23), (Offset{-1, 2}));
  EXPECT_EQ(m2.state_count(), (1u << 24) - 1);
}

TEST(Layout, VonNeumannAndUserOffsets) {
  const Layout v = Layout::parse("vonneumann");
  EXPECT_EQ(v.offsets(), (std::vector<Offset>{{0, 1}, {1, 0}, {0, -1}, {-1, 0}}));
  // A forward-looking camera: not symmetric, and linked if either robot sees the other.
  const Layout cam = Layout::parse("offsets:0,1;1,1;-1,1");
  EXPECT_FALSE(cam.symmetric());
  EXPECT_TRUE(cam.linked({0, 0}, {0, 1}));
  EXPECT_TRUE(cam.linked({0, 1}, {0, 0}));
  EXPECT_FALSE(cam.linked({0, 0}, {1, 0}));
}

TEST(Layout, BadSpecsAreInputErrors) {
  EXPECT_THROW(Layout::parse("hexagonal"), InputError);
  EXPECT_THROW(Layout::parse("moore:0"), InputError);
  EXPECT_THROW(Layout::parse("moore:x"), InputError);
  EXPECT_THROW(Layout::parse("offsets:0,0"), InputError);
  EXPECT_THROW(Layout::parse("offsets:1,1;1,1"), InputError);
  EXPECT_THROW(Layout::parse("offsets:1"), InputError);
}

TEST(LocalState, CliquesAndSimplicialByHand) {
  const Layout m = Layout::moore();
  // N and S only: two cliques, not simplicial.
  const State ns = m.state_of({{0, 1}, {0, -1}});
  EXPECT_EQ(cliques(m, ns).size(), 2u);
  EXPECT_FALSE(is_simplicial(m, ns));
  // N and NE: one clique, simplicial.
  const State n_ne = m.state_of({{0, 1}, {1, 1}});
  EXPECT_EQ(cliques(m, n_ne).size(), 1u);
  EXPECT_TRUE(is_simplicial(m, n_ne));
  // N, E, W (162): E and W are not linked to each other, but both are linked to N.
  EXPECT_EQ(cliques(m, 162).size(), 1u);
  // Every link occupied: one clique, but not simplicial.
  EXPECT_FALSE(is_simplicial(m, 255));
}

TEST(LocalState, Picture) {
  const Layout m = Layout::moore();
  const auto pic = state_picture(m, 162);
  EXPECT_EQ(pic, (std::vector<std::string>{".#.", "#@#", "..."}));
  const auto vn = state_picture(Layout::von_neumann(), 0b1010);
  // N and S occupied; the corners are cells the vonneumann layout does not sense.
  EXPECT_EQ(vn, (std::vector<std::string>{" # ", ".@.", " # "}));
}
