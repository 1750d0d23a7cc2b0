// Types whose code throws: "ThrowingFactory" at construction (not a BlockError),
// "ThrowingOutput" when its output is computed at t >= 0.5 s, "ThrowingInteger" with a
// value that is not a std::exception.
#include <stdexcept>

#include "broken_plugins.h"

namespace {

class ThrowingOutput final : public test_plugins::PassThrough {
 public:
  void output(blockflow::Context& c) const override {
    if (c.time() >= 0.5) throw std::logic_error("output() is out of its depth");
    c.output_value(0) = c.input_value(0);
  }
};

class ThrowingInteger final : public test_plugins::PassThrough {
 public:
  void output(blockflow::Context&) const override { throw 42; }
};

void register_throwing(blockflow::BlockRegistry& registry) {
  using blockflow::ParameterValues;
  test_plugins::add_type(registry, "ThrowingFactory",
                         [](const ParameterValues&) -> std::unique_ptr<blockflow::Block> {
                           throw std::runtime_error("the factory ran out of memory, it says");
                         });
  test_plugins::add_type(registry, "ThrowingOutput",
                         [](const ParameterValues&) { return std::make_unique<ThrowingOutput>(); });
  test_plugins::add_type(registry, "ThrowingInteger", [](const ParameterValues&) {
    return std::make_unique<ThrowingInteger>();
  });
}

}  // namespace

BLOCKFLOW_PLUGIN("throwing_blocks", register_throwing)
