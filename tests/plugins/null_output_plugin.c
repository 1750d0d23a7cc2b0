/* A block type whose vtable lacks a required function (output): refused when loaded. */
#include <blockflow/plugin_abi.h>

static int create(const bf_host* h, const bf_block_type* t, bf_setup* s, void** out) {
  (void)h, (void)t, (void)s;
  *out = 0;
  return BF_OK;
}
static void destroy(void* block) {
  (void)block;
}
static const bf_block_vtable vtable = {
    sizeof(bf_block_vtable), create, destroy, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL};
static const bf_block_type type = {
    sizeof(bf_block_type), "NoOutput", "", NULL, 0, NULL, 0, NULL, 0, NULL, &vtable, NULL};
static int count(void) {
  return 1;
}
static const bf_block_type* at(int i) {
  return i == 0 ? &type : 0;
}
static const bf_plugin plugin = {
    BF_ABI_VERSION, sizeof(bf_plugin), "null_output", NULL, NULL, count, at};
BF_PLUGIN_EXPORT const bf_plugin* blockflow_plugin(void) {
  return &plugin;
}
