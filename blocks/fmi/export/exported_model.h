// A diagram as an exported FMU's model (docs/fmi.md, "Export"): its top-level inports and
// outports are the FMU's inputs and outputs, its scalar top-level parameters the FMU's
// parameters, and the diagram's own solver takes it from one communication point to the
// next (co-simulation). Used by `blockflow export-fmu`, to check the diagram and write its
// modelDescription.xml, and inside the FMU's binary, to run it.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "blockflow/diagram.h"
#include "blockflow/model.h"
#include "blockflow/registry.h"
#include "blockflow/simulator.h"

namespace blockflow::fmi {

// Inside the FMU's resources directory: the diagram's files under model/, as they lie
// below the directory that holds them all, and this file naming the top-level one (its path
// from resources/, on one line).
inline constexpr const char* kExportedDiagramIndex = "blockflow-diagram.txt";

// A whole file's bytes (a diagram, the FMU's binary); std::runtime_error naming it if it
// cannot be read.
std::string file_bytes(const std::string& path);

// What modelDescription.xml names the FMU's make by (guid, instantiationToken): a hash of
// the diagram as exported, which the binary checks against the one it is given.
std::string instantiation_token(const std::string& diagram_text);

struct ExportedVariable {
  // A parameter written as a number is the master's to set; one written as an expression of
  // others ("sqrt(k / m)") is calculated from them.
  enum class Causality { kIndependent, kParameter, kCalculatedParameter, kInput, kOutput };
  std::string name;
  Causality causality = Causality::kInput;
  double start = 0;        // a parameter's value as the diagram gives it; an input's 0
  std::string expression;  // a parameter's, as written
  // An output's direct feedthrough: the inputs (their indices among the variables) whose
  // value at an instant its value at that instant depends on.
  std::vector<std::size_t> depends_on;
};

class ExportedModel {
 public:
  // Reads the diagram and compiles it once (start and stop as it says), so that a fault
  // is reported when the FMU is made, not when it runs: DiagramError, naming the element.
  explicit ExportedModel(const std::string& diagram_file);
  ~ExportedModel();
  ExportedModel(const ExportedModel&) = delete;
  ExportedModel& operator=(const ExportedModel&) = delete;

  const std::string& name() const { return diagram_name_; }
  double default_start() const { return default_start_; }
  double default_stop() const { return default_stop_; }
  double step() const { return step_; }  // the solver's, or its default
  // In value-reference order: time (0), the inputs, the outputs, the parameters.
  const std::vector<ExportedVariable>& variables() const { return variables_; }

  // A parameter's value before start(), an input's at any time.
  void set(std::size_t variable, double value);
  // An output's value is that at the current communication point (after an input set
  // there, computed again: a direct path shows it at once).
  double get(std::size_t variable);

  // Compiles the diagram with the parameters as set and starts the run at `start`, to run
  // until `stop` (none: as far as the master asks).
  void start(double start, std::optional<double> stop);
  bool started() const { return started_; }
  // Before start(), during a master's initialization: the outputs and calculated
  // parameters at `start` as the parameters and inputs now set give them (a run begun for
  // the purpose, begun again after a parameter changes).
  void preview(double start, std::optional<double> stop);
  // From the current communication point `t` to t + h; false when the run ended before
  // (at its stop time or by a block's stop_run()), at time().
  bool do_step(double t, double h);
  double time() const;
  // The run ended by the master (Terminate): its resources released; values still readable.
  void finish();
  // Back to before start(), the parameters and inputs as the diagram gives them.
  void reset();

 private:
  // The calculated parameters' values from the others' as set (before a run starts).
  void calculate_parameters();
  // Each output's depends_on, from the compiled model's per-output feedthrough.
  void find_dependencies(const CompiledModel& model);
  void begin_run(double start, std::optional<double> stop);

  std::string file_;
  std::string diagram_name_;
  double default_start_ = 0;
  double default_stop_ = 0;
  double step_ = 0;
  DiagramDefinition definition_;  // the top-level ports as blocks
  std::vector<ExportedVariable> variables_;
  std::vector<double> values_;  // per variable: what the port blocks read and write
  BlockRegistry registry_;
  std::unique_ptr<CompiledModel> model_;
  std::unique_ptr<Simulation> simulation_;
  bool inputs_changed_ = false;
  bool started_ = false;  // start(): the parameters fixed
  double end_time_ = 0;   // where finish() found the run
};

}  // namespace blockflow::fmi
