// A plugin as built before the C boundary: the C++ interface's entry points.
#include <blockflow/plugin_abi.h>

extern "C" BF_PLUGIN_EXPORT int blockflow_plugin_abi_version() {
  return 11;
}
extern "C" BF_PLUGIN_EXPORT const char* blockflow_plugin_name() {
  return "former";
}
