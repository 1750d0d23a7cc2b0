// The built-in blocks: outputs for known inputs, vectors, feedthrough and parameter errors.
#include <catch2/catch.hpp>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "arithmetic.h"
#include "blockflow/expression.h"
#include "library.h"
#include "support.h"

using namespace blockflow;
using namespace blockflow::testing;

namespace {

// Runs `body` for 1 s at 0.25 s steps and returns column `name` (the last row by default).
std::vector<double> last_row(const std::string& body, const std::vector<std::string>& columns) {
  const Table t = run_text(diagram(body, R"(<simulation stop="1" step="0.25"/>)"));
  std::vector<double> out;
  for (const std::string& c : columns) out.push_back(t.column(c).back());
  return out;
}

}  // namespace

TEST_CASE("sources: Constant, Step, Sine, Clock", "[blocks]") {
  const Table t = run_text(diagram(R"(
    <block type="Constant" name="c" value="1, -2"/>
    <block type="Step" name="s" time="0.5" before="-1" after="3"/>
    <block type="Sine" name="w" amplitude="2" frequency="0.5" phase="pi/2" bias="1"/>
    <block type="Clock" name="t"/>
    <log signal="c" name="c"/><log signal="s" name="s"/><log signal="w" name="w"/>
    <log signal="t" name="t"/>)",
                                   R"(<simulation stop="1" step="0.25"/>)"));
  const std::vector<double> time = t.times();
  REQUIRE(time.size() == 5);
  for (std::size_t i = 0; i < time.size(); ++i) {
    CHECK(t.column("c[0]")[i] == 1);
    CHECK(t.column("c[1]")[i] == -2);
    CHECK(t.column("s")[i] == (time[i] < 0.5 ? -1 : 3));
    CHECK(t.column("w")[i] == Approx(2 * std::sin(M_PI * time[i] + M_PI / 2) + 1).margin(1e-15));
    CHECK(t.column("t")[i] == time[i]);
  }
}

TEST_CASE("a Step at a grid point keeps a fixed-step solver's order", "[blocks][solvers]") {
  // x' = step(t - 1), y' = x: x(2) = 1, y(2) = 1/2, polynomials on each side of the step,
  // which rk4 and heun integrate exactly if no stage of the step ending at 1 sees the new
  // value (it did: x(2) came out h/6 too large under rk4, h/2 under heun).
  for (const char* solver : {"rk4", "heun"}) {
    INFO(solver);
    const Table t = run_text(
        diagram(R"(
      <block type="Step" name="u" time="1"/>
      <block type="Integrator" name="x"/>
      <block type="Integrator" name="y"/>
      <connect from="u" to="x"/><connect from="x" to="y"/>
      <log signal="x"/><log signal="y"/>)",
                std::string(R"(<simulation stop="2" step="1e-3" solver=")") + solver + R"("/>)"));
    CHECK(std::abs(t.column("x").back() - 1) < 1e-12);
    CHECK(std::abs(t.column("y").back() - 0.5) < 1e-12);
  }
}

TEST_CASE("Gain: scalar, element-wise vector and matrix", "[blocks]") {
  const std::string source = R"(<block type="Constant" name="u" value="1, 2"/>)";
  CHECK(last_row(source + R"(<block type="Gain" name="g" gain="3"/>
    <connect from="u" to="g"/><log signal="g" name="y"/>)",
                 {"y[0]", "y[1]"}) == std::vector<double>{3, 6});
  CHECK(last_row(source + R"(<block type="Gain" name="g" gain="10, 100"/>
    <connect from="u" to="g"/><log signal="g" name="y"/>)",
                 {"y[0]", "y[1]"}) == std::vector<double>{10, 200});
  CHECK(last_row(source + R"(<block type="Gain" name="g" gain="1, 2; 3, 4; 5, 6"/>
    <connect from="u" to="g"/><log signal="g" name="y"/>)",
                 {"y[0]", "y[1]", "y[2]"}) == std::vector<double>{5, 11, 17});
  // A row vector times the input: an inner product.
  CHECK(last_row(source + R"(<block type="Gain" name="g" gain="1, 1;"/>
    <connect from="u" to="g"/><log signal="g" name="y"/>)",
                 {"y"}) == std::vector<double>{3});
}

TEST_CASE("Sum and Product: signs, scalar expansion, one-input reductions", "[blocks]") {
  const std::string sources = R"(
    <block type="Constant" name="v" value="1, 2, 3"/>
    <block type="Constant" name="k" value="10"/>)";
  CHECK(last_row(sources + R"(<block type="Sum" name="s" signs="+-"/>
    <connect from="v" to="s.1"/><connect from="k" to="s.2"/><log signal="s" name="y"/>)",
                 {"y[0]", "y[1]", "y[2]"}) == std::vector<double>{-9, -8, -7});
  CHECK(last_row(sources + R"(<block type="Sum" name="s" signs="-"/>
    <connect from="v" to="s"/><log signal="s" name="y"/>)",
                 {"y"}) == std::vector<double>{-6});
  CHECK(last_row(sources + R"(<block type="Product" name="p" ops="/*"/>
    <connect from="k" to="p.1"/><connect from="v" to="p.2"/><log signal="p" name="y"/>)",
                 {"y[0]", "y[1]", "y[2]"}) == std::vector<double>{0.1, 0.2, 0.30000000000000004});
  CHECK(last_row(sources + R"(<block type="Product" name="p" ops="*"/>
    <connect from="v" to="p"/><log signal="p" name="y"/>)",
                 {"y"}) == std::vector<double>{6});
}

TEST_CASE("Mux, Demux and Selector route vector elements", "[blocks][routing]") {
  const Table t = run_text(diagram(R"(
    <block type="Constant" name="a" value="1, 2"/>
    <block type="Constant" name="b" value="3"/>
    <block type="Mux" name="m" inputs="2"/>
    <block type="Demux" name="split" widths="1, 2"/>
    <block type="Demux" name="halves" outputs="3"/>
    <block type="Selector" name="pick" indices="3, 1"/>
    <connect from="a" to="m.1"/><connect from="b" to="m.2"/>
    <connect from="m" to="split"/><connect from="m" to="halves"/><connect from="m" to="pick"/>
    <log signal="m" name="m"/><log signal="split.2" name="tail"/>
    <log signal="halves.3" name="third"/><log signal="pick" name="pick"/>)",
                                   R"(<simulation stop="0" step="1"/>)"));
  CHECK(t.header == std::vector<std::string>{"time", "m[0]", "m[1]", "m[2]", "tail[0]", "tail[1]",
                                             "third", "pick[0]", "pick[1]"});
  CHECK(t.rows.at(0) == std::vector<double>{0, 1, 2, 3, 2, 3, 3, 3, 1});
  CHECK(compile_error(diagram(R"(<block type="Constant" name="a" value="1, 2"/>
<block type="Demux" name="d" widths="2, 1"/><connect from="a" to="d"/>)")) ==
        "test.xml:4: error: block 'd' (Demux): input 'u' has width 2, but the widths add up to 3");
  CHECK(compile_error(diagram(R"(<block type="Constant" name="a" value="1, 2"/>
<block type="Selector" name="s" indices="3"/><connect from="a" to="s"/>)")) ==
        "test.xml:4: error: block 's' (Selector): index 3 is past the end of input 'u' (width 2)");
}

TEST_CASE("Ground drives an input with zeros, and Terminator ends a signal", "[blocks][routing]") {
  const BlockRegistry registry = builtin_registry();
  const CompiledModel model = compile_text(diagram(R"(
    <block type="Ground" name="zero" width="2"/>
    <block type="Constant" name="c" value="1.5, -2"/>
    <block type="Sum" name="s" signs="++"/>
    <block type="Sine" name="w"/>
    <block type="Terminator" name="end"/>
    <connect from="zero" to="s.1"/><connect from="c" to="s.2"/><connect from="s" to="end"/>
    <log signal="zero" name="g"/><log signal="s" name="s"/>)",
                                                   R"(<simulation stop="0.5" step="0.25"/>)"));
  const CompiledBlock& ground = model.blocks[0];
  REQUIRE(ground.name == "zero");
  REQUIRE(ground.outputs.size() == 1);
  CHECK(ground.outputs[0].width == 2);
  CHECK(ground.block->inputs().empty());
  CHECK(ground.sample_time.kind() == SampleTime::Kind::kConstant);
  const CompiledBlock& end = model.blocks[4];
  REQUIRE(end.name == "end");
  CHECK(end.block->outputs().empty());
  CHECK(end.block->inputs().at(0).feedthrough == Feedthrough::kNone);
  REQUIRE(end.inputs.size() == 1);
  CHECK(end.inputs[0].width == 2);  // any width
  const Table t = run(model);
  CHECK(t.header == std::vector<std::string>{"time", "g[0]", "g[1]", "s[0]", "s[1]"});
  for (const std::vector<double>& row : t.rows) {
    CHECK(std::vector<double>(row.begin() + 1, row.end()) == std::vector<double>{0, 0, 1.5, -2});
  }
  CHECK(compile_error(diagram(R"(<block type="Ground" name="g" width="0"/>)")) ==
        "test.xml:3: error: block 'g' (Ground): width must be whole numbers >= 1");
  CHECK(compile_error(diagram(R"(<block type="Terminator" name="t"/>)")) ==
        "test.xml:3: error: input 'u' of block 't' (Terminator) is not connected");
}

TEST_CASE("Saturation limits element-wise", "[blocks]") {
  CHECK(last_row(R"(<block type="Constant" name="u" value="-5, 0.5, 5"/>
    <block type="Saturation" name="s" lower="-1" upper="1, 1, 2"/>
    <connect from="u" to="s"/><log signal="s" name="y"/>)",
                 {"y[0]", "y[1]", "y[2]"}) == std::vector<double>{-1, 0.5, 2});
}

TEST_CASE("Abs and Sign element-wise, with sign(0) = 0 and |-0| = 0", "[blocks]") {
  const Table t = run_text(diagram(R"(<block type="Constant" name="u" value="-2.5, 0, -0, 3"/>
    <block type="Abs" name="a"/><block type="Sign" name="s"/>
    <connect from="u" to="a"/><connect from="u" to="s"/>
    <log signal="a" name="a"/><log signal="s" name="s"/>)",
                                   R"(<simulation stop="0" step="1"/>)"));
  CHECK(t.header == std::vector<std::string>{"time", "a[0]", "a[1]", "a[2]", "a[3]", "s[0]", "s[1]",
                                             "s[2]", "s[3]"});
  // As written: "-0" would be a negative zero.
  CHECK(t.csv.substr(t.csv.find('\n') + 1) == "0,2.5,0,0,3,-1,0,0,1\n");
}

TEST_CASE("UnitDelay and ZeroOrderHold", "[blocks]") {
  const Table t = run_text(diagram(R"(
    <block type="Clock" name="t"/>
    <block type="ZeroOrderHold" name="held" sample_time="0.3"/>
    <block type="UnitDelay" name="delayed" sample_time="0.3" initial="-1"/>
    <connect from="t" to="held"/>
    <connect from="held" to="delayed"/>
    <log signal="held" name="held"/><log signal="delayed" name="delayed"/>)",
                                   R"(<simulation stop="1" step="0.1"/>)"));
  const std::vector<double> time = t.times(), held = t.column("held"),
                            delayed = t.column("delayed");
  REQUIRE(time.size() == 11);
  for (std::size_t i = 0; i < time.size(); ++i) {
    const double last_hit = std::floor(time[i] / 0.3 + 1e-9) * 0.3;
    CHECK(held[i] == Approx(last_hit).margin(1e-12));
    CHECK(delayed[i] == Approx(last_hit < 0.3 ? -1 : last_hit - 0.3).margin(1e-12));
  }
}

TEST_CASE("feedthrough declarations", "[blocks]") {
  auto make = [&](const std::string& type, const std::string& xml_params) {
    const CompiledModel m =
        compile_text(diagram(R"(<block type="Sine" name="src"/><block type=")" + type +
                             R"(" name="b" )" + xml_params + R"(/><connect from="src" to="b"/>)"));
    return m.blocks[1].block->inputs()[0].feedthrough;
  };
  CHECK(make("Gain", "") == Feedthrough::kDirect);
  CHECK(make("ZeroOrderHold", R"(sample_time="0.1")") == Feedthrough::kDirect);
  CHECK(make("UnitDelay", R"(sample_time="0.1")") == Feedthrough::kNone);
  CHECK(make("Integrator", "") == Feedthrough::kNone);
}

TEST_CASE("bad block parameters are errors at the block's line", "[blocks][errors]") {
  CHECK(compile_error(diagram(R"(<block type="Sum" name="s" signs="+x"/>)")) ==
        "test.xml:3: error: block 's' (Sum): signs must be a string of '+' and '-', like \"+-\" "
        "(got \"+x\")");
  CHECK(compile_error(diagram(R"(<block type="Saturation" name="s" lower="1" upper="0"/>)")) ==
        "test.xml:3: error: block 's' (Saturation): lower is above upper");
  CHECK(
      compile_error(diagram(R"(<block type="Sine" name="s" amplitude="1, 2" bias="1, 2, 3"/>)")) ==
      "test.xml:3: error: block 's' (Sine): amplitude, frequency, phase and bias: parameters "
      "have lengths 2 and 3; use one length, or scalars");
}

TEST_CASE("an empty or mismatched parameter vector is one error naming the block and parameter",
          "[blocks][errors]") {
  // Each used to read an element past the end (Saturation), or to come out as a signal of
  // width 0 that nothing could use.
  const auto error = [](const std::string& block) { return compile_error(diagram(block)); };
  CHECK(error(R"(<block type="Saturation" name="s" lower=""/>)") ==
        "test.xml:3: error: block 's' (Saturation): lower is empty; give one limit, or one per "
        "element");
  CHECK(error(R"(<block type="Saturation" name="s" upper=" "/>)") ==
        "test.xml:3: error: block 's' (Saturation): upper is empty; give one limit, or one per "
        "element");
  CHECK(error(R"(<block type="Saturation" name="s" lower="-1, -2" upper="1, 2, 3"/>)") ==
        "test.xml:3: error: block 's' (Saturation): lower and upper have different lengths (2 "
        "and 3); use one length, or scalars");
  CHECK(error(R"(<block type="Constant" name="k" value=""/>)") ==
        "test.xml:3: error: block 'k' (Constant): value is empty; give one value, or one per "
        "element");
  CHECK(error(R"(<block type="Gain" name="g" gain=""/>)") ==
        "test.xml:3: error: block 'g' (Gain): gain is empty; give a number, a vector or a matrix");
  CHECK(error(R"(<block type="Selector" name="p" indices=""/>)") ==
        "test.xml:3: error: block 'p' (Selector): indices is empty; give at least one index");
  CHECK(error(R"(<block type="Step" name="r" after=""/>)") ==
        "test.xml:3: error: block 'r' (Step): after is empty; give one value, or one per element");
  CHECK(error(R"(<block type="Sine" name="w" frequency=""/>)") ==
        "test.xml:3: error: block 'w' (Sine): frequency is empty; give one value, or one per "
        "element");
  CHECK(error(R"(<block type="Integrator" name="x" initial=""/>)") ==
        "test.xml:3: error: block 'x' (Integrator): initial is empty; give one value, or one per "
        "element");
  CHECK(error(R"(<block type="UnitDelay" name="z" sample_time="0.1" initial=""/>)") ==
        "test.xml:3: error: block 'z' (UnitDelay): initial is empty; give one value, or one per "
        "element");
  CHECK(error(R"(<block type="RBFIdentifier" name="id" sample_time="0.1" center0=""/>)") ==
        "test.xml:3: error: block 'id' (RBFIdentifier): center0 is empty; give 1, m or m*n "
        "values");
}

TEST_CASE("expressions: numbers, parameters, vectors and matrices", "[expression]") {
  ExpressionScope scope;
  scope.define("tau", 0.5);
  CHECK(scope.scalar("1/tau") == 2);
  CHECK(scope.scalar(" 2.5e-3 ") == 0.0025);
  CHECK(scope.scalar("2*pi") == Approx(2 * M_PI));
  CHECK(scope.vector("1, min(2, 3), tau") == Eigen::Vector3d(1, 2, 0.5));
  bool rows = false;
  const Eigen::MatrixXd m = scope.matrix("1, 2; 3, 4", &rows);
  CHECK(rows);
  CHECK(m(1, 0) == 3);
  CHECK_THROWS_WITH(scope.scalar("1, 2"), "expected one value, got a list: '1, 2'");
  CHECK_THROWS_WITH(scope.scalar("1/0"), "'1/0' is not a finite number");
  CHECK_THROWS_WITH(scope.matrix("1, 2; 3"), "matrix rows have different lengths in '1, 2; 3'");
  // A plain number, read without splitting: a 1x1 matrix, a vector of one, without rows.
  rows = true;
  const Eigen::MatrixXd one = scope.matrix(" 0.9 ", &rows);
  CHECK(!rows);
  CHECK((one.rows() == 1 && one.cols() == 1 && one(0, 0) == 0.9));
  CHECK(scope.vector("+4e2") == Eigen::VectorXd::Constant(1, 400));
  CHECK_THROWS_WITH(scope.matrix("inf"), "'inf' is not a finite number");
  CHECK_THROWS_WITH(scope.vector("nan"), "'nan' is not a finite number");
}

TEST_CASE("a Sum of two scalars gives the general loop's bits, signed zeros included", "[blocks]") {
  // 0 + s0·u0 + s1·u1 with s = ±1, as the loop over any number of inputs adds.
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<double> values{0.0, -0.0, 1.5, -2.25, 1e300, -1e-300, inf, -inf};
  for (const char* signs : {"++", "+-", "-+", "--"}) {
    blocks::Sum sum(signs);
    BlockHarness h(sum, {1, 1});
    const double s0 = signs[0] == '+' ? 1 : -1, s1 = signs[1] == '+' ? 1 : -1;
    for (double a : values) {
      for (double b : values) {
        h.set_input(0, {a});
        h.set_input(1, {b});
        h.output();
        double expected = 0;
        expected += s0 * a;
        expected += s1 * b;
        INFO(signs << " " << a << " " << b);
        if (std::isnan(expected)) {
          CHECK(std::isnan(h.value(0)));
        } else {
          CHECK(std::bit_cast<std::uint64_t>(h.value(0)) == std::bit_cast<std::uint64_t>(expected));
        }
      }
    }
  }
}
