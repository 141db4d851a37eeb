#pragma once
// A set of local states treated as static (docs/method.md §7's S_static), stored as a bitset keyed by
// state id so that layouts with millions of static states (moore:2) stay cheap to query.
#include <cstdint>
#include <string>
#include <vector>

#include "core/layout.hpp"
#include "core/state.hpp"
#include "rules/rule_set.hpp"

namespace swarmform::unique {

class StaticSet {
 public:
  // Largest layout a bitset is kept for (2^26 bits = 8 MiB).
  static constexpr int kMaxLinks = 26;

  // S_static of the rule set: every state s with actions_of(s) == 0 (desired or blocked).
  static StaticSet from_rules(const rules::RuleSet& rules);
  // A user's own set; an id outside 1 .. 2^|L|-1 is an InputError naming it.
  static StaticSet from_ids(const core::Layout& layout, const std::vector<core::State>& ids);
  // Every state of S: the search then counts fixed polyplets.
  static StaticSet all(const core::Layout& layout);

  int links() const { return links_; }
  bool contains(core::State s) const { return s != 0 && s <= full_ && ((bits_[s >> 6] >> (s & 63)) & 1u); }
  std::uint64_t size() const { return size_; }
  bool is_all() const { return size_ == full_; }
  // The ids in ascending order (may be large: size() entries).
  std::vector<core::State> list() const;

 private:
  explicit StaticSet(int links);
  void insert(core::State s);

  int links_ = 0;
  core::State full_ = 0;
  std::uint64_t size_ = 0;
  std::vector<std::uint64_t> bits_;
};

// Reads state ids separated by commas, spaces or newlines; '#' or ';' starts a comment
// that runs to the end of the line. `source` names the text in errors.
std::vector<core::State> parse_state_id_list(const std::string& text, const std::string& source);

// A static state whose turn by `quarter_turns` (core::turn_state) is not static, or 0 when the
// set is closed under that turn. The layout must be closed under it.
core::State first_unturned(const core::Layout& layout, const StaticSet& statics, int quarter_turns);

}  // namespace swarmform::unique
