// Its registration throws after adding one type: none may be kept.
#include <stdexcept>

#include "broken_plugins.h"

namespace {
void register_then_throw(blockflow::BlockRegistry& registry) {
  test_plugins::add_type(registry, "HalfRegistered", [](const blockflow::ParameterValues&) {
    return std::make_unique<test_plugins::PassThrough>();
  });
  throw std::runtime_error("the plugin's registration gave up");
}
}  // namespace

BLOCKFLOW_PLUGIN("throwing_register", register_then_throw)
