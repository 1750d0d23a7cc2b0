// Compile step 1: diagram parameters into a scope, block attributes into ParameterValues.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "blockflow/diagram.h"
#include "blockflow/expression.h"
#include "blockflow/registry.h"

namespace blockflow::detail {

// Evaluates a block's attributes against its type's declarations: unknown attributes,
// missing required parameters and bad expressions are DiagramErrors at the block's line.
ParameterValues evaluate_block_parameters(const BlockDefinition& block, const BlockType& type,
                                          const ExpressionScope& scope);

// "block 'rate' (Gain)"
std::string describe(const BlockDefinition& block);

}  // namespace blockflow::detail
