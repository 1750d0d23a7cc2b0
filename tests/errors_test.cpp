// Every fault gets one `FILE:LINE: error: ...` line; the messages are pinned here.
#include <catch2/catch.hpp>

#include <bit>
#include <charconv>
#include <cmath>
#include <limits>
#include <random>

#include "blockflow/diagram.h"
#include "blockflow/text.h"
#include "library.h"
#include "support.h"

using namespace blockflow;
using namespace blockflow::testing;

namespace {

// Body lines start at line 3 of the file diagram() makes.
const std::string kSource = R"(<block type="Sine" name="s"/>)";

// An output as wide as any may be: two are too wide for a Mux.
class Widest final : public Block {
 public:
  Widest() {
    declare_output("y", kMaxWidth);
    declare_sample_time(SampleTime::constant());
  }
  void output(Context&) const override {}
};

}  // namespace

TEST_CASE("malformed XML", "[errors]") {
  // The parser's verdict at the line it stopped on; a tag closed out of turn names the
  // element left open.
  CHECK(compile_error("<diagram name=\"x\">\n  <block type=\"Sine\" name=\"s\">\n</diagram>\n") ==
        "test.xml:3: error: malformed XML: mismatched tag; <block> of line 2 is not closed");
  CHECK(compile_error("") == "test.xml:1: error: malformed XML: no element found");
  CHECK(compile_error("<diagram name=\"x\">\n<block type=\"Sine\" name=\"s\"/>\n") ==
        "test.xml:3: error: malformed XML: no element found");
  CHECK(compile_error("<diagram name=\"x\"><block type=\"Sine\" name=\"s\" name=\"t\"/>"
                      "</diagram>") == "test.xml:1: error: malformed XML: duplicate attribute");
  CHECK(compile_error("<!DOCTYPE diagram>\n<diagram name=\"x\"/>") ==
        "test.xml:1: error: a diagram has no <!DOCTYPE>: its entities are not read");
  // What a hand-written file most often has wrong, with the way to write it.
  CHECK(compile_error(diagram(R"(<block type="RelationalOperator" name="r" operator="<"/>)")) ==
        "test.xml:3: error: malformed XML: not well-formed (invalid token) ('<' in an "
        "attribute's value is written &lt;)");
  CHECK(compile_error(diagram(R"(<block type="Gain" name="g" gain="a &b"/>)")) ==
        "test.xml:3: error: malformed XML: not well-formed (invalid token) ('&' is written "
        "&amp;)");
  CHECK(compile_error("<diagram name=\"x\">\n<!-- \xb5 -->\n</diagram>") ==
        "test.xml:2: error: malformed XML: not well-formed (invalid token) (the text is not "
        "UTF-8: declare its encoding, as in <?xml version=\"1.0\" encoding=\"ISO-8859-1\"?>)");
  // Declared, it is read.
  CHECK_NOTHROW(
      compile_text("<?xml version=\"1.0\" encoding=\"ISO-8859-1\"?>\n<diagram "
                   "name=\"x\">\n<!-- \xb5 -->\n<block type=\"Constant\" "
                   "name=\"c\"/></diagram>"));
}

TEST_CASE("every element but a container is empty", "[errors]") {
  CHECK(compile_error(diagram(R"(<block type="Sine" name="s"/><block type="Gain" name="g"/>
    <connect from="s" to="g"><block type="Sine" name="t"/></connect>)")) ==
        "test.xml:4: error: unexpected element <block> inside <connect>");
  CHECK(compile_error(diagram(R"(<block type="Sine" name="s"><log signal="s"/></block>)")) ==
        "test.xml:3: error: a <block> holds only <set> elements, not <log>");
}

TEST_CASE("a fault far into a large diagram is reported at its own line", "[errors]") {
  // Attribute lines come from the parser's byte offset of the element: far into the text,
  // an attribute on a later line than its element is still reported at its own line.
  std::string blocks;
  for (int i = 0; i < 3000; ++i) {
    blocks += "<block type=\"Constant\" name=\"c" + std::to_string(i) + "\" value=\"1\"/>\n";
  }
  const std::string xml = diagram(blocks + "<block type=\"Gain\" name=\"g\"\n  gain=\"2*\"/>\n" +
                                  "<connect from=\"c0\" to=\"g\"/>");
  REQUIRE(xml.size() > 2 * 65536);
  CHECK_THAT(compile_error(xml), Catch::StartsWith("test.xml:3004: error: block 'g' (Gain), "
                                                   "parameter 'gain'"));
}

TEST_CASE("unknown element or attribute, with close matches", "[errors]") {
  CHECK(compile_error(diagram(R"(<blok type="Sine" name="s"/>)")) ==
        "test.xml:3: error: unknown element <blok> in <diagram>; did you mean 'block'?");
  CHECK(compile_error(diagram("", R"(<simulation stopp="1"/>)")) ==
        "test.xml:2: error: unknown attribute 'stopp' of <simulation>; did you mean 'stop'?");
  CHECK(compile_error(diagram(R"(<block type="Sine" name="s" frequenzy="2"/>)")) ==
        "test.xml:3: error: block 's' (Sine) has no parameter 'frequenzy'; did you mean "
        "'frequency'? (parameters: amplitude, frequency, phase, bias)");
}

TEST_CASE("every block type lists its parameters after an unknown one", "[errors]") {
  const BlockRegistry registry = builtin_registry();
  for (const BlockType* type : registry.types()) {
    INFO(type->name);
    std::vector<std::string> names;
    for (const ParameterSpec& spec : type->parameters) names.push_back(spec.name);
    const std::string list =
        names.empty() ? "; it takes none" : " (parameters: " + join(names, ", ") + ")";
    CHECK(compile_error(diagram("<block type=\"" + type->name + "\" name=\"b\" zzzzzz=\"1\"/>")) ==
          "test.xml:3: error: block 'b' (" + type->name + ") has no parameter 'zzzzzz'" + list);
  }
}

TEST_CASE("unknown block type, with close matches", "[errors]") {
  CHECK(compile_error(diagram(R"(<block type="Gian" name="g"/>)")) ==
        "test.xml:3: error: unknown block type 'Gian' for block 'g'; did you mean 'Gain'?");
}

TEST_CASE("missing required parameter", "[errors]") {
  CHECK(compile_error(diagram(R"(<block type="UnitDelay" name="z"/>)")) ==
        "test.xml:3: error: block 'z' (UnitDelay) needs the parameter 'sample_time' (period "
        "[s], or PERIOD, OFFSET, or -1: inherited)");
}

TEST_CASE("expressions that do not parse or name unknown parameters", "[errors]") {
  const std::string params = R"(<parameters><parameter name="tau" value="0.5"/></parameters>)";
  CHECK(compile_error(diagram(params + "\n" + R"(<block type="Gain" name="g" gain="1/taux"/>)")) ==
        "test.xml:4: error: block 'g' (Gain), parameter 'gain': unknown parameter 'taux' in "
        "'1/taux'; did you mean 'tau'?");
  const std::string unbalanced =
      compile_error(diagram(params + "\n" + R"(<block type="Gain" name="g" gain="1/(tau"/>)"));
  CHECK_THAT(unbalanced, Catch::StartsWith("test.xml:4: error: block 'g' (Gain), parameter "
                                           "'gain': cannot evaluate '1/(tau': "));
  CHECK(compile_error(diagram(R"(<parameters><parameter name="a" value="b+1"/></parameters>)")) ==
        "test.xml:3: error: parameter 'a': unknown parameter 'b' in 'b+1'");
}

TEST_CASE("duplicate block name", "[errors]") {
  CHECK(compile_error(diagram(kSource + "\n" + kSource)) ==
        "test.xml:4: error: duplicate name 's' in diagram 'test' (first used at line 3)");
}

TEST_CASE("a name used by a block and a subsystem or port", "[errors]") {
  // A subsystem after a block of its name.
  CHECK(compile_error(
            diagram(kSource + "\n" + R"(<subsystem name="s"><outport name="y"/></subsystem>)")) ==
        "test.xml:4: error: duplicate name 's' in diagram 'test' (first used at line 3)");
  // A block after a subsystem of its name.
  CHECK(compile_error(diagram(R"(<subsystem name="s"><outport name="y"/></subsystem>)"
                              "\n" +
                              kSource)) ==
        "test.xml:4: error: duplicate name 's' in diagram 'test' (first used at line 3)");
  // A block named as an outport of its subsystem.
  CHECK(compile_error(diagram(R"(<subsystem name="q">
  <outport name="y"/>
  <block type="Constant" name="y"/>
</subsystem>)")) ==
        "test.xml:5: error: duplicate name 'y' in subsystem 'q' (first used at line 4)");
}

TEST_CASE("from/to naming an unknown block or port", "[errors]") {
  const std::string blocks = kSource + "\n" + R"(<block type="Gain" name="g"/>)" + "\n";
  CHECK(compile_error(diagram(blocks + R"(<connect from="ss" to="g"/>)")) ==
        "test.xml:5: error: unknown block or subsystem 'ss'; did you mean 's'?");
  CHECK(compile_error(diagram(blocks + R"(<connect from="s" to="g.x"/>)")) ==
        "test.xml:5: error: block 'g' (Gain) has no input 'x'; its inputs: u");
  CHECK(compile_error(diagram(blocks + R"(<connect from="s.2" to="g"/>)")) ==
        "test.xml:5: error: block 's' (Sine) has no output 2; its outputs are 1..1 (y)");
  CHECK(compile_error(diagram(blocks + R"(<connect from="g" to="s"/>)")) ==
        "test.xml:5: error: block 's' (Sine) has no inputs");
}

TEST_CASE("an input driven twice, and an undriven input", "[errors]") {
  const std::string blocks = kSource + "\n" + R"(<block type="Gain" name="g"/>)" + "\n";
  CHECK(compile_error(diagram(blocks + R"(<connect from="s" to="g"/>)" + "\n" +
                              R"(<connect from="s" to="g.u"/>)")) ==
        "test.xml:6: error: input 'u' of block 'g' (Gain) is driven twice (already connected at "
        "line 5)");
  CHECK(compile_error(diagram(blocks)) ==
        "test.xml:4: error: input 'u' of block 'g' (Gain) is not connected");
}

TEST_CASE("a block's refusal is its own, only the engine's width check is a width mismatch",
          "[errors]") {
  // configure() refuses for reasons of its own, widths among them: said by the block.
  CHECK(compile_error(diagram(R"(
<block type="Constant" name="two" value="1, 2"/>
<block type="Constant" name="three" value="1, 2, 3"/>
<block type="Sum" name="add" signs="++"/>
<connect from="two" to="add.1"/>
<connect from="three" to="add.2"/>)")) ==
        "test.xml:6: error: block 'add' (Sum): input '1' has width 2, expected 3 or 1");
  CHECK(compile_error(diagram(R"(
<block type="Constant" name="two" value="1, 2"/>
<block type="Gain" name="m" gain="1, 2, 3; 4, 5, 6"/>
<connect from="two" to="m"/>)")) ==
        "test.xml:5: error: block 'm' (Gain): input 'u' has width 2, but the gain matrix has 3 "
        "columns");
  CHECK(compile_error(diagram(R"(
<block type="Constant" name="two" value="1, 2"/>
<block type="Integrator" name="x" initial="0, 0, 0"/>
<connect from="two" to="x"/>)")) ==
        "test.xml:5: error: block 'x' (Integrator): input 'u' has width 2, but output 'y' has "
        "width 3");
  // An input declared scalar, driven by a vector: the engine's own check.
  CHECK(compile_error(diagram(R"(
<block type="Constant" name="two" value="1, 2"/>
<block type="Inertia" name="j" J="1"/>
<connect from="two" to="j"/>)")) ==
        "test.xml:5: error: width mismatch: input 'torque' of block 'j' (Inertia) takes width 1, "
        "but output 'y' of block 'two' (Constant) has width 2");
}

TEST_CASE("a block's refusal while widths are inferred is a compile error", "[errors]") {
  BlockRegistry registry = builtin_registry();
  add_test_block<Widest>(registry, "Widest");
  const std::string xml = diagram(R"(<block type="Widest" name="a"/>
<block type="Widest" name="b"/>
<block type="Mux" name="m" inputs="2"/>
<connect from="a" to="m.1"/>
<connect from="b" to="m.2"/>)");
  CHECK(diagram_error([&] { compile(load_diagram_text(xml, "test.xml"), registry); }) ==
        "test.xml:5: error: block 'm' (Mux): the inputs together are wider than 67108864");
}

TEST_CASE("every independent fault is listed, in file order, one line each", "[errors]") {
  // An unknown type on line 5, a bad parameter on line 8, a port that is not there on 12;
  // the blocks between are sound.
  CHECK(compile_error(diagram(R"(<block type="Sine" name="s"/>
<block type="Gain" name="g"/>
<block type="Gian" name="typo"/>
<block type="Gain" name="h"/>
<connect from="s" to="g"/>
<block type="Sine" name="w" frequenzy="2"/>
<connect from="g" to="h"/>
<block type="Integrator" name="x"/>
<connect from="h" to="x"/>
<connect from="s" to="x.v"/>)")) ==
        "test.xml:5: error: unknown block type 'Gian' for block 'typo'; did you mean 'Gain'?\n"
        "test.xml:8: error: block 'w' (Sine) has no parameter 'frequenzy'; did you mean "
        "'frequency'? (parameters: amplitude, frequency, phase, bias)\n"
        "test.xml:12: error: block 'x' (Integrator) has no input 'v'; its inputs: u");
  // In file order, not in the order found: the connections are resolved after the blocks
  // are built, the settings are read before either.
  CHECK(compile_error(diagram(R"(<block type="Sine" name="s"/>
<connect from="s" to="s"/>
<block type="Gian" name="typo"/>)",
                              R"(<simulation stop="1" step="0"/>)")) ==
        "test.xml:2: error: the solver step must be positive\n"
        "test.xml:4: error: block 's' (Sine) has no inputs\n"
        "test.xml:5: error: unknown block type 'Gian' for block 'typo'; did you mean 'Gain'?");
  // Every bad setting, the command line's first.
  CompileOptions dopri;
  dopri.solver = "dopri";
  CHECK(compile_error(diagram(kSource, R"(<simulation stop="-1" rtol="2" zero_crossings="no"/>)"),
                      dopri) ==
        "blockflow: error: unknown solver 'dopri'; did you mean 'dopri5'? (known: euler, heun, "
        "rk4, bs23, dopri5, rosenbrock23, cvode, cvode_adams, ida)\n"
        "test.xml:2: error: negative stop time -1\n"
        "test.xml:2: error: rtol must be in (0, 1)\n"
        "test.xml:2: error: zero_crossings is 'on' or 'off', not 'no'");
}

TEST_CASE("a fault is not reported again through what it leaves undone", "[errors]") {
  // Blocks that cannot be built: the connections naming them say nothing more, and the
  // input one of them would have driven is not reported undriven.
  CHECK(compile_error(diagram(R"(<block type="Sine" name="s" frequenzy="2"/>
<block type="Gian" name="g"/>
<block type="Integrator" name="x"/>
<connect from="s" to="g"/>
<connect from="g" to="x"/>)")) ==
        "test.xml:3: error: block 's' (Sine) has no parameter 'frequenzy'; did you mean "
        "'frequency'? (parameters: amplitude, frequency, phase, bias)\n"
        "test.xml:4: error: unknown block type 'Gian' for block 'g'; did you mean 'Gain'?");
  // A source that is not there still drives its input; a connection to an input that is
  // not there was meant for one of its blocks' inputs, whether written forwards or back.
  CHECK(compile_error(diagram(R"(<block type="Sine" name="s"/>
<block type="Gain" name="g"/>
<block type="Gain" name="h"/>
<block type="Gain" name="k"/>
<connect from="ss" to="g"/>
<connect from="s.2" to="h"/>
<connect from="k" to="s"/>)")) ==
        "test.xml:7: error: unknown block or subsystem 'ss'; did you mean 's'?\n"
        "test.xml:8: error: block 's' (Sine) has no output 2; its outputs are 1..1 (y)\n"
        "test.xml:9: error: block 's' (Sine) has no inputs");
  // A plot of a log at fault says nothing more.
  CHECK(compile_error(diagram(R"(<block type="Sine" name="s"/>
<log signal="s" every="-1"/>
<figure name="f" file="f.png"><plot signals="s"/></figure>)")) ==
        "test.xml:4: error: log 's': every must be positive (got -1)");
}

TEST_CASE("the faults listed are capped at 20, the rest counted", "[errors]") {
  std::string blocks;
  for (int i = 0; i < 30; ++i) {
    blocks += "<block type=\"Nope\" name=\"b" + std::to_string(i) + "\"/>\n";
  }
  const std::string text = compile_error(diagram(blocks));
  std::vector<std::string> lines = split_trimmed(text, '\n');
  REQUIRE(lines.size() == 21);
  for (int i = 0; i < 20; ++i) {
    CHECK(lines[i] == "test.xml:" + std::to_string(i + 3) +
                          ": error: unknown block type 'Nope' "
                          "for block 'b" +
                          std::to_string(i) + "'");
  }
  CHECK(lines[20] == "test.xml: error: … and 10 more errors");
  // Those listed are the first in the file, whatever order they are found in: a setting's
  // fault is found first, and is listed or dropped by its line.
  const std::string settings_last = "<diagram name=\"test\" format=\"1\">\n" + blocks +
                                    "<simulation stop=\"1\" step=\"0\"/>\n</diagram>\n";
  lines = split_trimmed(compile_error(settings_last), '\n');
  REQUIRE(lines.size() == 21);
  CHECK(lines[0] == "test.xml:2: error: unknown block type 'Nope' for block 'b0'");
  CHECK(lines[19] == "test.xml:21: error: unknown block type 'Nope' for block 'b19'");
  CHECK(lines[20] == "test.xml: error: … and 11 more errors");
  CHECK_THAT(compile_error(diagram(blocks + R"(<connect from="b0" to="b1"/>)",
                                   R"(<simulation stop="1" step="0"/>)")),
             Catch::StartsWith("test.xml:2: error: the solver step must be positive\n"
                               "test.xml:3: error: unknown block type 'Nope' for block 'b0'\n") &&
                 Catch::EndsWith("test.xml:21: error: unknown block type 'Nope' for block "
                                 "'b18'\ntest.xml: error: … and 11 more errors"));
}

TEST_CASE("an algebraic loop is refused on request, in cycle order", "[errors]") {
  CompileOptions refuse;
  refuse.algebraic_loops = "error";
  CHECK(compile_error(diagram(R"(
<block type="Sine" name="r"/>
<block type="Sum" name="e" signs="+-"/>
<block type="Gain" name="k" gain="2"/>
<block type="Gain" name="h" gain="0.5"/>
<connect from="r" to="e.1"/>
<connect from="e" to="k"/>
<connect from="k" to="h"/>
<connect from="h" to="e.2"/>)"),
                      refuse) ==
        "test.xml:5: error: algebraic loop e.y → k.u → k.y → h.u → h.y → e.2: each output "
        "depends directly on the input before it; break it with a block whose output depends "
        "on its state only (a delay, an integrator), or let it be solved "
        "(algebraic_loops=\"solve\")");
  CHECK(compile_error(diagram(R"(
<block type="Gain" name="self" gain="2"/>
<connect from="self" to="self"/>)"),
                      refuse) ==
        "test.xml:4: error: algebraic loop self.y → self.u: each output depends directly on the "
        "input before it; break it with a block whose output depends on its state only (a "
        "delay, an integrator), or let it be solved (algebraic_loops=\"solve\")");
}

TEST_CASE("non-positive sample time or step, negative stop, unknown solver", "[errors]") {
  CHECK(compile_error(diagram(kSource + "\n" +
                              R"(<block type="ZeroOrderHold" name="h" sample_time="0"/>)")) ==
        "test.xml:4: error: block 'h' (ZeroOrderHold): sample_time must be a positive period, "
        "or PERIOD, OFFSET, or -1 (inherited)");
  CHECK(compile_error(diagram(kSource, R"(<simulation stop="1" step="0"/>)")) ==
        "test.xml:2: error: the solver step must be positive");
  CHECK(compile_error(diagram(kSource, R"(<simulation stop="-1"/>)")) ==
        "test.xml:2: error: negative stop time -1");
  CHECK(compile_error(diagram(kSource, R"(<simulation solver="rk5"/>)")) ==
        "test.xml:2: error: unknown solver 'rk5'; did you mean 'rk4'? (known: euler, heun, rk4, "
        "bs23, dopri5, rosenbrock23, cvode, cvode_adams, ida)");
  CHECK(compile_error(diagram(kSource, R"(<simulation stop="abc"/>)")) ==
        "test.xml:2: error: simulation stop: unknown parameter 'abc' in 'abc'");
}

TEST_CASE("options from the command line are checked as well", "[errors]") {
  CompileOptions options;
  options.parameter_overrides = {{"tauu", "1"}};
  CHECK(compile_error(diagram(R"(<parameters><parameter name="tau" value="1"/></parameters>)"),
                      options) ==
        "blockflow: error: --set tauu: diagram 'test' has no parameter 'tauu'; did you mean "
        "'tau'? (parameters: tau)");
  CompileOptions solver;
  solver.solver = "dopri";
  CHECK_THAT(compile_error(diagram(kSource), solver),
             Catch::StartsWith("blockflow: error: unknown solver 'dopri'"));
}

TEST_CASE("the text helpers behind the messages and the lists", "[errors][text]") {
  using List = std::vector<std::string>;
  CHECK(split_trimmed("yd, y", ',') == List{"yd", "y"});
  CHECK(split_trimmed(" a,\t,b ", ',') == List{"a", "", "b"});  // an empty piece is kept
  CHECK(split_trimmed("", ',') == List{""});
  CHECK(split_trimmed("kp", ',') == List{"kp"});
  CHECK(number_text(0.1) == "0.1");
  CHECK(number_text(1e-05) == "1e-05");
  CHECK(did_you_mean("Gian", {"Gain", "Sum"}) == "; did you mean 'Gain'?");
  // An abbreviation, when nothing is a letter or two off.
  const List sine{"amplitude", "frequency", "phase", "bias"};
  CHECK(did_you_mean("freq", sine) == "; did you mean 'frequency'?");
  CHECK(did_you_mean("ph", sine).empty());  // too short to say
  CHECK(did_you_mean("in", {"initial", "inputs"}).empty());
  CHECK(did_you_mean("ini", {"initial", "inputs"}) == "; did you mean 'initial'?");
  CHECK(did_you_mean("lim", {"limit_low", "limit_high"}) ==
        "; did you mean 'limit_low' or 'limit_high'?");
}

TEST_CASE("double_to_chars writes exactly what std::to_chars writes", "[text][csv]") {
  // Every power of two and the doubles next to it, the neighbours of powers of ten, whole
  // numbers across 2^53 and 2^64, grids, the smallest subnormals, the special values, and
  // random bit patterns and random magnitudes.
  long compared = 0;
  auto compare = [&](double v) {
    char fast[48], slow[32];
    const std::string got(fast, double_to_chars(fast, v));
    const std::string expected(slow, std::to_chars(slow, slow + sizeof slow, v).ptr);
    ++compared;
    if (got != expected) FAIL("v = " << expected << ": got " << got);  // one line, not 10^6
  };
  for (int e = -1074; e <= 1023; ++e) {
    const double p = std::ldexp(1.0, e);
    for (double v : {p, std::nextafter(p, 0.0), std::nextafter(p, INFINITY)}) {
      compare(v);
      compare(-v);
    }
  }
  for (int e = -325; e <= 308; ++e) {
    double below = std::pow(10.0, e), above = below;
    for (int i = 0; i < 4; ++i) {
      compare(below);
      compare(above);
      below = std::nextafter(below, 0.0);
      above = std::nextafter(above, INFINITY);
    }
  }
  for (long k = 0; k <= 200000; ++k) {
    for (double scale : {1.0, 1e-3, 0.1, 1e15, 4.5e15, 1.8e16, 3e17, 1e19}) {
      compare(static_cast<double>(k) * scale);
    }
  }
  const double infinity = std::numeric_limits<double>::infinity();
  for (double v :
       {0.0, -0.0, infinity, -infinity, std::nan(""), 5e-324, 1e-323, 1.7976931348623157e308,
        2.2250738585072014e-308, 9007199254740993.0, 1e23, 0.3}) {
    compare(v);
  }
  std::mt19937_64 random(2026);
  std::normal_distribution<double> normal;
  for (int i = 0; i < 1000000; ++i) {
    compare(std::bit_cast<double>(random()));
    compare(normal(random) * std::pow(10.0, static_cast<int>(random() % 61) - 30));
  }
  INFO(compared << " compared");
  CHECK(compared > 3000000);
}

TEST_CASE("A fault in an attribute written on a later line is reported at that line",
          "[errors][parameters]") {
  // The parser gives an element's line only; the loader finds its attributes' lines, past a
  // commented-out block and another block on the same line.
  const std::string xml = R"(<diagram name="test">
  <block type="Constant" name="c" value="1"/><block type="Gain"
     name="g"
     gain="2*"/>
  <!-- <block type="Gain" name="x" gain="3*"/> -->
  <block type="Sine" name="s" amplitude="1"
         frequncy="2"/>
  <block type="Fcn" name="f"
         expression="sin(u1) +* 2"/>
  <block type="ODE" name="p" states="2" initial="1, 0"
         derivatives="x2; -x1 - q*x2"/>
  <connect from="c" to="g"/><connect from="c" to="f"/>
</diagram>)";
  const std::string error = diagram_error([&] { compile_text(xml); });
  CHECK(error.find("test.xml:4: error: block 'g' (Gain), parameter 'gain': cannot evaluate "
                   "'2*'") == 0);
  CHECK(error.find("\ntest.xml:7: error: block 's' (Sine) has no parameter 'frequncy'") !=
        std::string::npos);
  CHECK(error.find("\ntest.xml:9: error: block 'f' (Fcn): parameter 'expression': cannot read "
                   "'sin(u1) +* 2'") != std::string::npos);
  CHECK(error.find("\ntest.xml:11: error: block 'p' (ODE): parameter 'derivatives': unknown "
                   "name 'q'") != std::string::npos);
  // A comment opening on an earlier line, with a quote and a '<block' inside: the element's
  // own text is found past it.
  const std::string commented = R"(<diagram name="test">
  <block type="Constant" name="c" value="1"/>
  <!-- an older version:
<block type="--><block type='Gain'
         name="g"
         gain="1/"/>
  <connect from="c" to="g"/>
</diagram>)";
  CHECK(diagram_error([&] {
          compile_text(commented);
        }).rfind("test.xml:6: error: block 'g' (Gain), parameter 'gain'", 0) == 0);
  // On one line, the element's line.
  CHECK(compile_error(diagram(R"(<block type="Gain" name="g" gain="2*"/>)"))
            .rfind("test.xml:3: error: block 'g' (Gain), parameter 'gain'", 0) == 0);
}
