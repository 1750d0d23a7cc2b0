/* A plugin whose open() fails, saying why through the host. */
#include <blockflow/plugin_abi.h>

static int open_plugin(const bf_host* host, bf_registration* call) {
  host->error(call, "the licence server is unreachable");
  return BF_ERROR;
}
static int count(void) {
  return 0;
}
static const bf_block_type* at(int i) {
  (void)i;
  return 0;
}
static const bf_plugin plugin = {
    BF_ABI_VERSION, sizeof(bf_plugin), "failing_open", NULL, open_plugin, count, at};
BF_PLUGIN_EXPORT const bf_plugin* blockflow_plugin(void) {
  return &plugin;
}
