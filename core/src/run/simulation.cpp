#include "blockflow/simulator.h"

#include "run/executor.h"

namespace blockflow {

Simulation::Simulation(const CompiledModel& model, const SimulationOptions& options)
    : executor_(std::make_unique<detail::Executor>(model, options, stop_requested_)) {}

Simulation::~Simulation() = default;

RunSummary Simulation::run(LogSink* log, const Progress& progress) {
  return executor_->run(log, progress);
}

int Simulation::stage_parts() const {
  return executor_->stage_parts();
}

}  // namespace blockflow
