#pragma once
// Independent tasks (trials, search subtrees) spread over threads and, in a build with MPI
// started by mpirun, over the ranks of the job (docs/cluster.md). Rank 0, the root, hands out
// task indices in small batches as ranks ask for work (dynamic load balancing) and receives
// every result, so the caller on the root writes its run directory as results arrive.
// Everything MPI is inside work_pool.cpp; a build without MPI is always one rank.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace swarmform::support {

// Joins the MPI job when swarmform was built with MPI and started by mpirun (or srun);
// otherwise, and in a build without MPI, the process is the only rank. Call once, first.
void init_ranks(int& argc, char**& argv);
// Leaves the MPI job (no-op otherwise); call once, last.
void finish_ranks();
// Ends every rank of the job with `code` (an error on any rank); a plain exit otherwise.
[[noreturn]] void abort_ranks(int code);
int rank();        // 0 outside an MPI job
int rank_count();  // 1 outside an MPI job
inline bool is_root() { return rank() == 0; }
bool mpi_built();

// How many tasks the root hands a rank that asks, when `remaining` are left over `ranks`
// ranks: a quarter of a fair share, at least 1 and at most 16 (guided self-scheduling:
// large batches while much is left, single tasks at the end; docs/cluster.md).
std::size_t batch_size(std::size_t remaining, int ranks);

struct TaskPool {
  // Runs one task; called on any thread of any rank; the result travels to the root as text.
  std::function<std::string(std::size_t task)> run;
  // The root only, one call at a time, in the order results arrive. An exception stops the
  // handing out; run_tasks rethrows it once every rank has stopped.
  std::function<void(std::size_t task, std::string&& result)> done;
  int threads = 1;  // worker threads per rank
};

struct TaskLoad {
  std::vector<std::size_t> tasks;    // per rank: tasks run
  std::vector<double> busy_seconds;  // per rank: time spent in `run`
  // The busiest rank's busy time over the mean (1 = perfect balance; 0 when nothing ran).
  double imbalance() const;
};

// Every rank calls it (collectively). On the root, runs the tasks `pending` over all ranks and
// returns when they are done; the first error (of `run` on any rank, or of `done`) is rethrown
// after the other ranks stopped. On other ranks `pending` and `done` are not used; it returns
// when the root has no more work. The load is filled in on the root.
TaskLoad run_tasks(const std::vector<std::size_t>& pending, const TaskPool& pool);

// Every rank calls it (collectively): afterwards `text` on every rank is the root's. For
// searches whose next step depends on the results (the generations of optimise --objective
// grid, docs/cluster.md): every rank then takes the same next step. A no-op outside an MPI job.
void share_from_root(std::string& text);

}  // namespace swarmform::support
