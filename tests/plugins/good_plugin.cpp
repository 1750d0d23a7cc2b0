// A plugin that works: type "PassThrough".
#include "broken_plugins.h"

namespace {
void register_good(blockflow::BlockRegistry& registry) {
  test_plugins::add_type(registry, "PassThrough", [](const blockflow::ParameterValues&) {
    return std::make_unique<test_plugins::PassThrough>();
  });
}
}  // namespace

BLOCKFLOW_PLUGIN("good", register_good)
