// Registers a type the built-in library has.
#include "broken_plugins.h"

namespace {
void register_gain(blockflow::BlockRegistry& registry) {
  test_plugins::add_type(registry, "Gain", [](const blockflow::ParameterValues&) {
    return std::make_unique<test_plugins::PassThrough>();
  });
}
}  // namespace

BLOCKFLOW_PLUGIN("duplicate_type", register_gain)
