// Parameter sweeps: the points to run, and running them on threads (or MPI ranks). Each
// run compiles the shared, read-only diagram with its own parameter values and simulates
// it with its own state; a point's result depends on nothing else, so the CSV is the same
// whatever the number of jobs.
#pragma once

#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "blockflow/compiler.h"
#include "blockflow/diagram.h"
#include "blockflow/registry.h"

namespace blockflow::runner {

// A bad --vary and the like: one line, ready to print.
class SweepError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One --vary: NAME=a:step:b (a, a+step, ... up to b), NAME=a:b (--samples: uniform in
// [a, b]) or NAME=v1,v2,... (those values, as written).
struct Variation {
  std::string name;
  std::vector<std::string> values;  // the grid or list; empty for a bare range a:b
  double low = 0, high = 0;         // the range, for --samples
  bool is_range = false;
};
Variation parse_variation(const std::string& text);

enum class Combination { kGrid, kZip, kSamples };

// The points, each a value (as text) per variation, in run order. Grid: every
// combination, the first variation slowest. Zip: the i-th value of each. Samples: `count`
// random points from `seed` (the same points on every machine).
std::vector<std::vector<std::string>> sweep_points(const std::vector<Variation>& variations,
                                                   Combination combination, long count,
                                                   std::uint64_t seed);

struct RunResult {
  std::vector<double> metrics;  // NaN where none (or the run failed)
  std::string status = "ok";    // or why the run failed
};

// What every worker shares, read-only.
struct SweepJob {
  const DiagramDefinition* diagram = nullptr;
  const BlockRegistry* registry = nullptr;
  CompileOptions options;                 // the command line's; the point's values are added
  std::vector<std::string> names;         // the varied parameters
  std::vector<std::string> metric_names;  // the diagram's, in order
  std::vector<std::vector<std::string>> points;
};

// The compile options of point i: the command line's, and the point's values as --vary's.
CompileOptions point_options(const SweepJob& job, std::size_t i);
// Compiles and runs point i.
RunResult run_point(const SweepJob& job, std::size_t i);

// Runs every point on `threads` threads; `done(count)` after each (from any thread, one at
// a time).
std::vector<RunResult> run_points(const SweepJob& job, int threads,
                                  const std::function<void(std::size_t)>& done);

// The sweep's CSV: run, the varied values, the metrics, status.
std::string sweep_csv(const SweepJob& job, const std::vector<RunResult>& results);

#ifdef BLOCKFLOW_WITH_MPI
// True when this process was started by mpirun (an MPI launcher's variables are set).
bool launched_by_mpi();
// This process's rank as the launcher says, before MPI starts (0 when not launched).
int launcher_rank();
// Runs the points over the MPI ranks: rank 0 hands out points one at a time (runs differ
// in length) and gathers the results, which it alone returns; the other ranks return an
// empty vector. `rank` is set to this process's rank.
std::vector<RunResult> run_points_mpi(const SweepJob& job, int& rank,
                                      const std::function<void(std::size_t)>& done);
#endif

}  // namespace blockflow::runner
