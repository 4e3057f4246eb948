#include "cli/distribute.h"

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>
#include <new>
#include <optional>
#include <sstream>
#include <thread>
#include <vector>

#include "cli/cli.h"
#include "geometry/errors.h"

#ifdef ECHOLOC_HAVE_MPI
#include <mpi.h>
#endif

namespace echoloc {
namespace {

struct Job {
  bool active = false;  // MPI_Init was called (a launcher started this process)
  int rank = 0, size = 1;
  bool agreed = false;  // the ranks have met in agree() (distribute, or the end of run_job)
};

Job& job() {
  static Job j;
  return j;
}

void run_here(int n, const TaskWork& work, const TaskSink& sink) {
  for (int i = 0; i < n; ++i) sink(i, work(i));
}

}  // namespace

bool output_rank() { return job().rank == 0; }
int job_size() { return job().size; }

#ifndef ECHOLOC_HAVE_MPI

void distribute(int n, const TaskWork& work, const TaskSink& sink) { run_here(n, work, sink); }

int run_job(int argc, char** argv, std::ostream& out, std::ostream& err) { return run_cli(argc, argv, out, err); }

#else

namespace {

// A task's failure as it travels between ranks: its type ('I' InputError, 'C' ConfigError, 'E'
// any other) and message.
struct Failure {
  int index = -1;
  char kind = 'E';
  std::string message;
};

// Inside a catch block: the exception in flight as a Failure of task `index`.
Failure current_failure(int index) {
  try {
    throw;
  } catch (const InputError& e) {
    return {index, 'I', e.what()};
  } catch (const ConfigError& e) {
    return {index, 'C', e.what()};
  } catch (const std::bad_alloc&) {
    return {index, 'E', "out of memory"};
  } catch (const std::exception& e) {
    return {index, 'E', e.what()};
  } catch (...) {
    return {index, 'E', "unknown error"};
  }
}

[[noreturn]] void rethrow(const Failure& f) {
  if (f.kind == 'I') throw InputError(f.message);
  if (f.kind == 'C') throw ConfigError(f.message);
  throw Error(f.message);
}

constexpr int kToLeader = 1, kToWorker = 2;  // message tags
enum Kind : char { kReady = 'R', kResult = 'D', kFailed = 'F' };
constexpr auto kPoll = std::chrono::microseconds(200);

// Waits for a request by polling with short sleeps: Open MPI's blocking calls spin a core at
// full speed, and with one core per rank that core is the one rank 0's own work runs on.
void wait(MPI_Request& request) {
  for (int done = 0;;) {
    MPI_Test(&request, &done, MPI_STATUS_IGNORE);
    if (done) return;
    std::this_thread::sleep_for(kPoll);
  }
}

// A message to the leader: kind, failure kind, task index (4 bytes), then the payload.
std::string pack(Kind kind, char failure_kind, int index, const std::string& payload) {
  std::string m(6, '\0');
  m[0] = kind;
  m[1] = failure_kind;
  std::memcpy(m.data() + 2, &index, 4);
  return m + payload;
}

void send_to_leader(const std::string& message) {
  MPI_Request r;
  MPI_Isend(message.data(), static_cast<int>(message.size()), MPI_CHAR, 0, kToLeader, MPI_COMM_WORLD, &r);
  wait(r);
}

bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(v)) return true;
  return false;
}

// Every rank says whether it is fine; when one is not, rank 0 learns the message of the
// lowest-numbered rank that is not. A collective: each rank calls it once per command (from
// distribute(), or at the end of run_job() if the command never got there).
struct Agreement {
  bool ok = true;
  int rank = -1;
  std::string message;
};

Agreement agree(bool ok, const std::string& message) {
  Job& j = job();
  j.agreed = true;
  int mine = ok, all = 0;
  MPI_Request r;
  MPI_Iallreduce(&mine, &all, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD, &r);
  wait(r);
  if (all) return {};
  constexpr int kLength = 1024;
  std::vector<char> line(kLength, '\0'), lines(j.rank == 0 ? std::size_t(kLength) * j.size : 1);
  line[0] = ok ? '+' : '-';
  std::memcpy(line.data() + 1, message.data(), std::min<std::size_t>(message.size(), kLength - 2));
  MPI_Igather(line.data(), kLength, MPI_CHAR, lines.data(), kLength, MPI_CHAR, 0, MPI_COMM_WORLD, &r);
  wait(r);
  Agreement a{false, -1, ""};
  if (j.rank == 0)
    for (int k = 0; k < j.size && a.rank < 0; ++k)
      if (lines[std::size_t(k) * kLength] == '-') a = {false, k, std::string(&lines[std::size_t(k) * kLength + 1])};
  return a;
}

// Rank 0: hands out task indices in order, one per request, works through tasks on a thread of
// its own meanwhile, and passes results to the sink in index order as they become contiguous.
void lead(int n, const TaskWork& work, const TaskSink& sink) {
  std::mutex mutex;
  std::map<int, std::string> finished;  // results not yet passed to the sink
  std::optional<Failure> failure;       // the failed task of lowest index
  std::atomic<int> next{0};
  std::atomic<bool> stop{false}, own_done{false};
  const auto fail = [&](Failure f) {
    std::lock_guard<std::mutex> lock(mutex);
    if (!failure || f.index < failure->index) failure = std::move(f);
    stop = true;
  };
  const auto take = [&]() -> int {
    if (stop) return -1;
    const int i = next.fetch_add(1);
    return i < n ? i : -1;
  };
  std::thread own([&] {
    for (int i; (i = take()) >= 0;) {
      try {
        std::string result = work(i);
        std::lock_guard<std::mutex> lock(mutex);
        finished.emplace(i, std::move(result));
      } catch (...) {
        fail(current_failure(i));
      }
    }
    own_done = true;
  });
  int written = 0;
  const auto flush = [&] {
    for (;;) {
      std::string result;
      {
        std::lock_guard<std::mutex> lock(mutex);
        const auto it = finished.find(written);
        if (failure || it == finished.end()) return;
        result = std::move(it->second);
        finished.erase(it);
      }
      try {
        sink(written, std::move(result));
      } catch (...) {
        fail(current_failure(written));
      }
      ++written;
    }
  };
  std::vector<char> buffer;
  for (int workers = job().size - 1; workers > 0 || !own_done;) {
    flush();
    int arrived = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, kToLeader, MPI_COMM_WORLD, &arrived, &status);
    if (!arrived) {
      std::this_thread::sleep_for(kPoll);
      continue;
    }
    int count = 0;
    MPI_Get_count(&status, MPI_CHAR, &count);
    buffer.resize(std::max(count, 6));
    MPI_Recv(buffer.data(), count, MPI_CHAR, status.MPI_SOURCE, kToLeader, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    int index = -1;
    std::memcpy(&index, buffer.data() + 2, 4);
    std::string payload(buffer.data() + 6, buffer.data() + std::max(count, 6));
    if (buffer[0] == kResult) {
      std::lock_guard<std::mutex> lock(mutex);
      finished.emplace(index, std::move(payload));
    } else if (buffer[0] == kFailed) {
      fail({index, buffer[1], std::move(payload)});
    }
    const int task = take();
    MPI_Send(&task, 1, MPI_INT, status.MPI_SOURCE, kToWorker, MPI_COMM_WORLD);  // 4 bytes: sent eagerly
    if (task < 0) --workers;
  }
  own.join();
  flush();
  if (failure) rethrow(*failure);
}

// Other ranks: ask for a task, do it, send the result with the next request, until told to stop.
void follow(const TaskWork& work) {
  std::string message = pack(kReady, ' ', -1, "");
  for (;;) {
    send_to_leader(message);
    int task = -1;
    MPI_Request r;
    MPI_Irecv(&task, 1, MPI_INT, 0, kToWorker, MPI_COMM_WORLD, &r);
    wait(r);
    if (task < 0) return;
    try {
      message = pack(kResult, ' ', task, work(task));
    } catch (...) {
      const Failure f = current_failure(task);
      message = pack(kFailed, f.kind, task, f.message);
    }
  }
}

// The last line of what run_cli wrote to err, without its "echoloc: ".
std::string last_line(const std::string& text) {
  std::string s = text;
  while (!s.empty() && s.back() == '\n') s.pop_back();
  s = s.substr(s.rfind('\n') == std::string::npos ? 0 : s.rfind('\n') + 1);
  return s.rfind("echoloc: ", 0) == 0 ? s.substr(9) : s;
}

}  // namespace

void distribute(int n, const TaskWork& work, const TaskSink& sink) {
  const Job& j = job();
  if (!j.active || j.size == 1) return run_here(n, work, sink);
  const Agreement a = agree(true, "");
  if (!a.ok) throw Error("rank " + std::to_string(a.rank) + ": " + a.message);
  if (j.rank == 0)
    lead(n, work, sink);
  else
    follow(work);
}

int run_job(int argc, char** argv, std::ostream& out, std::ostream& err) {
  if (!launched_by_mpi()) return run_cli(argc, argv, out, err);
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);  // only the main thread calls MPI
  Job& j = job();
  j.active = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &j.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &j.size);
  const bool leader = j.rank == 0;
  const std::string command = argc > 1 ? argv[1] : "";
  std::ostringstream quiet_out, quiet_err;  // what the other ranks would print
  int status = 0;
  if (leader || command == "batch" || command == "evaluate")
    status = run_cli(argc, argv, leader ? out : quiet_out, leader ? err : quiet_err);
  out.flush();
  if (!j.agreed) {
    const Agreement a = agree(status == 0, last_line(quiet_err.str()));
    if (leader && status == 0 && !a.ok) {
      err << "echoloc: rank " << a.rank << ": " << a.message << "\n";
      status = 1;
    }
  }
  int job_status = status;
  MPI_Request r;
  MPI_Iallreduce(&status, &job_status, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD, &r);
  wait(r);
  MPI_Finalize();
  return job_status;
}

#endif

}  // namespace echoloc
