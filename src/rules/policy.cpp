#include "rules/policy.hpp"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <set>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "rules/policy_transfer.hpp"
#include "support/input_error.hpp"
#include "support/text_file.hpp"

namespace swarmform::rules {

using core::ActionMask;
using core::State;
using nlohmann::json;
using support::InputError;

namespace {

// Probabilities within this of 1/k are the uniform policy (set to 1/k exactly), so a
// uniform policy written to a file and read back gives the results of no policy.
constexpr double kUniformSlack = 1e-12;
// How far from 1 the probabilities of a state may sum (then they are rescaled).
constexpr double kSumSlack = 1e-6;

}  // namespace

Policy::Policy(const RuleSet& rules)
    : layout_name_(rules.layout().name()), behaviour_label_(rules.behaviour().label()), action_space_(rules.actions()) {
  if (!rules.tabulated())
    throw InputError(fmt::format("policy: layout {} has too many states for a policy table", rules.layout().name()));
  if (rules.no_north()) throw InputError("policy: policies are per state with North (not with --no-north)");
  const std::size_t n = static_cast<std::size_t>(rules.layout().full_mask()) + 1;
  actions_.assign(n, {});
  probabilities_.assign(n, {});
  uniform_.assign(n, 0);
  for (State s = 1; s < n; ++s) {
    const ActionMask mask = rules.actions_of(s);
    if (!mask) continue;
    states_.push_back(s);
    for (ActionMask m = mask; m; m &= m - 1) actions_[s].push_back(std::countr_zero(m));
    probabilities_[s].assign(actions_[s].size(), 1.0 / static_cast<double>(actions_[s].size()));
    uniform_[s] = 1;
  }
}

Policy Policy::uniform(const RuleSet& rules) { return Policy(rules); }

double Policy::probability(State s, int action) const {
  const auto& a = actions_[s];
  const auto it = std::find(a.begin(), a.end(), action);
  return it == a.end() ? 0.0 : probabilities_[s][static_cast<std::size_t>(it - a.begin())];
}

bool Policy::is_uniform() const {
  return std::all_of(states_.begin(), states_.end(), [&](State s) { return uniform_[s] != 0; });
}

double Policy::smallest() const {
  double m = 1;
  for (State s : states_)
    for (double p : probabilities_[s]) m = std::min(m, p);
  return m;
}

void Policy::set_min_probability(double p, const std::string& source) {
  if (!(p > 0) || !std::isfinite(p))
    throw InputError(fmt::format("{}: the minimum probability must be positive, not {}", source, p));
  std::size_t most = 1;
  for (State s : states_) most = std::max(most, actions_[s].size());
  if (p * static_cast<double>(most) > 1)
    throw InputError(fmt::format("{}: the minimum probability {} is above 1/{} (a state has {} actions)", source, p,
                                 most, most));
  min_probability_ = p;
}

void Policy::set(State s, const std::vector<double>& probabilities, const std::string& source) {
  if (s == 0 || s >= actions_.size() || actions_[s].empty())
    throw InputError(fmt::format("{}: state {} is not an active state of the rules (no allowed action)", source, s));
  const auto& a = actions_[s];
  if (probabilities.size() != a.size())
    throw InputError(fmt::format("{}: state {} has {} allowed actions, the policy gives {} probabilities", source, s,
                                 a.size(), probabilities.size()));
  double sum = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double p = probabilities[i];
    if (!std::isfinite(p) || p < min_probability_)
      throw InputError(fmt::format("{}: state {}: probability {} of action {} ({}) is below the minimum probability {}",
                                   source, s, p, a[i], action_space_.label(a[i]), min_probability_));
    sum += p;
  }
  if (std::abs(sum - 1) > kSumSlack)
    throw InputError(fmt::format("{}: state {}: the probabilities sum to {}, not 1", source, s, sum));
  const double k = static_cast<double>(a.size());
  const bool uniform =
      std::all_of(probabilities.begin(), probabilities.end(), [&](double p) { return std::abs(p - 1 / k) <= kUniformSlack; });
  auto& dst = probabilities_[s];
  // Rescaled only when the sum is off by more than rounding, so a file written with
  // round-trip digits reads back bit for bit.
  const bool rescale = std::abs(sum - 1) > kUniformSlack;
  for (std::size_t i = 0; i < a.size(); ++i) dst[i] = uniform ? 1 / k : (rescale ? probabilities[i] / sum : probabilities[i]);
  uniform_[s] = uniform ? 1 : 0;
}

json policy_json(const Policy& policy) {
  json states = json::array();
  for (State s : policy.states()) {
    json actions = json::array();
    const auto& a = policy.actions(s);
    for (std::size_t i = 0; i < a.size(); ++i)
      actions.push_back({{"action", a[i]}, {"label", policy.action_space().label(a[i])}, {"probability", policy.probabilities(s)[i]}});
    states.push_back({{"state", s}, {"actions", actions}});
  }
  return {{"format", "swarmform-policy"},
          {"version", 1},
          {"layout", policy.layout_name()},
          {"actions", policy.action_space().name()},
          {"behaviour", policy.behaviour_label()},
          {"min_probability", policy.min_probability()},
          {"states", states}};
}

std::string write_policy_table(const Policy& policy) {
  std::string out = fmt::format("# swarmform policy: state id, then action:probability (0 = N); min probability {}\n",
                                policy.min_probability());
  for (State s : policy.states()) {
    out += std::to_string(s);
    const auto& a = policy.actions(s);
    for (std::size_t i = 0; i < a.size(); ++i) out += fmt::format(" {}:{:.17g}", a[i], policy.probabilities(s)[i]);
    out += '\n';
  }
  return out;
}

namespace {

// The listed probabilities of a state put in the order of its allowed actions.
std::vector<double> in_action_order(const Policy& policy, State s, const std::vector<std::pair<int, double>>& listed,
                                    const std::string& where) {
  const auto& a = policy.actions(s);
  if (a.empty())
    throw InputError(fmt::format("{}: state {} is not an active state of the rules (no allowed action)", where, s));
  std::vector<double> p(a.size(), -1);
  for (auto [action, prob] : listed) {
    const auto it = std::find(a.begin(), a.end(), action);
    if (it == a.end())
      throw InputError(fmt::format("{}: state {}: action {} is not allowed in this state (allowed: {})", where, s,
                                   action, fmt::join(a, " ")));
    auto& slot = p[static_cast<std::size_t>(it - a.begin())];
    if (slot >= 0) throw InputError(fmt::format("{}: state {}: action {} is listed twice", where, s, action));
    slot = prob;
  }
  for (std::size_t i = 0; i < a.size(); ++i)
    if (p[i] < 0)
      throw InputError(fmt::format("{}: state {}: allowed action {} has no probability", where, s, a[i]));
  return p;
}

Policy parse_json_policy(std::string_view text, const std::string& source, const RuleSet& rules, double floor,
                         std::vector<State>* left_out) {
  Policy policy = Policy::uniform(rules);
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    throw InputError(fmt::format("{}: not valid JSON ({})", source, e.what()));
  }
  try {
    if (j.value("format", "") != "swarmform-policy")
      throw InputError(fmt::format("{}: not a swarmform policy (\"format\": \"swarmform-policy\" missing)", source));
    if (j.contains("layout") && j.at("layout").get<std::string>() != rules.layout().name())
      throw InputError(fmt::format("{}: a policy for layout {}, the rules use {}", source,
                                   j.at("layout").get<std::string>(), rules.layout().name()));
    policy.set_min_probability(j.value("min_probability", floor), source);
    std::set<State> seen;
    for (const auto& st : j.at("states")) {
      const auto s = st.at("state").get<std::int64_t>();
      if (s <= 0 || static_cast<std::uint64_t>(s) > rules.layout().full_mask())
        throw InputError(fmt::format("{}: state {} does not exist in layout {}", source, s, rules.layout().name()));
      if (!seen.insert(static_cast<State>(s)).second)
        throw InputError(fmt::format("{}: state {} is listed twice", source, s));
      if (left_out && policy.actions(static_cast<State>(s)).empty()) {
        left_out->push_back(static_cast<State>(s));
        continue;
      }
      std::vector<std::pair<int, double>> listed;
      for (const auto& a : st.at("actions")) listed.push_back({a.at("action").get<int>(), a.at("probability").get<double>()});
      policy.set(static_cast<State>(s), in_action_order(policy, static_cast<State>(s), listed, source), source);
    }
  } catch (const json::exception& e) {
    throw InputError(fmt::format("{}: incomplete policy ({})", source, e.what()));
  }
  return policy;
}

Policy parse_table_policy(std::string_view text, const std::string& source, const RuleSet& rules, double floor,
                          std::vector<State>* left_out) {
  Policy policy = Policy::uniform(rules);
  policy.set_min_probability(floor, source);
  std::set<State> seen;
  int line_no = 0;
  for (std::size_t start = 0; start < text.size();) {
    auto end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    start = end + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.find_first_not_of(" \t") == std::string_view::npos || line.starts_with('#')) continue;
    const std::string where = fmt::format("{}:{}", source, line_no);
    std::vector<std::string_view> words;
    for (std::size_t i = 0; i < line.size();) {
      if (line[i] == ' ' || line[i] == '\t') {
        ++i;
        continue;
      }
      const auto stop = line.find_first_of(" \t", i);
      words.push_back(line.substr(i, stop == std::string_view::npos ? std::string_view::npos : stop - i));
      i = stop == std::string_view::npos ? line.size() : stop;
    }
    std::uint64_t id = 0;
    auto [ptr, ec] = std::from_chars(words[0].data(), words[0].data() + words[0].size(), id);
    if (ec != std::errc() || ptr != words[0].data() + words[0].size())
      throw InputError(fmt::format("{}: expected a state id, got '{}'", where, words[0]));
    if (id == 0 || id > rules.layout().full_mask())
      throw InputError(fmt::format("{}: state {} does not exist in layout {}", where, id, rules.layout().name()));
    if (!seen.insert(static_cast<State>(id)).second)
      throw InputError(fmt::format("{}: state {} is listed twice", where, id));
    if (left_out && policy.actions(static_cast<State>(id)).empty()) {
      left_out->push_back(static_cast<State>(id));
      continue;
    }
    std::vector<std::pair<int, double>> listed;
    for (std::size_t k = 1; k < words.size(); ++k) {
      const auto colon = words[k].find(':');
      int action = -1;
      double p = 0;
      bool ok = colon != std::string_view::npos;
      if (ok) {
        auto r1 = std::from_chars(words[k].data(), words[k].data() + colon, action);
        auto r2 = std::from_chars(words[k].data() + colon + 1, words[k].data() + words[k].size(), p);
        ok = r1.ec == std::errc() && r1.ptr == words[k].data() + colon && r2.ec == std::errc() &&
             r2.ptr == words[k].data() + words[k].size();
      }
      if (!ok) throw InputError(fmt::format("{}: state {}: expected action:probability, got '{}'", where, id, words[k]));
      listed.push_back({action, p});
    }
    policy.set(static_cast<State>(id), in_action_order(policy, static_cast<State>(id), listed, where), where);
  }
  return policy;
}

}  // namespace

namespace {

Policy parse_any(std::string_view text, const std::string& source, const RuleSet& rules, double min_probability,
                 std::vector<State>* left_out) {
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first != std::string_view::npos && text[first] == '{')
    return parse_json_policy(text, source, rules, min_probability, left_out);
  return parse_table_policy(text, source, rules, min_probability, left_out);
}

}  // namespace

Policy parse_policy(std::string_view text, const std::string& source, const RuleSet& rules, double min_probability) {
  return parse_any(text, source, rules, min_probability, nullptr);
}

Policy transfer_policy(std::string_view text, const std::string& source, const RuleSet& rules,
                       std::vector<State>& left_out) {
  left_out.clear();
  return parse_any(text, source, rules, Policy::kDefaultMinProbability, &left_out);
}

Policy read_policy_file(const std::string& path, const RuleSet& rules, double min_probability) {
  return parse_policy(support::read_text_file(path, "policy"), path, rules, min_probability);
}

}  // namespace swarmform::rules
