// Run-time faults, each a SimulationError naming the block at its line: a signal that is
// not finite, a solver that cannot go on, a block whose code threw.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "block_failed.h"
#include "blockflow/error.h"
#include "run/executor.h"

namespace blockflow::detail {
namespace {

// A non-finite value in a message.
const char* non_finite_name(double v) {
  return std::isnan(v) ? "NaN" : v > 0 ? "+Inf" : "-Inf";
}

}  // namespace

std::string time_text(double t) {
  std::ostringstream text;
  text.precision(17);
  text << t;
  return text.str();
}

void Executor::check_outputs_finite(int b, double t) const {
  const CompiledBlock& cb = model_.blocks[static_cast<std::size_t>(b)];
  for (std::size_t p = 0; p < cb.outputs.size(); ++p) {
    for (int i = 0; i < cb.outputs[p].width; ++i) {
      const double v = signals_[static_cast<std::size_t>(cb.outputs[p].offset + i)];
      if (std::isfinite(v)) continue;
      std::ostringstream message;
      message.precision(17);
      message << "output '" << cb.block->outputs()[p].name << "'";
      if (cb.outputs[p].width > 1) message << "[" << i << "]";
      message << " of block '" << cb.name << "' (" << cb.type << ") is " << non_finite_name(v)
              << " at t = " << t;
      throw SimulationError(cb.where, message.str(), t);
    }
  }
}

void Executor::report_non_finite(double t) const {
  // In execution order the first non-finite output is where the fault started: every
  // block before it produced finite values.
  // Constant blocks first: they were computed first.
  for (int b : model_.execution_order) {
    if (model_.blocks[b].rate == kConstantRate) check_outputs_finite(b, t);
  }
  for (int b : model_.execution_order) {
    if (model_.blocks[b].rate != kConstantRate) check_outputs_finite(b, t);
  }
  // Else a state no output shows (its copy heads the signal buffer).
  for (const CompiledBlock& cb : model_.blocks) {
    for (int i = 0; i < cb.continuous_size; ++i) {
      const double v = signals_[cb.continuous_offset + i];
      if (std::isfinite(v)) continue;
      std::ostringstream message;
      message.precision(17);
      message << "continuous state " << i << " of block '" << cb.name << "' (" << cb.type << ") is "
              << non_finite_name(v) << " at t = " << t;
      throw SimulationError(cb.where, message.str(), t);
    }
  }
  throw SimulationError({model_.file, 0}, "a signal is not finite at t = " + time_text(t), t);
}

void Executor::solver_failed(const SolverFailure& failure, double t) const {
  std::string message = std::string(model_.solver) + " failed: " + failure.what();
  SourceLocation where{model_.file, 0};
  for (const CompiledBlock& cb : model_.blocks) {
    const int i = failure.worst_state();
    if (i >= cb.continuous_offset && i < cb.continuous_offset + cb.continuous_size) {
      message += "; the largest error estimate is in state " +
                 std::to_string(i - cb.continuous_offset) + " of block '" + cb.name + "' (" +
                 cb.type + ")";
      where = cb.where;
    }
  }
  throw SimulationError(where, message, t);
}

void Executor::block_threw() const {
  // Not a verdict of the engine's: a block's code threw (a plugin's, most likely).
  const auto threw =
      std::find_if(model_.blocks.begin(), model_.blocks.end(),
                   [&](const CompiledBlock& b) { return b.block.get() == calling_block_; });
  if (threw == model_.blocks.end()) throw;
  const CompiledBlock& b = *threw;
  // Its code threw; or it failed: a plugin's function said so, or it gave partial
  // derivatives the engine found wrong.
  const char* what = "threw";
  try {
    throw;
  } catch (const BlockFailed&) {
    what = "failed";
  } catch (...) {
  }
  std::ostringstream message;
  message.precision(17);
  message << "block '" << b.name << "' (" << b.type << ", " << b.origin << ") " << what
          << " at t = " << evaluation_.time << ": " << describe_exception();
  throw SimulationError(b.where, message.str(), evaluation_.time);
}

}  // namespace blockflow::detail
