// Built, it says, for another major version of the plugin ABI: must be refused before any of
// its functions runs.
#include <blockflow/plugin_abi.h>

#include <cstdlib>

namespace {
int never_called() {
  std::abort();
}
const bf_plugin plugin = {999u << 16, sizeof(bf_plugin), "wrong_abi", nullptr,
                          nullptr,    never_called,      nullptr};
}  // namespace

extern "C" BF_PLUGIN_EXPORT const bf_plugin* blockflow_plugin(void) {
  return &plugin;
}
