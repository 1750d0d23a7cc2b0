// Compile step 1: diagram parameters into a scope, block attributes into ParameterValues.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "blockflow/diagram.h"
#include "blockflow/expression.h"
#include "blockflow/registry.h"

namespace blockflow::detail {

// Defines the diagram's parameters in `scope`, in the order written (each may use those
// before it); an override replaces a parameter's expression. Throws DiagramError.
void define_parameters(const DiagramDefinition& diagram,
                       const std::vector<std::pair<std::string, std::string>>& overrides,
                       ExpressionScope& scope);

// Evaluates a block's attributes against its type's declarations: unknown attributes,
// missing required parameters and bad expressions are DiagramErrors at the block's line.
ParameterValues evaluate_block_parameters(const BlockDefinition& block, const BlockType& type,
                                          const ExpressionScope& scope);

// "block 'rate' (Gain)"
std::string describe(const BlockDefinition& block);

}  // namespace blockflow::detail
