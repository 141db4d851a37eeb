#include "unique/static_set.hpp"

#include <bit>
#include <cctype>
#include <charconv>

#include <fmt/format.h>

#include "core/rotation.hpp"
#include "support/input_error.hpp"

namespace swarmform::unique {

using support::InputError;
using core::Layout;
using core::State;
using rules::RuleSet;

StaticSet::StaticSet(int links) : links_(links) {
  if (links < 1 || links > kMaxLinks)
    throw InputError(fmt::format("unique: a layout of {} links is not supported (at most {} links: the static "
                                 "set is kept as a bitset of 2^|L| bits)",
                                 links, kMaxLinks));
  full_ = (State{1} << links) - 1;
  bits_.assign(static_cast<std::size_t>((full_ >> 6) + 1), 0);
}

void StaticSet::insert(State s) {
  auto& word = bits_[s >> 6];
  const std::uint64_t bit = std::uint64_t{1} << (s & 63);
  if (!(word & bit)) {
    word |= bit;
    ++size_;
  }
}

StaticSet StaticSet::from_rules(const RuleSet& rules) {
  StaticSet set(rules.layout().size());
  if (!rules.tabulated() && !rules.imported())
    throw InputError(fmt::format("unique: layout {} has {} links; S_static needs a tabulated rule set (at most {})",
                                 rules.layout().name(), rules.layout().size(), RuleSet::kMaxTabulatedLinks));
  for (State s = 1; s <= set.full_; ++s)
    if (rules.actions_of(s) == 0) set.insert(s);
  return set;
}

StaticSet StaticSet::from_ids(const Layout& layout, const std::vector<State>& ids) {
  StaticSet set(layout.size());
  for (State s : ids) {
    if (s == 0 || s > set.full_)
      throw InputError(fmt::format("--static-states: {} is not a state of layout {} (ids are 1 .. {})", s,
                                   layout.name(), set.full_));
    set.insert(s);
  }
  return set;
}

StaticSet StaticSet::all(const Layout& layout) {
  StaticSet set(layout.size());
  for (auto& w : set.bits_) w = ~std::uint64_t{0};
  set.bits_[0] &= ~std::uint64_t{1};  // the empty state is not in S
  if (set.full_ < 63) {
    // clear the bits above full_ in the last word
    const auto last = static_cast<std::size_t>(set.full_ >> 6);
    const int used = static_cast<int>(set.full_ & 63) + 1;
    if (used < 64) set.bits_[last] &= (std::uint64_t{1} << used) - 1;
  }
  set.size_ = set.full_;
  return set;
}

std::vector<State> StaticSet::list() const {
  std::vector<State> out;
  out.reserve(static_cast<std::size_t>(size_));
  for (std::size_t w = 0; w < bits_.size(); ++w)
    for (std::uint64_t word = bits_[w]; word; word &= word - 1)
      out.push_back((static_cast<State>(w) << 6) | static_cast<State>(std::countr_zero(word)));
  return out;
}

std::vector<State> parse_state_id_list(const std::string& text, const std::string& source) {
  std::vector<State> ids;
  int line = 1;
  std::size_t i = 0;
  while (i < text.size()) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      ++i;
    } else if (c == '#' || c == ';') {
      while (i < text.size() && text[i] != '\n') ++i;
    } else if (c == ',' || std::isspace(static_cast<unsigned char>(c))) {
      ++i;
    } else {
      std::size_t end = i;
      while (end < text.size() && text[end] != ',' && text[end] != '#' && text[end] != ';' &&
             !std::isspace(static_cast<unsigned char>(text[end])))
        ++end;
      const std::string item = text.substr(i, end - i);
      State value = 0;
      auto [ptr, ec] = std::from_chars(item.data(), item.data() + item.size(), value);
      if (ec != std::errc() || ptr != item.data() + item.size())
        throw InputError(fmt::format("{}:{}: '{}' is not a state id", source, line, item));
      ids.push_back(value);
      i = end;
    }
  }
  if (ids.empty()) throw InputError(fmt::format("{}: no state ids", source));
  return ids;
}

core::State first_unturned(const core::Layout& layout, const StaticSet& statics, int quarter_turns) {
  if (statics.is_all()) return 0;
  for (const core::State s : statics.list())
    if (!statics.contains(core::turn_state(layout, s, quarter_turns))) return s;
  return 0;
}

}  // namespace swarmform::unique
