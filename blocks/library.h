// The built-in block library, registered through the same BlockRegistry::add() that
// plugins use.
#pragma once

#include "blockflow/registry.h"

namespace blockflow {

// A RegisterBlocks function, like a plugin's.
void register_builtin_blocks(BlockRegistry& registry);

// A registry holding the built-in blocks, registered through register_blocks() as a
// plugin's are.
BlockRegistry builtin_registry();

}  // namespace blockflow
