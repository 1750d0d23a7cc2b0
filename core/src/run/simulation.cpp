#include "blockflow/simulator.h"

#include "run/executor.h"

namespace blockflow {

Simulation::Simulation(const CompiledModel& model, const SimulationOptions& options)
    : executor_(std::make_unique<detail::Executor>(model, options, stop_requested_)) {}

Simulation::~Simulation() = default;

RunSummary Simulation::run(LogSink* log, const Progress& progress) {
  return executor_->run(log, progress);
}

void Simulation::start(LogSink* log) {
  executor_->start(log);
}

bool Simulation::advance_to(double t, LogSink* log) {
  return executor_->advance(t, log);
}

void Simulation::refresh_outputs() {
  executor_->refresh_outputs();
}

RunSummary Simulation::finish() {
  return executor_->finish();
}

double Simulation::time() const {
  return executor_->time();
}

int Simulation::stage_parts() const {
  return executor_->stage_parts();
}

}  // namespace blockflow
