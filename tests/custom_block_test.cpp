// A block written outside the library, as docs/writing-blocks.md shows, runs like a built-in;
// libraries of blocks register all or nothing.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "blockflow/diagram.h"
#include "blockflow/plugin_loader.h"
#include "library.h"
#include "support.h"

void register_lag(blockflow::BlockRegistry& registry);  // examples/blocks/first_order_lag.cpp

using namespace blockflow;
using namespace blockflow::testing;

TEST_CASE("the documented example block compiles, registers and runs", "[blocks][docs]") {
  BlockRegistry registry = builtin_registry();
  register_lag(registry);
  const DiagramDefinition d = load_diagram_text(diagram(R"(
    <block type="Constant" name="u" value="2"/>
    <block type="FirstOrderLag" name="lag" tau="0.25"/>
    <connect from="u" to="lag"/>
    <log signal="lag" name="y"/>)",
                                                        R"(<simulation stop="1" step="1e-3"/>)"),
                                                "test.xml");
  const Table t = run(compile(d, registry));
  CHECK(t.column("y").back() == Approx(2 * (1 - std::exp(-4.0))).epsilon(1e-10));

  const DiagramDefinition bad =
      load_diagram_text(diagram(R"(<block type="FirstOrderLag" name="lag" tau="0"/>)"), "test.xml");
  try {
    compile(bad, registry);
    FAIL("tau = 0 was accepted");
  } catch (const DiagramError& e) {
    CHECK(std::string(e.what()) ==
          "test.xml:3: error: block 'lag' (FirstOrderLag): tau must be positive");
  }
}

TEST_CASE("a library's registration is all or nothing, and names its origin", "[plugins]") {
  BlockRegistry registry = builtin_registry();
  REQUIRE(registry.find_origin("built-in") != nullptr);
  CHECK(registry.find("Gain")->origin.to_string() == "built-in");

  const BlockOrigin mine{"mine", "/plugins/mine.so"};
  auto register_then_throw = [](BlockRegistry& r) {
    register_lag(r);
    throw std::runtime_error("out of ideas");
  };
  try {
    register_blocks(registry, mine, register_then_throw);
    FAIL("the failed registration was accepted");
  } catch (const DiagramError& e) {
    CHECK(std::string(e.what()) ==
          "/plugins/mine.so: error: registering the library's block "
          "types failed: out of ideas");
  }
  CHECK(registry.find("FirstOrderLag") == nullptr);
  CHECK(registry.find_origin("mine") == nullptr);

  register_blocks(registry, mine, register_lag);
  CHECK(registry.find("FirstOrderLag")->origin.to_string() == "plugin mine (/plugins/mine.so)");
  try {
    register_blocks(registry, {"other", "/plugins/other.so"}, register_lag);
    FAIL("a duplicate type was accepted");
  } catch (const DiagramError& e) {
    CHECK(std::string(e.what()) ==
          "/plugins/other.so: error: the library registers the block type 'FirstOrderLag', which "
          "plugin mine (/plugins/mine.so) already has");
  }
  CHECK_THROWS_WITH(register_blocks(registry, {"mine", "/elsewhere/mine.so"}, register_lag),
                    Catch::Contains("a library called 'mine' is already loaded"));
}

TEST_CASE("<requires plugin> is checked, in subsystems too, before the block types", "[plugins]") {
  CHECK(compile_error(diagram(R"(<requires plugin="friction_models"/>
    <block type="CoulombViscousFriction" name="f"/>)")) ==
        "test.xml:3: error: diagram needs plugin friction_models; load it with --plugin or "
        "BLOCKFLOW_PLUGIN_PATH");
  CHECK(compile_error(diagram(R"(<subsystem name="s"><requires plugin="p"/></subsystem>)")) ==
        "test.xml:3: error: diagram needs plugin p; load it with --plugin or "
        "BLOCKFLOW_PLUGIN_PATH");
  // The built-in library counts as loaded under its name.
  CHECK_NOTHROW(compile_text(diagram(R"(<requires plugin="built-in"/>
    <block type="Clock" name="c"/>)")));
}

TEST_CASE("plugins_on_path lists the .so files of each directory, sorted, skipping the absent",
          "[plugins]") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "blockflow_plugins_on_path";
  fs::remove_all(dir);
  fs::create_directories(dir / "a");
  fs::create_directories(dir / "b");
  for (const char* f : {"a/z.so", "a/m.so", "a/notes.txt", "b/b.so"}) {
    std::ofstream(dir / f) << "x";
  }
  const std::string path = (dir / "b").string() + "::/nonexistent:" + (dir / "a").string();
  CHECK(plugins_on_path(path) == std::vector<std::string>{(dir / "b/b.so").string(),
                                                          (dir / "a/m.so").string(),
                                                          (dir / "a/z.so").string()});
  fs::remove_all(dir);
}
