// A shared library without the entry point blockflow_plugin().
#include <blockflow/plugin_abi.h>

extern "C" BF_PLUGIN_EXPORT int blockflow_plugin_version(void) {
  return 1;
}
