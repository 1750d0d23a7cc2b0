// Built, it says, for another major version of the plugin ABI: must be refused before any of
// its functions runs (each of them aborts).
#include <blockflow/plugin_abi.h>

#include <cstdlib>

namespace {
int never_opened(const bf_host*, bf_registration*) {
  std::abort();
}
int never_counted() {
  std::abort();
}
const bf_block_type* never_listed(int) {
  std::abort();
}
const bf_plugin plugin = {999u << 16,   sizeof(bf_plugin), "wrong_abi", nullptr,
                          never_opened, never_counted,     never_listed};
}  // namespace

extern "C" BF_PLUGIN_EXPORT const bf_plugin* blockflow_plugin(void) {
  return &plugin;
}
