// The host's side of the C plugin boundary (blockflow/plugin_abi.h): a plugin's block types
// made into the registry's, each block a Block whose methods call the plugin's functions.
#pragma once

#include <stdexcept>
#include <string>

#include "blockflow/plugin_abi.h"
#include "blockflow/registry.h"

namespace blockflow::detail {

// A plugin's function returned BF_ERROR at run time, saying why: the block "failed", where
// an exception escaping its code (BF_EXCEPTION) "threw".
class PluginCallFailed : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The table of functions every plugin is given.
const bf_host& plugin_host();

// Checks the descriptor (version, sizes, required functions), calls its open() and adds its
// block types to `registry` under `origin`, all or nothing (register_blocks). Throws
// DiagramError naming origin.file.
void register_plugin(BlockRegistry& registry, const BlockOrigin& origin, const bf_plugin& plugin);

}  // namespace blockflow::detail
