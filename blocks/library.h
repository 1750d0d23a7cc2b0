// The built-in block library, registered through the same BlockRegistry::add() that
// plugins use.
#pragma once

#include "blockflow/registry.h"

namespace blockflow {

void register_builtin_blocks(BlockRegistry& registry);

// A registry holding the built-in blocks.
BlockRegistry builtin_registry();

}  // namespace blockflow
