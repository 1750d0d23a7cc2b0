// The host's side of the C plugin boundary where the command line cannot reach it: one
// plugin loaded by two registries in one process (tests/plugin_test.sh covers the rest).
#include <catch2/catch.hpp>

#include <string>

#include "blockflow/error.h"
#include "blockflow/plugin_loader.h"

namespace {
std::string test_plugin(const char* name) {
  return std::string(BLOCKFLOW_TEST_PLUGINS) + "/" + name + ".so";
}
}  // namespace

TEST_CASE("two registries loading one plugin share its one open()") {
  // c_boundary's open() fails if it is called a second time.
  blockflow::BlockRegistry first, second;
  blockflow::load_plugin(first, test_plugin("c_boundary"));
  blockflow::load_plugin(second, test_plugin("c_boundary"));
  CHECK(first.find("Reporting") != nullptr);
  CHECK(second.find("Reporting") != nullptr);
  CHECK(second.find("Grown") != nullptr);
}

TEST_CASE("a plugin whose open() failed says why to every registry that loads it") {
  for (int attempt = 0; attempt < 2; ++attempt) {
    blockflow::BlockRegistry registry;
    CHECK_THROWS_WITH(blockflow::load_plugin(registry, test_plugin("failing_open")),
                      Catch::Contains("the licence server is unreachable"));
    CHECK(registry.origins().empty());
  }
}
