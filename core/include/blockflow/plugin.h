// Writing a plugin: a shared library of block types that `blockflow --plugin FILE` (or
// BLOCKFLOW_PLUGIN_PATH) loads at run time.
//
//   #include <blockflow/plugin.h>
//
//   void register_friction_blocks(blockflow::BlockRegistry& registry) {
//     registry.add({"CoulombViscous", "static friction", {...parameters}, {...inputs},
//                   {...outputs}, factory});
//   }
//   BLOCKFLOW_PLUGIN("friction", register_friction_blocks)
//
// The macro defines the library's extern "C" entry points; the blocks themselves use the
// same C++ API as the built-in ones (block.h, registry.h), so build a plugin with the
// compiler and standard library blockflow was built with. The built-in library is
// registered by the same kind of function, through register_blocks() (plugin_loader.h).
#pragma once

#include "blockflow/error.h"  // BlockError, for a block to reject its parameters
#include "blockflow/registry.h"

namespace blockflow {

// Raised whenever a change to the headers a plugin compiles against would break a plugin
// already built; a plugin built for another version is refused when loaded.
inline constexpr int kPluginAbiVersion = 11;

// A library's registration function: adds its block types to `registry`. It may throw
// (a std::exception); then none of its types is kept.
using RegisterBlocks = void (*)(BlockRegistry& registry);

// The entry points' names, as the loader looks them up.
inline constexpr const char* kPluginAbiVersionSymbol = "blockflow_plugin_abi_version";
inline constexpr const char* kPluginNameSymbol = "blockflow_plugin_name";
inline constexpr const char* kPluginRegisterSymbol = "blockflow_plugin_register";

}  // namespace blockflow

#define BLOCKFLOW_PLUGIN_EXPORT extern "C" __attribute__((visibility("default")))

// Defines the entry points of a plugin called NAME (a string literal: what diagrams name in
// <requires plugin="NAME"/>) whose block types REGISTER (a RegisterBlocks) adds.
#define BLOCKFLOW_PLUGIN(NAME, REGISTER)                                                         \
  BLOCKFLOW_PLUGIN_EXPORT int blockflow_plugin_abi_version() {                                   \
    return ::blockflow::kPluginAbiVersion;                                                       \
  }                                                                                              \
  BLOCKFLOW_PLUGIN_EXPORT const char* blockflow_plugin_name() {                                  \
    return NAME;                                                                                 \
  }                                                                                              \
  BLOCKFLOW_PLUGIN_EXPORT void blockflow_plugin_register(::blockflow::BlockRegistry* registry) { \
    REGISTER(*registry);                                                                         \
  }
