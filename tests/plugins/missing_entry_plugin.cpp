// Has no registration entry point.
#include "broken_plugins.h"

BLOCKFLOW_PLUGIN_EXPORT int blockflow_plugin_abi_version() {
  return blockflow::kPluginAbiVersion;
}
BLOCKFLOW_PLUGIN_EXPORT const char* blockflow_plugin_name() {
  return "missing_entry";
}
