// Loading block libraries into a registry: the built-in one (linked in) and plugins
// (shared libraries named by the user, never by a diagram).
#pragma once

#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "blockflow/export.h"
#include "blockflow/registry.h"

BLOCKFLOW_API_BEGIN

namespace blockflow {

// Calls `function` to register one library's block types under `origin`. All or nothing:
// if the function throws or names a type `registry` already has, nothing is added and
// DiagramError ("FILE: error: ...", FILE being the library) says why.
void register_blocks(BlockRegistry& registry, const BlockOrigin& origin,
                     const std::function<void(BlockRegistry&)>& function);

// dlopen()s the shared library `file`, checks its ABI version and entry points and registers
// its block types. Loading the same file again does nothing. The library stays loaded until
// the process exits: blocks made by its factories run its code. Throws DiagramError naming
// the file.
void load_plugin(BlockRegistry& registry, const std::string& file);

// The *.so files in a colon-separated list of directories (BLOCKFLOW_PLUGIN_PATH), sorted by
// name within each directory; a directory that does not exist is skipped, like PATH's.
std::vector<std::string> plugins_on_path(std::string_view search_path);

}  // namespace blockflow

BLOCKFLOW_API_END
