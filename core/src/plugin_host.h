// The host's side of the C plugin boundary (blockflow/plugin_abi.h): a plugin's block types
// made into the registry's, each block a Block whose methods call the plugin's functions.
#pragma once

#include "blockflow/plugin_abi.h"
#include "blockflow/registry.h"

namespace blockflow::detail {

// Checks the descriptor (version, sizes, required functions), calls its open() and adds its
// block types to `registry` under `origin`, all or nothing (register_blocks). Throws
// DiagramError naming origin.file.
void register_plugin(BlockRegistry& registry, const BlockOrigin& origin, const bf_plugin& plugin);

}  // namespace blockflow::detail
