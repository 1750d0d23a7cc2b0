// The sweep over MPI ranks (built with -DBLOCKFLOW_MPI=ON): rank 0 hands out one point at
// a time to whichever rank asks (a dynamic queue: runs differ in length) and gathers the
// results; the other ranks compute. Every rank builds the same points from the same
// command line, so only indices travel.
#include <mpi.h>

#include <cstdlib>
#include <limits>

#include "sweep.h"

namespace blockflow::runner {
namespace {

enum Tag : int { kReady = 1, kWork = 2, kMetrics = 3, kStatus = 4 };
constexpr long kNoMoreWork = -1;

// MPI_Init once, MPI_Finalize at exit.
struct MpiSession {
  MpiSession() {
    int initialized = 0;
    MPI_Initialized(&initialized);
    if (!initialized) MPI_Init(nullptr, nullptr);
  }
  ~MpiSession() {
    int finalized = 0;
    MPI_Finalized(&finalized);
    if (!finalized) MPI_Finalize();
  }
};

void worker(const SweepJob& job) {
  MPI_Send(nullptr, 0, MPI_CHAR, 0, kReady, MPI_COMM_WORLD);
  for (;;) {
    long index = kNoMoreWork;
    MPI_Recv(&index, 1, MPI_LONG, 0, kWork, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (index == kNoMoreWork) return;
    const RunResult r = run_point(job, static_cast<std::size_t>(index));
    // [index, metrics...], then the status text.
    std::vector<double> message{static_cast<double>(index)};
    message.insert(message.end(), r.metrics.begin(), r.metrics.end());
    MPI_Send(message.data(), static_cast<int>(message.size()), MPI_DOUBLE, 0, kMetrics,
             MPI_COMM_WORLD);
    MPI_Send(r.status.data(), static_cast<int>(r.status.size()), MPI_CHAR, 0, kStatus,
             MPI_COMM_WORLD);
  }
}

std::vector<RunResult> coordinator(const SweepJob& job, int ranks,
                                   const std::function<void(std::size_t)>& done) {
  std::vector<RunResult> results(job.points.size());
  std::size_t next = 0, finished = 0;
  int working = ranks - 1;
  auto hand_out = [&](int rank) {
    long index = kNoMoreWork;
    if (next < job.points.size()) index = static_cast<long>(next++);
    if (index == kNoMoreWork) --working;
    MPI_Send(&index, 1, MPI_LONG, rank, kWork, MPI_COMM_WORLD);
  };
  while (working > 0) {
    MPI_Status status;
    MPI_Probe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &status);
    const int rank = status.MPI_SOURCE;
    if (status.MPI_TAG == kReady) {
      MPI_Recv(nullptr, 0, MPI_CHAR, rank, kReady, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      hand_out(rank);
      continue;
    }
    std::vector<double> message(job.metric_names.size() + 1);
    MPI_Recv(message.data(), static_cast<int>(message.size()), MPI_DOUBLE, rank, kMetrics,
             MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    MPI_Status text_status;
    MPI_Probe(rank, kStatus, MPI_COMM_WORLD, &text_status);
    int length = 0;
    MPI_Get_count(&text_status, MPI_CHAR, &length);
    std::string text(static_cast<std::size_t>(length), '\0');
    MPI_Recv(text.data(), length, MPI_CHAR, rank, kStatus, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    RunResult& r = results[static_cast<std::size_t>(message[0])];
    r.metrics.assign(message.begin() + 1, message.end());
    r.status = std::move(text);
    if (done) done(++finished);
    hand_out(rank);
  }
  return results;
}

}  // namespace

bool launched_by_mpi() {
  for (const char* variable : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"}) {
    if (std::getenv(variable) != nullptr) return true;
  }
  return false;
}

int launcher_rank() {
  for (const char* variable : {"OMPI_COMM_WORLD_RANK", "PMI_RANK", "PMIX_RANK"}) {
    if (const char* value = std::getenv(variable)) return std::atoi(value);
  }
  return 0;
}

std::vector<RunResult> run_points_mpi(const SweepJob& job, int& rank,
                                      const std::function<void(std::size_t)>& done) {
  static MpiSession session;  // finalized at exit, after every rank's last message
  int ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  if (ranks == 1) return run_points(job, 1, done);  // mpirun -n 1: no one to hand out to
  if (rank != 0) {
    worker(job);
    return {};
  }
  return coordinator(job, ranks, done);
}

}  // namespace blockflow::runner
