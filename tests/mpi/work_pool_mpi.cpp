// Run under mpirun -np 3 (ctest cluster.work-pool-back-to-back): two run_tasks calls back to
// back, as optimise's final measurements make them, where rank 2's tasks are slow. Every
// result of both calls must reach the root in its own call. Before the ranks left run_tasks
// together (support/work_pool.cpp), rank 1 finished first, started the second call, and the
// root took its request as one of the first call's: the first call returned without rank 2's
// result, which then arrived in the second call as a result of it.
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "support/work_pool.hpp"

using namespace swarmform::support;

int main(int argc, char** argv) {
  init_ranks(argc, argv);
  if (rank_count() != 3) {
    if (is_root()) std::fprintf(stderr, "work_pool_mpi: run it with mpirun -np 3\n");
    finish_ranks();
    return 2;
  }
  int failures = 0;
  for (int call = 0; call < 2; ++call) {
    std::vector<std::string> results(is_root() ? 12 : 0);
    std::vector<std::size_t> pending;
    if (is_root())
      for (std::size_t t = 0; t < 12; ++t) pending.push_back(t);
    TaskPool pool;
    pool.run = [call](std::size_t task) {
      // The root's own tasks take a while, so the other ranks get some; rank 2's take longest.
      if (rank() == 0) std::this_thread::sleep_for(std::chrono::milliseconds(40));
      if (rank() == 2) std::this_thread::sleep_for(std::chrono::milliseconds(300));
      return std::to_string(call) + ":" + std::to_string(task);
    };
    pool.done = [&](std::size_t task, std::string&& r) { results.at(task) = r; };
    run_tasks(pending, pool);
    if (!is_root()) continue;
    for (std::size_t t = 0; t < results.size(); ++t) {
      const std::string want = std::to_string(call) + ":" + std::to_string(t);
      if (results[t] != want) {
        std::fprintf(stderr, "work_pool_mpi: call %d, task %zu: got '%s', expected '%s'\n", call, t,
                     results[t].c_str(), want.c_str());
        ++failures;
      }
    }
  }
  if (is_root()) std::printf("work_pool_mpi: %s\n", failures ? "FAILED" : "both calls complete, each with its own results");
  finish_ranks();
  return failures ? 1 : 0;
}
