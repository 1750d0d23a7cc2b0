// Shared by the deliberately broken plugins of the plugin tests: a block that passes its
// input through, and the registration of one type made by a given factory.
#pragma once

#include <blockflow/plugin.h>

#include <memory>
#include <string>

namespace test_plugins {

class PassThrough : public blockflow::Block {
 public:
  PassThrough() {
    declare_input("u", 1);
    declare_output("y", 1);
    declare_sample_time(blockflow::SampleTime::inherited());
  }
  void output(blockflow::Context& c) const override { c.output_value(0) = c.input_value(0); }
};

inline void add_type(blockflow::BlockRegistry& registry, const std::string& name,
                     blockflow::BlockType::Factory factory) {
  registry.add(
      {name, "a test block", {}, {{"u", "scalar"}}, {{"y", "scalar"}}, std::move(factory)});
}

}  // namespace test_plugins
