// Subsystems: flattening, parameter scopes, paths, and errors in the file at fault.
#include <catch2/catch.hpp>

#include <fstream>

#include "blockflow/diagram.h"
#include "library.h"
#include "support.h"

using namespace blockflow;
using namespace blockflow::testing;

namespace {

std::string data(const std::string& name) {
  return source_path("tests/data/hierarchy/" + name);
}

std::string error_of(const std::string& path, const CompileOptions& options = {}) {
  return diagram_error([&] { compile_file(path, options); });
}

// Compiles `xml` as if it were a file in tests/data/hierarchy (so file="lag.xml" resolves).
CompiledModel compile_beside_data(const std::string& xml) {
  const BlockRegistry registry = builtin_registry();
  return compile(load_diagram_text(xml, data("generated.xml")), registry);
}

std::string error_beside_data(const std::string& xml) {
  return diagram_error([&] { compile_beside_data(xml); });
}

}  // namespace

TEST_CASE("a file subsystem used twice equals the diagram flattened by hand", "[hierarchy]") {
  const Table nested = run(compile_file(data("two_lags.xml")));
  const Table flat = run(compile_file(data("two_lags_flat.xml")));
  CHECK(nested.csv == flat.csv);  // byte for byte
  CHECK(nested.rows.size() == 2001);
  CHECK(nested.column("y2").back() == Approx(2.0).epsilon(0.05));
}

TEST_CASE("blocks inside subsystems are named by their paths", "[hierarchy]") {
  const CompiledModel m = compile_file(data("two_lags.xml"));
  std::vector<std::string> names;
  for (const CompiledBlock& b : m.blocks) names.push_back(b.name);
  CHECK(names == std::vector<std::string>{"input", "first.input_gain", "first.error", "first.speed",
                                          "first.state", "second.input_gain", "second.error",
                                          "second.speed", "second.state"});
}

TEST_CASE("subsystems three deep, each scope with its own parameters", "[hierarchy]") {
  const Table t = run(compile_file(data("nested.xml")));
  // 1 * 3 (a) * 5 (b) * (7 + 0.5) (c, with the diagram's offset) * 2 (the diagram's k)
  CHECK(t.column("y").back() == 225);
  CHECK(t.column("innermost").back() == 112.5);  // a log reaching a.b.c.g
  CHECK(t.column("middle").back() == 112.5);     // a log of an outport, a.b.out
}

TEST_CASE("a nested parameter is overridden by its path", "[hierarchy]") {
  CompileOptions options;
  options.parameter_overrides = {{"a.b.c.k", "1"}, {"a.k", "k + 1"}};  // k: the diagram's
  const Table t = run(compile_file(data("nested.xml"), options));
  CHECK(t.column("y").back() == 1 * 3 * 5 * 1.5 * 2);

  CompileOptions lag;
  lag.parameter_overrides = {{"first.tau", "0.2"}, {"second.k", "1"}};
  const std::vector<double> y1 = run(compile_file(data("two_lags.xml"), lag)).column("y1");
  CHECK(y1.back() == Approx(1 - std::exp(-(2 - 0.1) / 0.2)).epsilon(1e-6));
}

TEST_CASE("hierarchy errors point at the file and line at fault", "[hierarchy][errors]") {
  const std::string here = data("generated.xml");
  const std::string head =
      "<diagram name=\"t\" format=\"1\">\n<block type=\"Constant\" name=\"c\"/>\n";
  // An unknown <set>, on the line of the <set>.
  CHECK(error_beside_data(head + R"(<subsystem name="lag" file="lag.xml">
  <set name="taux" value="1"/>
</subsystem>
<connect from="c" to="lag.u"/></diagram>)") ==
        here +
            ":4: error: subsystem 'lag' has no parameter 'taux'; did you mean 'tau'? (parameters: "
            "tau, k, rate)");
  // A missing file, on the line of the <subsystem>.
  CHECK_THAT(error_beside_data(head + R"(<subsystem name="m" file="missing.xml"/></diagram>)"),
             Catch::StartsWith(here + ":3: error: subsystem 'm': cannot open the file "
                                      "'missing.xml' (looked for "));
  // A cycle of inclusions, at the <subsystem> that closes it, in its own file.
  CHECK(error_beside_data(head + R"(<subsystem name="a" file="cycle_a.xml"/>
<connect from="c" to="a.u"/></diagram>)") ==
        data("cycle_b.xml") +
            ":5: error: subsystem 'a' includes 'cycle_a.xml', which "
            "includes itself: generated.xml -> cycle_a.xml -> cycle_b.xml -> "
            "cycle_a.xml");
  // A parameter that depends on itself, in the file that defines it.
  CHECK(error_beside_data(head + R"(<subsystem name="s" file="self_dependent.xml"/>
<connect from="c" to="s.u"/></diagram>)") ==
        data("self_dependent.xml") + ":5: error: parameter 'gain' depends on itself ('2*gain')");
  // Any other fault inside an included file, there, naming the block by its path.
  CHECK(error_beside_data(head + R"(<subsystem name="x" file="bad_inside.xml"/>
<connect from="c" to="x.u"/></diagram>)") ==
        data("bad_inside.xml") +
            ":7: error: unknown block type 'Gian' for block 'x.g'; did you "
            "mean 'Gain'?");
  // Ports: unknown, not connected, not driven.
  CHECK(error_beside_data(head + R"(<subsystem name="lag" file="lag.xml"/>
<connect from="c" to="lag.v"/></diagram>)") ==
        here + ":4: error: subsystem 'lag' has no inport 'v'; its inports: u");
  CHECK(error_beside_data(head + R"(<subsystem name="lag" file="lag.xml"/></diagram>)") ==
        here + ":3: error: inport 'u' of subsystem 'lag' is not connected");
  CHECK(error_beside_data(head + R"(<subsystem name="s">
  <outport name="y"/>
</subsystem>
<block type="Gain" name="g"/>
<connect from="s.y" to="g"/></diagram>)") ==
        here + ":4: error: outport 'y' of subsystem 's' is not driven");
  // A file with inports is a subsystem, not a diagram to run.
  CHECK(error_of(data("lag.xml")) ==
        data("lag.xml") +
            ":9: error: diagram 'lag' has an inport ('u'): it is a subsystem; use "
            "it with <subsystem file=...>");
}

TEST_CASE("an override by an unknown path is an error", "[hierarchy][errors]") {
  CompileOptions options;
  options.parameter_overrides = {{"frist.tau", "1"}};
  CHECK(error_of(data("two_lags.xml"), options) ==
        "blockflow: error: --set frist.tau: diagram 'two_lags' has no subsystem 'frist'; did "
        "you mean 'first'?");
  options.parameter_overrides = {{"first.tao", "1"}};
  CHECK(error_of(data("two_lags.xml"), options) ==
        "blockflow: error: --set first.tao: subsystem 'first' has no parameter 'tao'; did you "
        "mean 'tau'? (parameters: tau, k, rate)");
}

// How long it takes is a benchmark row (scripts/bench: engine_bench subsystems 1000).
TEST_CASE("a 1000-instance subsystem array flattens to 1000 copies", "[hierarchy][scale]") {
  std::string xml = "<diagram name=\"array\" format=\"1\">\n<block type=\"Sine\" name=\"s\"/>\n";
  for (int i = 0; i < 1000; ++i) {
    const std::string name = "lag" + std::to_string(i);
    xml += "<subsystem name=\"" + name + "\" file=\"lag.xml\"><set name=\"tau\" value=\"" +
           std::to_string(0.1 + i * 1e-3) + "\"/></subsystem>\n<connect from=\"s\" to=\"" + name +
           ".u\"/>\n";
  }
  xml += "<log signal=\"lag999.y\" name=\"y\"/></diagram>\n";
  const CompiledModel m = compile_beside_data(xml);
  CHECK(m.blocks.size() == 4001);
  CHECK(m.continuous_state_size == 1000);
}
