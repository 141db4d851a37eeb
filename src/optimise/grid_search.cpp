#include "optimise/grid_search.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "support/input_error.hpp"
#include "support/run_stamp.hpp"
#include "support/text_file.hpp"
#include "support/work_pool.hpp"

namespace swarmform::optimise {

namespace fs = std::filesystem;
using nlohmann::json;
using support::InputError;
using support::Shard;

namespace {

std::string task_text(const GridTrialMoves& m) { return fmt::format("{} {}", m.steps, m.outcome); }

GridTrialMoves parse_task_text(const std::string& text) {
  GridTrialMoves m;
  std::istringstream in(text);
  if (!(in >> m.steps >> m.outcome)) throw std::runtime_error("grid search: a malformed task result '" + text + "'");
  return m;
}

// The results of `pending` (tasks c * trials + i: candidate c, trial i) on every rank's threads;
// on the root, indexed by task (others: empty).
std::vector<std::optional<GridTrialMoves>> run_over_ranks(const GridObjective& objective,
                                                          const std::vector<rules::Policy>& policies,
                                                          const std::vector<std::size_t>& pending, std::size_t tasks,
                                                          int threads) {
  const std::size_t trials = objective.options().trials;
  std::vector<std::optional<GridTrialMoves>> results(support::is_root() ? tasks : 0);
  support::TaskPool pool;
  pool.threads = threads;
  pool.run = [&](std::size_t task) { return task_text(objective.trial(&policies[task / trials], task % trials)); };
  pool.done = [&](std::size_t task, std::string&& text) { results.at(task) = parse_task_text(text); };
  support::run_tasks(pending, pool);
  return results;
}

std::vector<double> fitness_of(const std::vector<GridTrialMoves>& tasks, std::size_t candidates, std::size_t trials) {
  std::vector<double> f(candidates);
  for (std::size_t c = 0; c < candidates; ++c) {
    const std::vector<GridTrialMoves> one(tasks.begin() + static_cast<std::ptrdiff_t>(c * trials),
                                          tasks.begin() + static_cast<std::ptrdiff_t>((c + 1) * trials));
    const GridEstimate e = estimate_of_trials(one);
    f[c] = e.mean > 0 ? 1.0 / e.mean : 1.0;
  }
  return f;
}

// What every rank does next in one generation (the root decides, docs/cluster.md).
constexpr char kEvaluate = 'E', kDone = 'D', kStop = 'S';

std::string shards_text(const std::vector<std::size_t>& indices, std::size_t count) {
  std::vector<std::string> s;
  for (auto i : indices) s.push_back(Shard{i, count}.text());
  return fmt::format("{}", fmt::join(s, ", "));
}

json read_json_file(const fs::path& path) {
  const json j = json::parse(support::read_text_file(path.string(), "step manifest"), nullptr, false);
  if (!j.is_object()) throw InputError(fmt::format("{}: not a JSON object", path.string()));
  return j;
}

}  // namespace

std::vector<GridEstimate> evaluate_over_ranks(const GridObjective& objective,
                                              const std::vector<const rules::Policy*>& policies, int threads) {
  const std::size_t trials = objective.options().trials;
  std::vector<rules::Policy> copies;
  for (const auto* p : policies) copies.push_back(*p);
  const std::size_t tasks = copies.size() * trials;
  std::vector<std::size_t> pending(support::is_root() ? tasks : 0);
  for (std::size_t t = 0; t < pending.size(); ++t) pending[t] = t;
  const auto results = run_over_ranks(objective, copies, pending, tasks, threads);
  std::vector<GridEstimate> estimates;
  if (!support::is_root()) return estimates;
  for (std::size_t c = 0; c < copies.size(); ++c) {
    std::vector<GridTrialMoves> one;
    for (std::size_t i = 0; i < trials; ++i) one.push_back(*results[c * trials + i]);
    estimates.push_back(estimate_of_trials(one));
  }
  return estimates;
}

std::uint64_t candidates_hash(const std::vector<std::vector<double>>& candidates) {
  std::uint64_t h = 0xcbf29ce484222325ULL;  // FNV-1a over the bits of every probability
  auto add = [&](std::uint64_t v) {
    for (int b = 0; b < 8; ++b) {
      h ^= (v >> (8 * b)) & 0xff;
      h *= 0x100000001b3ULL;
    }
  };
  add(candidates.size());
  for (const auto& c : candidates) {
    add(c.size());
    for (double p : c) {
      std::uint64_t bits;
      std::memcpy(&bits, &p, sizeof bits);
      add(bits);
    }
  }
  return h;
}

GridStepDirectory::GridStepDirectory(const GridStepOptions& options) : options_(options) {
  const fs::path manifest_path = options.dir / "manifest.json";
  std::error_code ec;
  fs::create_directories(options.dir, ec);
  if (ec) throw InputError(fmt::format("{}: cannot create ({})", options.dir.string(), ec.message()));
  if (!fs::exists(manifest_path)) {
    // Created once: the first shard to get here writes it, the others read and check it
    // (link does not replace a file another shard created meanwhile).
    const json m = {{"command", "optimise"},
                    {"objective", "grid"},
                    {"version", SWARMFORM_VERSION},
                    {"configuration", options.configuration},
                    {"shards", options.shard ? options.shard->count : 1},
                    {"host", support::host_name()},
                    {"start_time", support::utc_now()}};
    const fs::path tmp = options.dir / fmt::format(".manifest.json.{}", ::getpid());
    support::write_file_atomic(tmp, m.dump(2) + "\n");
    if (::link(tmp.c_str(), manifest_path.c_str()) != 0 && errno != EEXIST) {
      const std::string why = std::strerror(errno);
      fs::remove(tmp, ec);
      throw InputError(fmt::format("{}: cannot write ({})", manifest_path.string(), why));
    }
    fs::remove(tmp, ec);
  }
  const json m = read_json_file(manifest_path);
  if (m.value("command", "") != "optimise" || m.value("objective", "") != "grid" || !m.contains("configuration") ||
      !m.contains("shards") || !m["shards"].is_number_unsigned())
    throw InputError(fmt::format("{}: not the step directory of optimise --objective grid (its manifest.json)",
                                 options.dir.string()));
  const json& theirs = m["configuration"];
  std::set<std::string> keys;
  for (auto it = theirs.begin(); it != theirs.end(); ++it) keys.insert(it.key());
  for (auto it = options.configuration.begin(); it != options.configuration.end(); ++it) keys.insert(it.key());
  for (const auto& key : keys) {
    const json none;
    const json& a = theirs.contains(key) ? theirs[key] : none;
    const json& b = options.configuration.contains(key) ? options.configuration[key] : none;
    if (a != b)
      throw InputError(fmt::format("{} is a search of another configuration: its {} is {}, here {} (mixed "
                                   "configurations: give the same options to every shard)",
                                   options.dir.string(), key, a.dump(), b.dump()));
  }
  if (m.value("version", "") != SWARMFORM_VERSION)
    throw InputError(fmt::format("{} was made by swarmform {}, this is {}: finish it with that version",
                                 options.dir.string(), m.value("version", "?"), SWARMFORM_VERSION));
  count_ = m["shards"].get<std::size_t>();
  if (options.shard && options.shard->count != count_)
    throw InputError(fmt::format("{} is a search of {} shard(s); --shard {} is of {} (mixed configurations)",
                                 options.dir.string(), count_, options.shard->text(), options.shard->count));
  shard_ = options.shard;
  if (!shard_ && count_ == 1) shard_ = Shard{1, 1};
}

fs::path GridStepDirectory::share_path(int generation, std::size_t shard) const {
  return options_.dir / fmt::format("gen-{:06d}", generation) / fmt::format("shard-{}.txt", shard);
}

GridStepDirectory::Status GridStepDirectory::status(int generation, std::size_t tasks,
                                                    std::uint64_t candidates) const {
  Status st;
  std::vector<std::optional<GridTrialMoves>> all(tasks);
  const fs::path dir = share_path(generation, 1).parent_path();
  std::set<std::size_t> present;
  std::error_code ec;
  if (fs::is_directory(dir, ec)) {
    for (const auto& entry : fs::directory_iterator(dir)) {
      const std::string name = entry.path().filename().string();
      if (name.rfind("shard-", 0) != 0 || entry.path().extension() != ".txt") continue;
      const std::string digits = name.substr(6, name.size() - 10);
      if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos) continue;
      const std::size_t index = std::stoul(digits);
      const std::string file = entry.path().string();
      if (index < 1 || index > count_)
        throw InputError(fmt::format("{}: shard {} is not a shard of this search of {} (mixed configurations)", file,
                                     index, count_));
      std::ifstream in(entry.path(), std::ios::binary);
      std::string line;
      std::getline(in, line);
      const json h = json::parse(line, nullptr, false);
      const Shard own{index, count_};
      if (!h.is_object() || h.value("generation", -1) != generation || h.value("tasks", std::size_t{0}) != tasks ||
          !h.contains("shard") || !h["shard"].is_string())
        throw InputError(fmt::format("{}: not the share of generation {} with {} tasks", file, generation, tasks));
      if (h["shard"].get<std::string>() != own.text())
        throw InputError(fmt::format("{}: holds the share of shard {}, not {}: shard {} is doubled (a copied file?); "
                                     "remove {} and run shard {} again",
                                     file, h["shard"].get<std::string>(), own.text(), h["shard"].get<std::string>(),
                                     file, own.text()));
      if (h.value("candidates", "") != fmt::format("{:016x}", candidates))
        throw InputError(fmt::format("{}: written for other candidates of generation {} (another swarmform, or a "
                                     "changed configuration)",
                                     file, generation));
      std::size_t have = 0, expected = 0;
      for (std::size_t t = 0; t < tasks; ++t) expected += own.contains(t);
      bool ended = false;
      while (std::getline(in, line)) {
        if (line == "end") {
          ended = true;
          break;
        }
        std::istringstream row(line);
        std::size_t t = 0;
        GridTrialMoves m;
        if (!(row >> t >> m.steps >> m.outcome) || t >= tasks || !own.contains(t) || all[t])
          throw InputError(fmt::format("{}: '{}' is not a task of shard {} (or is doubled)", file, line, own.text()));
        all[t] = m;
        ++have;
      }
      if (!ended || have != expected)
        throw InputError(fmt::format("{}: cut short ({} of {} tasks); remove it and run shard {} again", file, have,
                                     expected, own.text()));
      present.insert(index);
    }
  }
  for (std::size_t i = 1; i <= count_; ++i)
    if (!present.count(i)) st.missing.push_back(i);
  if (st.missing.empty())
    for (const auto& t : all) st.tasks.push_back(*t);
  return st;
}

void GridStepDirectory::write_share(int generation, std::size_t tasks, std::uint64_t candidates,
                                    const std::vector<std::pair<std::size_t, GridTrialMoves>>& results) const {
  const fs::path path = share_path(generation, shard_->index);
  std::error_code ec;
  fs::create_directories(path.parent_path(), ec);
  if (ec) throw InputError(fmt::format("{}: cannot create ({})", path.parent_path().string(), ec.message()));
  std::string text = json{{"generation", generation},
                          {"shard", shard_->text()},
                          {"tasks", tasks},
                          {"candidates", fmt::format("{:016x}", candidates)},
                          {"host", support::host_name()},
                          {"time", support::utc_now()}}
                         .dump() +
                     "\n";
  for (const auto& [t, m] : results) text += fmt::format("{} {} {}\n", t, m.steps, m.outcome);
  text += "end\n";
  // A name of this process's own, so that two runs of one shard (a resubmitted job) do not
  // write into one temporary file; both shares are the same.
  const fs::path tmp = path.parent_path() / fmt::format(".{}.{}", path.filename().string(), ::getpid());
  support::write_file_atomic(tmp, text);
  fs::rename(tmp, path, ec);
  if (ec) throw InputError(fmt::format("{}: cannot write ({})", path.string(), ec.message()));
}

GenerationFitness grid_generation_fitness(const GridObjective& objective,
                                          const std::function<rules::Policy(const std::vector<double>&)>& policy_of,
                                          int threads, const GridStepDirectory* steps) {
  return [&objective, policy_of, threads, steps](int generation, const std::vector<std::vector<double>>& candidates)
             -> std::optional<std::vector<double>> {
    using Clock = std::chrono::steady_clock;
    const std::size_t trials = objective.options().trials;
    const std::size_t tasks = candidates.size() * trials;
    std::vector<rules::Policy> policies;
    for (const auto& c : candidates) policies.push_back(policy_of(c));
    const std::uint64_t hash = candidates_hash(candidates);
    const bool quiet = steps && steps->options().quiet;
    const auto t0 = Clock::now();
    std::optional<std::vector<GridTrialMoves>> evaluated;  // without steps: every task, once run
    while (true) {
      // The root decides and tells every rank: evaluate (these tasks), done (the fitness), stop.
      std::string action;
      std::vector<std::size_t> pending;
      std::vector<GridTrialMoves> complete;
      if (support::is_root()) {
        if (!steps && evaluated) {
          complete = std::move(*evaluated);
          action = kDone;
        } else if (!steps) {
          action = kEvaluate;
          for (std::size_t t = 0; t < tasks; ++t) pending.push_back(t);
        } else {
          auto st = steps->status(generation, tasks, hash);
          const auto shard = steps->shard();
          if (st.missing.empty()) {
            complete = std::move(st.tasks);
            action = kDone;
          } else if (shard && std::count(st.missing.begin(), st.missing.end(), shard->index)) {
            action = kEvaluate;
            for (std::size_t t = 0; t < tasks; ++t)
              if (shard->contains(t)) pending.push_back(t);
          } else if (!shard) {
            throw InputError(fmt::format(
                "{}: generation {} lacks the share of shard{} {} (missing): run {} first (--shard I/{} --run-dir {})",
                steps->options().dir.string(), generation, st.missing.size() > 1 ? "s" : "",
                shards_text(st.missing, steps->shard_count()), st.missing.size() > 1 ? "them" : "it",
                steps->shard_count(), steps->options().dir.string()));
          } else if (std::chrono::duration<double>(Clock::now() - t0).count() < steps->options().wait_seconds) {
            std::this_thread::sleep_for(std::chrono::milliseconds(200));
            continue;
          } else {
            if (!quiet)
              fmt::print(stderr,
                         "optimise: shard {}: generation {} waits for shard{} {}; run this again once {} done (or "
                         "give --wait)\n",
                         shard->text(), generation, st.missing.size() > 1 ? "s" : "",
                         shards_text(st.missing, steps->shard_count()), st.missing.size() > 1 ? "they are" : "it is");
            action = kStop;
          }
        }
      }
      support::share_from_root(action);
      if (action[0] == kStop) return std::nullopt;
      if (action[0] == kEvaluate) {
        const auto t1 = Clock::now();
        const auto results = run_over_ranks(objective, policies, pending, tasks, threads);
        if (!support::is_root()) continue;
        if (!steps) {
          evaluated.emplace();
          for (const auto& r : results) evaluated->push_back(*r);
        } else {
          std::vector<std::pair<std::size_t, GridTrialMoves>> mine;
          for (auto t : pending) mine.emplace_back(t, *results[t]);
          steps->write_share(generation, tasks, hash, mine);
          if (!quiet)
            fmt::print(stderr, "optimise: shard {}: generation {}: its {} of {} evaluations written ({:.2f} s)\n",
                       steps->shard()->text(), generation, mine.size(), tasks,
                       std::chrono::duration<double>(Clock::now() - t1).count());
        }
        continue;  // then done (with the others' shares, when there are shards)
      }
      // Done: the root's fitness values, to every rank.
      std::string bytes;
      if (support::is_root()) {
        const auto f = fitness_of(complete, candidates.size(), trials);
        bytes.assign(reinterpret_cast<const char*>(f.data()), f.size() * sizeof(double));
      }
      support::share_from_root(bytes);
      std::vector<double> f(bytes.size() / sizeof(double));
      std::memcpy(f.data(), bytes.data(), f.size() * sizeof(double));
      return f;
    }
  };
}

}  // namespace swarmform::optimise
