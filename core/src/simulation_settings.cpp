#include "simulation_settings.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "blockflow/solver.h"
#include "blockflow/text.h"

namespace blockflow::detail {
namespace {

constexpr double kMaxMajorSteps = 1e9;

}  // namespace

// A setting's value, `fallback` if it is not given, or none if it is at fault (reported).
std::optional<double> SimulationSettings::setting(const std::optional<std::string>& option,
                                                  const std::optional<std::string>& file,
                                                  const char* name, double fallback) {
  const SourceLocation where = option ? SourceLocation::command_line() : diagram_.simulation.where;
  const std::optional<std::string>& text = option ? option : file;
  if (!text) return fallback;
  try {
    return scope_->scalar(*text);
  } catch (const std::invalid_argument& e) {
    // Named as the user wrote it: --max-step on the command line, max_step in the file.
    std::string option_name = std::string("--") + name;
    std::replace(option_name.begin(), option_name.end(), '_', '-');
    diagnostics_.add(where,
                     (option ? option_name : std::string("simulation ") + name) + ": " + e.what());
    return std::nullopt;
  }
}

// Where a setting's faults are reported: the option's, else the <simulation> element.
SourceLocation SimulationSettings::place(const std::optional<std::string>& option) const {
  if (option) return SourceLocation::command_line();
  const SimulationDefinition& sim = diagram_.simulation;
  return sim.where.file.empty() ? diagram_.where : sim.where;
}

// Every setting, each fault reported. One that does not read keeps its default, and checks
// of other settings against it are skipped; one out of range is kept as written. Either
// way the compile fails at its end; before it, only the default step is derived from
// them. The step's default and atol's length depend on the model: read_model_dependent.
void SimulationSettings::read(const ExpressionScope& scope, CompiledModel& model) {
  scope_ = &scope;
  const SimulationDefinition& sim = diagram_.simulation;
  const std::optional<double> start = setting(std::nullopt, sim.start, "start", 0.0);
  const std::optional<double> stop = setting(options_.stop, sim.stop, "stop", 10.0);
  if (start) model.start_time = *start;
  if (stop) model.stop_time = *stop;
  if (stop && *stop < 0) {
    diagnostics_.add(place(options_.stop),
                     "negative stop time " + *(options_.stop ? options_.stop : sim.stop));
  } else if (start && stop && *stop < *start) {
    diagnostics_.add(place(options_.stop), "stop time is before the start time");
  }
  if (options_.step || sim.step) {
    const std::optional<double> step = setting(options_.step, sim.step, "step", 0);
    if (step && !(*step > 0)) {
      diagnostics_.add(place(options_.step), "the solver step must be positive");
    }
    if (step) model.step = *step;
  }
  model.solver = options_.solver.value_or(sim.solver.value_or("rk4"));
  read_error_control(model);
  if (!make_solver(model.solver, 0)) {
    const std::string known = join(solver_names(), ", ");
    diagnostics_.add(place(options_.solver), "unknown solver '" + model.solver + "'" +
                                                 did_you_mean(model.solver, solver_names()) +
                                                 " (known: " + known + ")");
  }
  read_algebraic_loops(model);
  read_event_guard(model);
}

void SimulationSettings::read_error_control(CompiledModel& model) {
  const SimulationDefinition& sim = diagram_.simulation;
  SolverSettings& s = model.solver_settings;
  const std::optional<double> rtol = setting(options_.rtol, sim.rtol, "rtol", s.rtol);
  if (rtol && (!(*rtol > 0) || *rtol >= 1)) {
    diagnostics_.add(place(options_.rtol), "rtol must be in (0, 1)");
  }
  if (rtol) s.rtol = *rtol;
  const std::optional<std::string>& atol = options_.atol ? options_.atol : sim.atol;
  if (atol) {
    try {
      const Eigen::VectorXd v = scope_->vector(*atol);
      s.atol.assign(v.data(), v.data() + v.size());
      atol_given_ = true;
    } catch (const std::invalid_argument& e) {
      diagnostics_.add(place(options_.atol),
                       std::string(options_.atol ? "--atol: " : "simulation atol: ") + e.what());
    }
    for (double a : s.atol) {
      if (!(a >= 0)) {
        diagnostics_.add(place(options_.atol), "atol must not be negative");
        break;
      }
    }
  }
  const std::optional<double> max_step =
      setting(options_.max_step, sim.max_step, "max_step", s.max_step);
  if (max_step && !(*max_step > 0)) {
    diagnostics_.add(
        place(options_.max_step),
        std::string(options_.max_step ? "--max-step" : "max_step") + " must be positive");
  }
  if (max_step) s.max_step = *max_step;
  const std::optional<double> initial_step =
      setting(std::nullopt, sim.initial_step, "initial_step", 0.0);
  const std::optional<std::string> no_option;  // settings that only the file gives
  if (initial_step && *initial_step < 0) {
    diagnostics_.add(place(no_option), "initial_step must not be negative");
  }
  if (initial_step) s.initial_step = *initial_step;
  if (options_.max_order || sim.max_order) {
    // SUNDIALS' orders: BDF 1 to 5, Adams 1 to 12; a higher one is the method's highest, and
    // other solvers have no order to cap (as atol is a fixed step's), so that --solver
    // can change the method of a file that sets it.
    const std::optional<double> order =
        setting(options_.max_order, sim.max_order, "max_order", 0.0);
    if (order && !(*order >= 1 && *order <= 12 && *order == std::floor(*order))) {
      diagnostics_.add(place(options_.max_order),
                       std::string(options_.max_order ? "--max-order" : "max_order") +
                           " is a whole number from 1 to 12 (cvode and ida go to 5 at most)");
    } else if (order) {
      s.max_order = static_cast<int>(*order);
    }
  }
  if (sim.zero_crossings && *sim.zero_crossings != "on" && *sim.zero_crossings != "off") {
    diagnostics_.add(place(no_option),
                     "zero_crossings is 'on' or 'off', not '" + *sim.zero_crossings + "'");
  }
  model.zero_crossings = sim.zero_crossings.value_or("on") == "on";
}

void SimulationSettings::read_algebraic_loops(CompiledModel& model) {
  const SimulationDefinition& sim = diagram_.simulation;
  const std::optional<std::string>& mode =
      options_.algebraic_loops ? options_.algebraic_loops : sim.algebraic_loops;
  if (mode && *mode != "solve" && *mode != "error") {
    diagnostics_.add(
        options_.algebraic_loops ? SourceLocation::command_line() : sim.where,
        std::string(options_.algebraic_loops ? "--algebraic-loops" : "algebraic_loops") +
            " is 'solve' or 'error', not '" + *mode + "'");
  }
  refuse_loops_ = mode.value_or("solve") == "error";
  const std::optional<double> tolerance =
      setting(std::nullopt, sim.algebraic_tolerance, "algebraic_tolerance", 1e-12);
  if (tolerance && (!(*tolerance > 0) || *tolerance >= 1)) {
    diagnostics_.add(sim.where, "algebraic_tolerance must be in (0, 1)");
  }
  if (tolerance) model.algebraic_tolerance = *tolerance;
  const std::optional<double> iterations =
      setting(std::nullopt, sim.algebraic_iterations, "algebraic_iterations", 50);
  if (iterations &&
      (!(*iterations >= 1 && *iterations <= 1e6) || *iterations != std::floor(*iterations))) {
    diagnostics_.add(sim.where, "algebraic_iterations must be a whole number from 1 to 1e6");
  } else if (iterations) {
    model.algebraic_iterations = static_cast<int>(*iterations);
  }
}

void SimulationSettings::read_event_guard(CompiledModel& model) {
  const SimulationDefinition& sim = diagram_.simulation;
  const std::optional<double> interval =
      setting(std::nullopt, sim.min_event_interval, "min_event_interval", 1e-10);
  if (interval && !(*interval >= 0 && *interval < 1e300)) {
    diagnostics_.add(sim.where, "min_event_interval must be a time of at least 0");
  } else if (interval) {
    model.min_event_interval = *interval;
  }
  const std::optional<double> events =
      setting(std::nullopt, sim.max_consecutive_events, "max_consecutive_events", 1000);
  if (events && (!(*events >= 1 && *events <= 1e9) || *events != std::floor(*events))) {
    diagnostics_.add(sim.where, "max_consecutive_events must be a whole number from 1 to 1e9");
  } else if (events) {
    model.max_consecutive_events = static_cast<long>(*events);
  }
}

// The settings that depend on the model: the default step (a thousandth of the run, but
// no longer than the fastest rate) and atol's length (one, or one per continuous state).
void SimulationSettings::read_model_dependent(CompiledModel& model) const {
  if (!options_.step && !diagram_.simulation.step) {
    double fallback = (model.stop_time - model.start_time) / 1000;
    for (const SampleTime& r : model.rates) fallback = std::min(fallback, r.period());
    if (!(fallback > 0)) fallback = 1e-3;
    model.step = fallback;
  }
  const std::vector<double>& atol = model.solver_settings.atol;
  const int n = model.continuous_state_size;
  if (atol_given_ && (atol.empty() || (atol.size() != 1 && static_cast<int>(atol.size()) != n))) {
    diagnostics_.add(place(options_.atol),
                     "atol needs one value, or one per continuous "
                     "state (" +
                         std::to_string(n) + ")");
  }
}

// A fixed-step run, or a fast rate, can ask for more steps than anyone means to wait for
// (stop="1e12"): refused unless forced. Error-controlled steps cannot be counted ahead.
void SimulationSettings::check_run_length(const CompiledModel& model) const {
  const double span = model.stop_time - model.start_time;
  double steps = 0;
  if (model.has_continuous_part && !is_error_controlled(model.solver)) {
    steps += span / model.step;
  }
  for (const SampleTime& r : model.rates) steps += span / r.period();
  if (steps > kMaxMajorSteps && !options_.force) {
    char count[32];
    std::snprintf(count, sizeof count, "%.3g", steps);
    throw DiagramError(
        diagram_.simulation.where.file.empty() ? diagram_.where : diagram_.simulation.where,
        std::string("the run would take about ") + count +
            " major steps (more than 1e9); shorten it, or pass --force");
  }
}

}  // namespace blockflow::detail
