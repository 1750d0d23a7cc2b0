// Built, it says, for another plugin ABI: must be refused before its registration runs.
#include <cstdlib>

#include "broken_plugins.h"

BLOCKFLOW_PLUGIN_EXPORT int blockflow_plugin_abi_version() {
  return 999;
}
BLOCKFLOW_PLUGIN_EXPORT const char* blockflow_plugin_name() {
  return "wrong_abi";
}
BLOCKFLOW_PLUGIN_EXPORT void blockflow_plugin_register(blockflow::BlockRegistry*) {
  std::abort();  // never called
}
