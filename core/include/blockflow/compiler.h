// Diagram definition -> compiled model. Checks everything that can be checked before a
// run: connections, widths, sample times, algebraic loops, parameters, settings.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "blockflow/diagram.h"
#include "blockflow/export.h"
#include "blockflow/model.h"
#include "blockflow/registry.h"

BLOCKFLOW_API_BEGIN

namespace blockflow {

// Settings given outside the diagram (the runner's options); they win over the file's.
struct CompileOptions {
  std::vector<ParameterOverride> parameter_overrides;  // --set NAME=EXPR, --vary's values
  std::optional<std::string> stop;
  std::optional<std::string> solver;
  std::optional<std::string> step;
  std::optional<std::string> rtol;
  std::optional<std::string> atol;
  std::optional<std::string> max_step;         // error-controlled solvers' longest step
  std::optional<std::string> max_order;        // cvode, cvode_adams, ida
  std::optional<std::string> algebraic_loops;  // "solve" or "error"
  bool force = false;  // run even when the run would take more than 1e9 major steps
};

// Throws DiagramError listing the faults found, each with the file and line of the element
// at fault (in file order, at most 20; see docs/diagram-format.md).
CompiledModel compile(const DiagramDefinition& diagram, const BlockRegistry& registry,
                      const CompileOptions& options = {});
// The same, taking the diagram's blocks and connections instead of copying them: a large
// diagram's definition is freed as the model is built (a 300 000-block one is 150 MiB).
CompiledModel compile(DiagramDefinition&& diagram, const BlockRegistry& registry,
                      const CompileOptions& options = {});

// Vertices (a model's output calls) sorted so that every one comes after those whose
// outputs it reads at the same instant; `edges` are (driver, reader) pairs. `loops` lists
// each algebraic loop found (its vertices, in index order); with loops, the order holds
// each loop's vertices side by side, after everything the loop reads from outside it.
struct ExecutionOrder {
  std::vector<int> order;
  std::vector<std::vector<int>> loops;
};
ExecutionOrder sort_by_feedthrough(int block_count, const std::vector<std::pair<int, int>>& edges);

}  // namespace blockflow

BLOCKFLOW_API_END
