// The arrangements of G_P with no active robot agree with the uniqueness search.
#include <set>

#include <gtest/gtest.h>

#include "core/pattern_file.hpp"
#include "global/arrangement_space.hpp"
#include "global/pattern_graph.hpp"
#include "global/reachability.hpp"
#include "unique/uniqueness.hpp"

using namespace swarmform::core;
using namespace swarmform::rules;
using namespace swarmform::unique;
using namespace swarmform::global;

TEST(GlobalUnique, StaticNodesAgreeWithUniquenessSearch) {
  const Layout layout = Layout::moore();
  for (const std::string name : {"triangle4", "hexagon", "square4", "diagonal3", "line5"}) {
    const auto file = load_pattern_file(std::string(SWARMFORM_SOURCE_DIR) + "/patterns/" + name + ".txt", layout);
    for (const auto& preset : Behaviour::preset_names()) {
      const RuleSet rules(layout, ActionSpace::for_layout(layout), file.pattern.desired_states(layout),
                          Behaviour::from_preset(preset));
      const auto space = ArrangementSpace::enumerate(layout, static_cast<int>(file.pattern.size()));
      const PatternGraph g(space, rules, 1);
      const auto reach = analyse_reachability(g, *space.find(*space.encode(file.pattern.cells())));
      std::set<std::vector<Cell>> global;
      for (auto x : reach.static_nodes) global.insert(Pattern(space.cells(x)).cells());
      const auto unique = check_uniqueness(rules, file.pattern, UniqueSearchOptions{});
      ASSERT_TRUE(unique.complete);
      std::set<std::vector<Cell>> searched;
      for (const auto& p : unique.arrangements) searched.insert(p.cells());
      EXPECT_EQ(unique.count, reach.static_nodes.size()) << name << " " << preset;
      EXPECT_EQ(searched, global) << name << " " << preset;
      EXPECT_TRUE(unique.desired_found);
    }
  }
}
