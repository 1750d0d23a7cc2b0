// A diagram as written: blocks, connections, logs and settings, with the place each was
// written. The loader produces it; the compiler checks it and turns it into a model.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "blockflow/error.h"
#include "blockflow/export.h"

BLOCKFLOW_API_BEGIN

namespace blockflow {

struct ParameterDefinition {
  std::string name;
  std::string expression;
  SourceLocation where;
  std::string option = {};  // from the command line: the option ("--set", "--vary")
};

struct BlockDefinition {
  std::string type;
  std::string name;
  // The block's parameters in the order written: (attribute name, expression).
  std::vector<std::pair<std::string, std::string>> parameters;
  SourceLocation where;
  // Per parameter, the line its attribute is written on, where the element spans several
  // lines (empty: all on where's line), so that a fault in one is reported there.
  std::vector<int> parameter_lines;
  // Its <set> children, and `--set PATH.NAME` naming it: the settings of a block whose
  // parameters are not its type's but its file's (an FMU's; BlockType::takes_settings).
  std::vector<ParameterDefinition> sets;

  SourceLocation where_of(std::string_view parameter) const {
    for (std::size_t i = 0; i < parameter_lines.size() && i < parameters.size(); ++i) {
      if (parameters[i].first == parameter) return {where.file, parameter_lines[i]};
    }
    return where;
  }
};

struct ConnectionDefinition {
  std::string from;  // an output: "block", "block.NAME" or "block.N" (1-based)
  std::string to;    // an input, written the same way
  SourceLocation where;
};

struct LogDefinition {
  std::string signal;  // an output port reference
  std::string name;    // the CSV column; the signal reference when empty
  std::string every;   // an expression; empty: every major step
  SourceLocation where;
};

// A diagram parameter set from outside the file: NAME=EXPR for the diagram's own,
// PATH.NAME=EXPR for a subsystem's; `option` is what the user wrote it with, for errors.
struct ParameterOverride {
  std::string name;
  std::string expression;
  std::string option = "--set";
};

// <metric name="ss_error" signal="e" reduce="max_abs" from="10" to="20"/> (see metrics.h).
// Read from the top-level diagram only, like <simulation>.
struct MetricDefinition {
  std::string name;
  std::string signal;  // an output port reference, one element wide
  std::string reduce;  // max, min, ..., settling_time (see metrics.h)
  std::string from;    // expressions; empty: the run's start, its stop
  std::string to;
  std::string band;    // settling_time's band (expression); empty: 0.02
  std::string target;  // a step response's final value (expression); empty: the signal's last
  SourceLocation where;
};

// <figure name="tracking" file="tracking.png" title="..."> with one <plot> per panel, the
// panels stacked on a shared time axis. Drawn by the runner after a run, with gnuplot.
struct PlotDefinition {
  std::vector<std::string> signals;  // log column names
  std::string ylabel;
  std::string title;
  std::optional<std::pair<double, double>> yrange;  // none: fitted to the curves
  SourceLocation where;
};
struct FigureDefinition {
  std::string name;
  std::string file;  // .png, .svg or .pdf; relative to the CSV's directory
  std::string title;
  std::vector<PlotDefinition> plots;
  SourceLocation where;
};

struct SimulationDefinition {
  std::optional<std::string> start;
  std::optional<std::string> stop;
  std::optional<std::string> solver;
  std::optional<std::string> step;
  std::optional<std::string> rtol;  // error-controlled solvers
  std::optional<std::string> atol;  // one value, or one per continuous state
  std::optional<std::string> max_step;
  std::optional<std::string> initial_step;
  std::optional<std::string> max_order;        // cvode, cvode_adams, ida
  std::optional<std::string> zero_crossings;   // "on" (default) or "off"
  std::optional<std::string> algebraic_loops;  // "solve" (default) or "error"
  std::optional<std::string> algebraic_tolerance;
  std::optional<std::string> algebraic_iterations;
  std::optional<std::string> min_event_interval;  // Zeno guard: see docs/events.md
  std::optional<std::string> max_consecutive_events;
  SourceLocation where;
};

// <requires plugin="NAME"/>: the diagram uses block types of plugin NAME. Only checked:
// a diagram never loads code; the user names the plugins to load.
struct PluginRequirement {
  std::string plugin;
  SourceLocation where;
};

struct PortDefinition {
  std::string name;
  SourceLocation where;
};

struct DiagramDefinition;

// Which changes of a trigger signal run a triggered subsystem: from <= 0 to > 0 (rising),
// from > 0 to <= 0 (falling), or both.
enum class TriggerEdge { kRising, kFalling, kEither };

// <subsystem name="plant" file="servo_lugre.xml"> with <set> children, or an inline one
// with the elements of a diagram. Flattened by compile(): it costs nothing at run time.
struct SubsystemDefinition {
  std::string name;
  std::string file;                               // empty for an inline subsystem
  std::vector<ParameterDefinition> sets;          // <set name value>: evaluated outside
  std::shared_ptr<const DiagramDefinition> body;  // inline: the contents
  // An enabled subsystem (docs/events.md): it runs while this signal of the enclosing
  // diagram is positive; its states and outputs are held while it is not, unless reset.
  std::optional<std::string> enable;
  bool reset_states_when_enabling = false;   // states_when_enabling="reset"
  bool reset_outputs_when_disabled = false;  // outputs_when_disabled="reset": 0
  // A triggered subsystem: its blocks run once at each `edge` of this signal of the
  // enclosing diagram, and hold their outputs in between.
  std::optional<std::string> trigger;
  TriggerEdge edge = TriggerEdge::kRising;
  SourceLocation where;
};

struct DiagramDefinition {
  std::string name;
  SourceLocation where;
  std::vector<PluginRequirement> requirements;
  std::vector<ParameterDefinition> parameters;  // a subsystem's: its interface, with defaults
  SimulationDefinition simulation;              // ignored when used as a subsystem
  std::vector<PortDefinition> inports;          // a subsystem's ports
  std::vector<PortDefinition> outports;
  std::vector<BlockDefinition> blocks;
  std::vector<SubsystemDefinition> subsystems;
  std::vector<ConnectionDefinition> connections;
  std::vector<LogDefinition> logs;
  std::vector<MetricDefinition> metrics;  // top level only
  std::vector<FigureDefinition> figures;  // top level only
};

// Reads a diagram file (format 1). Throws DiagramError for malformed XML and for unknown
// elements or attributes of the format itself; block parameters are checked by compile().
DiagramDefinition load_diagram_file(const std::string& path);
// The same from text; `file_name` is used in error messages.
DiagramDefinition load_diagram_text(const std::string& text, const std::string& file_name);

}  // namespace blockflow

BLOCKFLOW_API_END
