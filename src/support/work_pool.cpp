#include "support/work_pool.hpp"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>

#ifdef SWARMFORM_MPI
// The C API only: not the deprecated C++ bindings (whose header is not -Wextra clean).
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

#include "support/input_error.hpp"
#include "support/limit_error.hpp"

namespace swarmform::support {

namespace {

int g_rank = 0;
int g_ranks = 1;
bool g_mpi = false;

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// The tasks of one call on the root: a queue shared by the root's own threads and the
// coordinator that serves the other ranks, the first failure, and the load.
struct Shared {
  std::mutex mutex;
  std::deque<std::size_t> queue;
  std::exception_ptr failure;
  TaskLoad load;

  void record(std::exception_ptr e) {
    if (!failure) failure = e;
    queue.clear();
  }
  // Under the lock: the result of a task, handed to `done` unless something failed already.
  void finish(const TaskPool& pool, std::size_t task, std::string&& result) {
    if (failure) return;
    try {
      pool.done(task, std::move(result));
    } catch (...) {
      record(std::current_exception());
    }
  }
};

// The root's own worker threads: one task at a time from the shared queue.
void local_worker(const TaskPool& pool, Shared& shared) {
  while (true) {
    std::size_t task;
    {
      std::lock_guard lock(shared.mutex);
      if (shared.failure || shared.queue.empty()) return;
      task = shared.queue.front();
      shared.queue.pop_front();
    }
    const auto t0 = Clock::now();
    std::string result;
    try {
      result = pool.run(task);
    } catch (...) {
      std::lock_guard lock(shared.mutex);
      shared.record(std::current_exception());
      return;
    }
    std::lock_guard lock(shared.mutex);
    shared.load.busy_seconds[0] += seconds_since(t0);
    ++shared.load.tasks[0];
    shared.finish(pool, task, std::move(result));
  }
}

TaskLoad run_local(const std::vector<std::size_t>& pending, const TaskPool& pool) {
  Shared shared;
  shared.queue.assign(pending.begin(), pending.end());
  shared.load.tasks.assign(1, 0);
  shared.load.busy_seconds.assign(1, 0.0);
  const int threads = std::max(1, std::min<int>(pool.threads, static_cast<int>(std::max<std::size_t>(1, pending.size()))));
  std::vector<std::thread> extra;
  for (int t = 1; t < threads; ++t) extra.emplace_back(local_worker, std::cref(pool), std::ref(shared));
  local_worker(pool, shared);
  for (auto& t : extra) t.join();
  if (shared.failure) std::rethrow_exception(shared.failure);
  return shared.load;
}

#ifdef SWARMFORM_MPI

// Messages. A worker rank sends kResults (the results of its last batch, none at first) and
// gets kWork back (task indices; none: stop), or sends kError and stops.
constexpr int kResults = 1, kWork = 2, kError = 3;

void put_u64(std::string& b, std::uint64_t v) { b.append(reinterpret_cast<const char*>(&v), sizeof v); }
std::uint64_t get_u64(const std::string& b, std::size_t& at) {
  std::uint64_t v;
  if (at + sizeof v > b.size()) throw std::runtime_error("work_pool: truncated message");
  std::memcpy(&v, b.data() + at, sizeof v);
  at += sizeof v;
  return v;
}

void send_bytes(const std::string& b, int to, int tag) {
  MPI_Send(b.data(), static_cast<int>(b.size()), MPI_BYTE, to, tag, MPI_COMM_WORLD);
}

std::string receive_bytes(const MPI_Status& status) {
  int size = 0;
  MPI_Get_count(&status, MPI_BYTE, &size);
  std::string b(static_cast<std::size_t>(size), '\0');
  MPI_Recv(b.data(), size, MPI_BYTE, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return b;
}

// An error's kind travels with it, so that a user's error on any rank is still exit 2.
std::string error_message(std::exception_ptr e) {
  try {
    std::rethrow_exception(e);
  } catch (const InputError& x) {
    return std::string("I") + x.what();
  } catch (const LimitError& x) {
    return std::string("L") + x.what();
  } catch (const std::exception& x) {
    return std::string("E") + x.what();
  } catch (...) {
    return "Eunknown error";
  }
}

std::exception_ptr error_from(const std::string& text, int from) {
  const std::string what = text.size() > 1 ? text.substr(1) : "unknown error";
  const std::string note = " (rank " + std::to_string(from) + ")";
  if (!text.empty() && text[0] == 'I') return std::make_exception_ptr(InputError(what + note));
  if (!text.empty() && text[0] == 'L') return std::make_exception_ptr(LimitError(what + note));
  return std::make_exception_ptr(std::runtime_error(what + note));
}

// Every rank leaves run_tasks only when all have finished it. Without this a rank that got its
// last (empty) batch could start the caller's next run_tasks and send its first request while
// the root still serves the others in this one: the root would take that request as this
// call's, count the rank out twice and return before a slower rank's results arrived (they
// would then land in the next call as its results). A non-blocking barrier polled with short
// sleeps, so that finished ranks do not spin a core that the working ones need.
void leave_together() {
  MPI_Request request;
  MPI_Ibarrier(MPI_COMM_WORLD, &request);
  int done = 0;
  while (true) {
    MPI_Test(&request, &done, MPI_STATUS_IGNORE);
    if (done) return;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
}

// A worker rank: ask, run the batch on its threads, send the results with the next request.
void remote_worker(const TaskPool& pool) {
  std::string results;
  put_u64(results, 0);  // count
  put_u64(results, 0);  // busy microseconds
  while (true) {
    send_bytes(results, 0, kResults);
    MPI_Status status;
    MPI_Probe(0, kWork, MPI_COMM_WORLD, &status);
    const std::string work = receive_bytes(status);
    std::vector<std::size_t> batch;
    for (std::size_t at = 0; at < work.size();) batch.push_back(get_u64(work, at));
    if (batch.empty()) return;
    std::vector<std::string> out(batch.size());
    std::exception_ptr failure;
    std::mutex mutex;
    std::size_t next = 0;
    const auto t0 = Clock::now();
    auto worker = [&] {
      while (true) {
        std::size_t k;
        {
          std::lock_guard lock(mutex);
          if (failure || next >= batch.size()) return;
          k = next++;
        }
        try {
          out[k] = pool.run(batch[k]);
        } catch (...) {
          std::lock_guard lock(mutex);
          if (!failure) failure = std::current_exception();
          return;
        }
      }
    };
    const int threads = std::max(1, std::min<int>(pool.threads, static_cast<int>(batch.size())));
    std::vector<std::thread> extra;
    for (int t = 1; t < threads; ++t) extra.emplace_back(worker);
    worker();
    for (auto& t : extra) t.join();
    if (failure) {
      send_bytes(error_message(failure), 0, kError);
      return;
    }
    results.clear();
    put_u64(results, batch.size());
    put_u64(results, static_cast<std::uint64_t>(seconds_since(t0) * 1e6));
    for (std::size_t k = 0; k < batch.size(); ++k) {
      put_u64(results, batch[k]);
      put_u64(results, out[k].size());
      results += out[k];
    }
  }
}

// The root: its own threads work from the queue while the calling thread serves the other
// ranks, polling (a blocking receive would spin a core that the root's workers need).
TaskLoad run_root(const std::vector<std::size_t>& pending, const TaskPool& pool) {
  Shared shared;
  shared.queue.assign(pending.begin(), pending.end());
  shared.load.tasks.assign(static_cast<std::size_t>(g_ranks), 0);
  shared.load.busy_seconds.assign(static_cast<std::size_t>(g_ranks), 0.0);
  std::vector<std::thread> locals;
  for (int t = 0; t < std::max(1, pool.threads); ++t)
    locals.emplace_back(local_worker, std::cref(pool), std::ref(shared));
  int active = g_ranks - 1;
  while (active > 0) {
    int flag = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
    if (!flag) {
      std::this_thread::sleep_for(std::chrono::microseconds(200));
      continue;
    }
    const int from = status.MPI_SOURCE;
    const std::string message = receive_bytes(status);
    if (status.MPI_TAG == kError) {
      std::lock_guard lock(shared.mutex);
      shared.record(error_from(message, from));
      --active;
      continue;
    }
    std::string reply;
    {
      std::lock_guard lock(shared.mutex);
      try {
        std::size_t at = 0;
        const std::uint64_t count = get_u64(message, at);
        shared.load.busy_seconds[static_cast<std::size_t>(from)] += static_cast<double>(get_u64(message, at)) * 1e-6;
        shared.load.tasks[static_cast<std::size_t>(from)] += count;
        for (std::uint64_t k = 0; k < count; ++k) {
          const std::size_t task = get_u64(message, at);
          const std::size_t size = get_u64(message, at);
          if (at + size > message.size()) throw std::runtime_error("work_pool: truncated message");
          std::string result = message.substr(at, size);
          at += size;
          shared.finish(pool, task, std::move(result));
        }
      } catch (...) {
        shared.record(std::current_exception());
      }
      const std::size_t n = std::min(shared.queue.size(), batch_size(shared.queue.size(), g_ranks));
      for (std::size_t k = 0; k < n; ++k) {
        put_u64(reply, shared.queue.front());
        shared.queue.pop_front();
      }
    }
    send_bytes(reply, from, kWork);
    if (reply.empty()) --active;
  }
  for (auto& t : locals) t.join();
  if (shared.failure) std::rethrow_exception(shared.failure);
  return shared.load;
}

#endif

}  // namespace

void init_ranks(int& argc, char**& argv) {
#ifdef SWARMFORM_MPI
  // Only a process that a launcher started joins a job: a plain start stays one rank and
  // never pays for MPI's start-up.
  const bool launched = std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMIX_RANK") || std::getenv("PMI_RANK");
  if (!launched) return;
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &g_rank);
  MPI_Comm_size(MPI_COMM_WORLD, &g_ranks);
  g_mpi = true;
#else
  (void)argc;
  (void)argv;
#endif
}

void finish_ranks() {
#ifdef SWARMFORM_MPI
  if (g_mpi) MPI_Finalize();
  g_mpi = false;
#endif
}

void abort_ranks(int code) {
#ifdef SWARMFORM_MPI
  if (g_mpi && g_ranks > 1) {
    std::fflush(nullptr);
    MPI_Abort(MPI_COMM_WORLD, code);
  }
  finish_ranks();
#endif
  std::exit(code);
}

int rank() { return g_rank; }
int rank_count() { return g_ranks; }

bool mpi_built() {
#ifdef SWARMFORM_MPI
  return true;
#else
  return false;
#endif
}

std::size_t batch_size(std::size_t remaining, int ranks) {
  const std::size_t share = remaining / (4 * static_cast<std::size_t>(std::max(1, ranks)));
  return std::clamp<std::size_t>(share, 1, 16);
}

double TaskLoad::imbalance() const {
  if (busy_seconds.empty()) return 0;
  double total = 0, most = 0;
  for (double b : busy_seconds) {
    total += b;
    most = std::max(most, b);
  }
  return total > 0 ? most / (total / static_cast<double>(busy_seconds.size())) : 0;
}

TaskLoad run_tasks(const std::vector<std::size_t>& pending, const TaskPool& pool) {
#ifdef SWARMFORM_MPI
  if (g_mpi && g_ranks > 1) {
    if (g_rank != 0) {
      remote_worker(pool);
      leave_together();
      return {};
    }
    TaskLoad load;
    std::exception_ptr failure;
    try {
      load = run_root(pending, pool);
    } catch (...) {
      failure = std::current_exception();
    }
    leave_together();
    if (failure) std::rethrow_exception(failure);
    return load;
  }
#endif
  return run_local(pending, pool);
}

void share_from_root(std::string& text) {
#ifdef SWARMFORM_MPI
  if (g_mpi && g_ranks > 1) {
    std::uint64_t size = text.size();
    MPI_Bcast(&size, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD);
    text.resize(static_cast<std::size_t>(size));
    // In pieces below INT_MAX bytes (MPI counts are int).
    constexpr std::size_t piece = std::size_t{1} << 30;
    for (std::size_t at = 0; at < text.size(); at += piece)
      MPI_Bcast(text.data() + at, static_cast<int>(std::min(piece, text.size() - at)), MPI_BYTE, 0, MPI_COMM_WORLD);
  }
#else
  (void)text;
#endif
}

}  // namespace swarmform::support
