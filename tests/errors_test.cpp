// Every bad input gets one `FILE:LINE: error: ...` line; the messages are pinned here.
#include <catch2/catch.hpp>

#include <bit>
#include <charconv>
#include <cmath>
#include <random>

#include "blockflow/text.h"
#include "support.h"

using namespace blockflow;
using namespace blockflow::testing;

namespace {

// Body lines start at line 3 of the file diagram() makes.
const std::string kSource = R"(<block type="Sine" name="s"/>)";

}  // namespace

TEST_CASE("malformed XML", "[errors]") {
  CHECK(compile_error("<diagram name=\"x\">\n  <block type=\"Sine\" name=\"s\">\n</diagram>\n") ==
        "test.xml:2: error: malformed XML: mismatched element");
  CHECK(compile_error("") == "test.xml:1: error: malformed XML: empty document");
}

TEST_CASE("unknown element or attribute, with close matches", "[errors]") {
  CHECK(compile_error(diagram(R"(<blok type="Sine" name="s"/>)")) ==
        "test.xml:3: error: unknown element <blok> in <diagram>; did you mean 'block'?");
  CHECK(compile_error(diagram("", R"(<simulation stopp="1"/>)")) ==
        "test.xml:2: error: unknown attribute 'stopp' of <simulation>; did you mean 'stop'?");
  CHECK(compile_error(diagram(R"(<block type="Sine" name="s" frequenzy="2"/>)")) ==
        "test.xml:3: error: block 's' (Sine) has no parameter 'frequenzy'; did you mean "
        "'frequency'?");
}

TEST_CASE("unknown block type, with close matches", "[errors]") {
  CHECK(compile_error(diagram(R"(<block type="Gian" name="g"/>)")) ==
        "test.xml:3: error: unknown block type 'Gian' for block 'g'; did you mean 'Gain'?");
}

TEST_CASE("missing required parameter", "[errors]") {
  CHECK(compile_error(diagram(R"(<block type="UnitDelay" name="z"/>)")) ==
        "test.xml:3: error: block 'z' (UnitDelay) needs the parameter 'sample_time' (period "
        "[s], or PERIOD, OFFSET)");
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

TEST_CASE("from/to naming an unknown block or port", "[errors]") {
  const std::string blocks = kSource + "\n" + R"(<block type="Gain" name="g"/>)" + "\n";
  CHECK(compile_error(diagram(blocks + R"(<connect from="ss" to="g"/>)")) ==
        "test.xml:5: error: unknown block or subsystem 'ss' in 'ss'; did you mean 's'?");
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

TEST_CASE("width mismatch", "[errors]") {
  CHECK(compile_error(diagram(R"(
<block type="Constant" name="two" value="1, 2"/>
<block type="Constant" name="three" value="1, 2, 3"/>
<block type="Sum" name="add" signs="++"/>
<connect from="two" to="add.1"/>
<connect from="three" to="add.2"/>)")) ==
        "test.xml:6: error: width mismatch in block 'add' (Sum): input '1' has width 2, "
        "expected 3 or 1");
  CHECK(compile_error(diagram(R"(
<block type="Constant" name="two" value="1, 2"/>
<block type="Gain" name="m" gain="1, 2, 3; 4, 5, 6"/>
<connect from="two" to="m"/>)")) ==
        "test.xml:5: error: width mismatch in block 'm' (Gain): input 'u' has width 2, but the "
        "gain matrix has 3 columns");
}

TEST_CASE("an algebraic loop is rejected, naming every block in it", "[errors]") {
  CHECK(compile_error(diagram(R"(
<block type="Sine" name="r"/>
<block type="Sum" name="e" signs="+-"/>
<block type="Gain" name="k" gain="2"/>
<block type="Gain" name="h" gain="0.5"/>
<connect from="r" to="e.1"/>
<connect from="e" to="k"/>
<connect from="k" to="h"/>
<connect from="h" to="e.2"/>)")) ==
        "test.xml:5: error: algebraic loop through blocks 'e', 'k', 'h': each feeds the next "
        "directly; break it with a block that has state (UnitDelay, Integrator)");
  CHECK(compile_error(diagram(R"(
<block type="Gain" name="self" gain="2"/>
<connect from="self" to="self"/>)")) ==
        "test.xml:4: error: algebraic loop through blocks 'self': each feeds the next directly; "
        "break it with a block that has state (UnitDelay, Integrator)");
}

TEST_CASE("non-positive sample time or step, negative stop, unknown solver", "[errors]") {
  CHECK(compile_error(diagram(kSource + "\n" +
                              R"(<block type="ZeroOrderHold" name="h" sample_time="0"/>)")) ==
        "test.xml:4: error: block 'h' (ZeroOrderHold): sample_time must be a positive period, "
        "or PERIOD, OFFSET");
  CHECK(compile_error(diagram(kSource, R"(<simulation stop="1" step="0"/>)")) ==
        "test.xml:2: error: the solver step must be positive");
  CHECK(compile_error(diagram(kSource, R"(<simulation stop="-1"/>)")) ==
        "test.xml:2: error: negative stop time -1");
  CHECK(compile_error(diagram(kSource, R"(<simulation solver="rk5"/>)")) ==
        "test.xml:2: error: unknown solver 'rk5'; did you mean 'rk4'? (known: euler, heun, rk4, "
        "bs23, dopri5, rosenbrock23)");
  CHECK(compile_error(diagram(kSource, R"(<simulation stop="abc"/>)")) ==
        "test.xml:2: error: simulation stop: unknown parameter 'abc' in 'abc'");
}

TEST_CASE("options from the command line are checked as well", "[errors]") {
  CompileOptions options;
  options.parameter_overrides = {{"tauu", "1"}};
  CHECK(compile_error(diagram(R"(<parameters><parameter name="tau" value="1"/></parameters>)"),
                      options) ==
        "command line: error: --set tauu: diagram 'test' has no parameter 'tauu'; did you mean "
        "'tau'?");
  CompileOptions solver;
  solver.solver = "dopri";
  CHECK_THAT(compile_error(diagram(kSource), solver),
             Catch::StartsWith("command line: error: unknown solver 'dopri'"));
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
}

TEST_CASE("short decimals are written exactly as std::to_chars writes them", "[text][csv]") {
  // Where short_decimal_chars answers, it must answer what to_chars does; where it declines,
  // to_chars is used. Compared here on grids, integers, powers of ten, short decimals and
  // their neighbours, and random doubles.
  long answered = 0, compared = 0;
  auto compare = [&](double v) {
    char fast[32], slow[32];
    char* end = short_decimal_chars(fast, v);
    ++compared;
    if (end == nullptr) return;
    ++answered;
    const std::string expected(slow, std::to_chars(slow, slow + sizeof slow, v).ptr);
    const std::string got(fast, end);
    if (got != expected) FAIL("v = " << expected << ": got " << got);  // one line, not 10^7
  };
  for (long k = 0; k <= 1000000; ++k) {
    for (double step : {1e-4, 1e-3, 0.1, 0.5, 0.25, 1e-6, 2e-5})
      compare(static_cast<double>(k) * step);
    compare(-static_cast<double>(k) * 1e-4);
  }
  for (int e = -12; e <= 22; ++e) {
    const double p = std::pow(10.0, e);
    for (double m : {1.0, 1.5, 9.0, 9.99, 12.0, 120.0, 123456.0}) {
      compare(m * p);
      compare(std::nextafter(m * p, 0.0));
      compare(std::nextafter(m * p, 1e300));
    }
  }
  std::mt19937_64 random(12345);
  for (int i = 0; i < 1000000; ++i) {
    const int places = static_cast<int>(random() % 8);
    const double m = static_cast<double>(random() % 100000000);
    const double v = m / std::pow(10.0, places);
    compare(v);
    compare(std::nextafter(v, 0.0));
    compare(std::bit_cast<double>(random()));
  }
  INFO(answered << " of " << compared << " answered");
  CHECK(answered > compared / 3);  // it does take the time columns
}
