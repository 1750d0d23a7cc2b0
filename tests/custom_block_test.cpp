// A block written outside the library, as docs/writing-blocks.md shows, runs like a built-in.
#include <catch2/catch.hpp>

#include <cmath>

#include "blockflow/diagram.h"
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
