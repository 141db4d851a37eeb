// The report's own graph layout and the state-graph figures built on it.
#include <random>
#include <regex>
#include <set>

#include <gtest/gtest.h>

#include "core/pattern.hpp"
#include "proof/local_graphs.hpp"
#include "proof/local_proof.hpp"
#include "report/graph_layout.hpp"
#include "report/state_graph_figures.hpp"
#include "rules/rule_set.hpp"

using namespace swarmform;
using namespace swarmform::report;
using core::State;

namespace {

rules::RuleSet triangle9_rules(const std::string& preset) {
  const core::Pattern p({{2, 2}, {1, 1}, {2, 1}, {3, 1}, {0, 0}, {1, 0}, {2, 0}, {3, 0}, {4, 0}});
  const auto layout = core::Layout::moore();
  return rules::RuleSet(layout, core::ActionSpace::for_layout(layout), p.desired_states(layout),
                        rules::Behaviour::from_preset(preset));
}

bool overlap(const NodeBox& a, const NodeBox& b) {
  return a.x < b.x + b.w && b.x < a.x + a.w && a.y < b.y + b.h && b.y < a.y + a.h;
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

}  // namespace

TEST(GraphLayout, NodesNeverOverlapAndStayInside) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    SmallGraph g;
    const int n = 1 + static_cast<int>(rng() % 60);
    const int columns = 1 + static_cast<int>(rng() % 6);
    for (int i = 0; i < n; ++i) {
      GraphNode node;
      node.id = std::to_string(i);
      node.column = static_cast<int>(rng() % columns) - 2;  // negative columns too
      g.nodes.push_back(node);
    }
    GraphLayoutOptions o;
    o.max_rows = 1 + rng() % 10;
    const auto L = layout_graph(g, o);
    ASSERT_EQ(L.boxes.size(), g.nodes.size());
    for (std::size_t i = 0; i < L.boxes.size(); ++i) {
      const auto& b = L.boxes[i];
      EXPECT_GE(b.x, 0);
      EXPECT_GE(b.y, o.header);
      EXPECT_LE(b.x + b.w, L.width);
      EXPECT_LE(b.y + b.h, L.height);
      for (std::size_t j = i + 1; j < L.boxes.size(); ++j) EXPECT_FALSE(overlap(b, L.boxes[j])) << trial << ": " << i << " " << j;
    }
    // Columns keep their order left to right.
    for (std::size_t i = 0; i < g.nodes.size(); ++i)
      for (std::size_t j = 0; j < g.nodes.size(); ++j)
        if (g.nodes[i].column < g.nodes[j].column) {
          EXPECT_LT(L.boxes[i].x, L.boxes[j].x);
        }
  }
}

TEST(GraphLayout, CappedGraphSaysSo) {
  SmallGraph g;
  g.title = "t";
  for (int i = 0; i < 50; ++i) g.nodes.push_back({std::to_string(i), i % 3, 0, "active", "", false});
  for (std::size_t i = 1; i < 50; ++i) g.edges.push_back({0, i, "G1", ""});
  SmallGraph small = g;
  cap_graph(small, 60, 100);
  EXPECT_FALSE(small.capped);
  EXPECT_TRUE(small.note.empty());
  const std::string whole = graph_svg(small, nullptr);
  EXPECT_NE(whole.find("data-capped=\"0\""), std::string::npos);
  EXPECT_EQ(whole.find("capped:"), std::string::npos);
  EXPECT_EQ(count(whole, "class=\"gnode\""), 50u);
  EXPECT_EQ(count(whole, "class=\"gedge\""), 49u);

  cap_graph(g, 20, 10);
  EXPECT_TRUE(g.capped);
  EXPECT_EQ(g.nodes.size(), 20u);
  EXPECT_EQ(g.edges.size(), 10u);
  EXPECT_EQ(g.total_nodes, 50u);
  EXPECT_EQ(g.total_edges, 49u);
  const std::string svg = graph_svg(g, nullptr);
  EXPECT_NE(svg.find("data-capped=\"1\""), std::string::npos);
  EXPECT_NE(svg.find("showing 20 of 50 states and 10 of 49 edges (capped"), std::string::npos);
  EXPECT_EQ(count(svg, "class=\"gnode\""), 20u);
  EXPECT_EQ(count(svg, "class=\"gedge\""), 10u);
  // Every edge ends at a node that is drawn.
  for (const auto& e : g.edges) EXPECT_TRUE(e.from < g.nodes.size() && e.to < g.nodes.size());
}

TEST(StateGraphFigures, NeighbourhoodEdgesAreGraphEdges) {
  const auto rules = triangle9_rules("baseline");
  const proof::LocalGraphBuilder builder(rules);
  const auto graphs = proof::build_local_graphs(builder);
  for (State s : {State{3}, State{28}, State{162}, State{17}}) {
    const auto g = state_neighbourhood(rules, graphs, s, 8);
    ASSERT_FALSE(g.nodes.empty());
    EXPECT_EQ(g.nodes[0].state, s);
    // Each drawn edge is an edge of the graph it names (G1, G2 or G3), into or out of s.
    for (const auto& e : g.edges) {
      const State a = g.nodes[e.from].state, b = g.nodes[e.to].state;
      EXPECT_TRUE(a == s || b == s);
      const auto kind = e.kind == "G1" ? proof::GraphKind::g1 : e.kind == "G2" ? proof::GraphKind::g2 : proof::GraphKind::g3;
      EXPECT_TRUE(graphs.get(kind).has_edge(a, b)) << a << " -> " << b << " " << e.kind;
    }
    // The totals count every neighbour in the union, by brute force over all edges.
    std::set<State> around;
    for (auto k : {proof::GraphKind::g1, proof::GraphKind::g2, proof::GraphKind::g3})
      for (const auto& e : graphs.get(k).edges()) {
        if (e.from == s && e.to != s) around.insert(e.to);
        if (e.to == s && e.from != s) around.insert(e.from);
      }
    EXPECT_EQ(g.total_nodes, around.size() + 1) << s;
    EXPECT_EQ(g.capped, around.size() + 1 > g.nodes.size());
    EXPECT_LE(g.nodes.size(), 1u + 2 * 8);
    const std::string svg = graph_svg(g, &rules.layout());
    EXPECT_EQ(svg.find("capped") != std::string::npos, g.capped);
  }
}

TEST(StateGraphFigures, ExplorationWalkEqualsTheProofsWalk) {
  for (const char* preset : {"baseline", "alt3", "alt4"}) {
    const auto rules = triangle9_rules(preset);
    for (State s = 1; s <= 255; ++s) {
      if (!rules.is_active(s)) continue;
      const auto mine = exploration_cells(rules, s);
      const auto theirs = proof::explore(rules, s).reached;
      EXPECT_EQ(mine, theirs) << preset << " state " << s;
    }
  }
}

TEST(StateGraphFigures, WitnessGraphsOfTriangle9) {
  const auto rules = triangle9_rules("alt4");
  const proof::LocalGraphBuilder builder(rules);
  const auto graphs = proof::build_local_graphs(builder);
  const auto report = proof::prove(rules);
  int drawn = 0;
  for (const auto& c : report.conditions) {
    const auto g = witness_graph(rules, graphs, c, 0);
    if (c.verdict != proof::Verdict::fails) {
      EXPECT_FALSE(g.has_value()) << c.id;
      continue;
    }
    if (c.id == "lemma2.1" || c.id == "theorem.2") {
      EXPECT_FALSE(g.has_value()) << c.id;
      continue;
    }
    ASSERT_TRUE(g.has_value()) << c.id;
    ++drawn;
    EXPECT_LE(g->nodes.size(), kGraphMaxNodes);
    const State witness = c.witnesses[0].detail["state"].get<State>();
    if (c.id == "theorem.3") {
      EXPECT_EQ(g->nodes[0].id, "(0,0)");
      EXPECT_EQ(g->nodes[0].state, witness);
    } else {
      EXPECT_EQ(g->nodes[0].state, witness);
      // theorem.4: the thick outlines are exactly the static, not surrounded arrivals.
      for (std::size_t i = 1; i < g->nodes.size(); ++i) {
        const State t = g->nodes[i].state;
        if (c.id == "theorem.4") {
          EXPECT_TRUE(graphs.g3.has_edge(witness, t));
          EXPECT_EQ(g->nodes[i].highlight, rules.is_static(t) && t != 255);
        } else {
          EXPECT_TRUE(graphs.g2r.has_edge(witness, t));
          EXPECT_TRUE(rules.is_static(t)) << "lemma2.2 witness " << witness << " -> " << t;
        }
      }
    }
  }
  EXPECT_GE(drawn, 3);  // lemma2.2, theorem.3, theorem.4 fail for triangle9 under alt4 (docs/proof.md)
}
