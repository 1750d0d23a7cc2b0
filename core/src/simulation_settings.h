// The run's settings: <simulation>'s attributes and the command line's options, read into
// the compiled model, each fault reported (the compile then fails at its end).
#pragma once

#include <optional>
#include <string>

#include "blockflow/compiler.h"
#include "blockflow/expression.h"
#include "blockflow/model.h"
#include "diagnostics.h"

namespace blockflow::detail {

class SimulationSettings {
 public:
  SimulationSettings(const DiagramDefinition& diagram, const CompileOptions& options,
                     Diagnostics& diagnostics)
      : diagram_(diagram), options_(options), diagnostics_(diagnostics) {}

  // Those that need only the diagram's parameters (`scope`): before the blocks.
  void read(const ExpressionScope& scope, CompiledModel& model);
  // Those that depend on the model: the default step, atol's length.
  void read_model_dependent(CompiledModel& model) const;
  // A run of more than 1e9 major steps is refused unless forced (throws DiagramError).
  void check_run_length(const CompiledModel& model) const;
  bool refuse_loops() const { return refuse_loops_; }  // algebraic_loops="error"

 private:
  std::optional<double> setting(const std::optional<std::string>& option,
                                const std::optional<std::string>& file, const char* name,
                                double fallback);
  SourceLocation place(const std::optional<std::string>& option) const;
  void read_error_control(CompiledModel& model);
  void read_algebraic_loops(CompiledModel& model);
  void read_event_guard(CompiledModel& model);

  const DiagramDefinition& diagram_;
  const CompileOptions& options_;
  Diagnostics& diagnostics_;
  const ExpressionScope* scope_ = nullptr;
  bool refuse_loops_ = false;
  bool atol_given_ = false;  // and read: its length is checked against the model
};

}  // namespace blockflow::detail
