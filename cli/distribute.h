#pragma once
// Spreading the segments of `batch` and `evaluate` over the processes of an MPI job (Open MPI
// under mpirun or srun; docs/mpi.md). Every rank loads the inputs once; rank 0 hands out task
// indices one at a time to whichever rank asks (segments differ 100x in cost, so fixed blocks
// would leave ranks idle), works on tasks itself on a second thread, and passes the results to
// its sink in index order: rank 0 writes what one process would write. Without MPI (not built
// with it, or not started by a launcher) the same calls run every task in this process, in
// order. Internal to cli/: MPI is process plumbing, and no library below knows of it.
#include <functional>
#include <iosfwd>
#include <string>

namespace echoloc {

// Task `index`'s result, as bytes (a JSON line, an encoded outcome). May throw InputError,
// ConfigError or Error: the job then fails with that message.
using TaskWork = std::function<std::string(int index)>;
// Receives every result on the output rank, in order of index.
using TaskSink = std::function<void(int index, std::string&& result)>;

// True in the process that writes the output: rank 0 of an MPI job, or a process on its own.
bool output_rank();
// Processes in the job (1 without MPI).
int job_size();

// Runs work(0..n-1) across the job and sink() on the output rank in index order. Every rank
// must call it (with the same n). The first failure (lowest index) is thrown on the output rank
// with its type and message, after every rank has stopped; the other ranks return (their
// callers then return too: only the output rank writes).
void distribute(int n, const TaskWork& work, const TaskSink& sink);

// main(): run_cli in an MPI job when a launcher started this process (mpirun, srun), else
// run_cli on its own. In a job, only the output rank prints; commands that do not spread
// (everything but batch and evaluate) run on rank 0 alone; a rank failing before the segments
// are handed out fails the job with its message; every rank exits with the job's status.
int run_job(int argc, char** argv, std::ostream& out, std::ostream& err);

}  // namespace echoloc
