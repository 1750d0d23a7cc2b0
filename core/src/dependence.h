// What a block's outputs read at the same instant, from its declarations (DependsOn,
// Feedthrough): shared by the compiler's order and the run plan.
#pragma once

#include <cstddef>
#include <vector>

#include "blockflow/block.h"

namespace blockflow::detail {

// The inputs computed output `output` depends on, sorted, each once (a state output: none).
// Indices past the block's inputs are left out (the compiler reports them).
std::vector<int> inputs_of_output(const Block& block, std::size_t output);

// Per input: whether the block's output call reads it (an input some computed output
// depends on; for a block without outputs, which runs for its effect, its direct inputs).
std::vector<char> inputs_read_by_outputs(const Block& block);

}  // namespace blockflow::detail
