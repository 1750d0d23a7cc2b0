/* A descriptor whose struct_size is smaller than ABI 1.0's fields: refused before any of
 * them is read. */
#include <blockflow/plugin_abi.h>

static const bf_plugin plugin = {BF_ABI_VERSION, 8, "tiny", NULL, NULL, NULL, NULL};
BF_PLUGIN_EXPORT const bf_plugin* blockflow_plugin(void) {
  return &plugin;
}
