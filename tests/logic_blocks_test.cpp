// The logic and switching blocks (blocks/logic.h): ports and widths, feedthrough, truth
// tables, parameter errors pinned as text, and runs against closed forms whose switches the
// engine must locate.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "blockflow/error.h"
#include "blockflow/expression.h"
#include "library.h"
#include "logic.h"
#include "support.h"

using namespace blockflow;
using namespace blockflow::testing;

namespace {

std::vector<std::string> names(const std::vector<PortDeclaration>& ports) {
  std::vector<std::string> out;
  for (const PortDeclaration& p : ports) out.push_back(p.name);
  return out;
}

// Every input direct feedthrough, and the output depending on all of them.
bool all_direct(const Block& block) {
  bool direct = block.outputs().size() == 1 && block.outputs()[0].depends_on.on_direct_inputs();
  for (const PortDeclaration& p : block.inputs()) direct &= p.feedthrough == Feedthrough::kDirect;
  return direct;
}

int output_width(const Block& block, std::vector<int> inputs) {
  std::vector<int> out{block.outputs()[0].width};
  block.infer_output_widths(inputs, out);
  return out[0];
}

struct Counts {
  int modes, crossings;
};
Counts declared(Block& block, std::vector<int> inputs) {
  std::vector<int> out{output_width(block, inputs)};
  Configuration config(inputs, out);
  block.configure(config);
  return {config.mode_count(), config.zero_crossing_count()};
}

std::vector<double> outputs(BlockHarness& h, int width) {
  h.output();
  std::vector<double> y;
  for (int i = 0; i < width; ++i) y.push_back(h.value(0, i));
  return y;
}

// The error compiling one block written as `block` (its line is line 3).
std::string error_of(const std::string& block) {
  return compile_error(diagram(block));
}

// The largest |column - exact(t)| over a run's rows.
double worst_error(const Table& t, const std::string& column,
                   const std::function<double(double)>& exact) {
  double worst = 0;
  const std::vector<double> time = t.times(), y = t.column(column);
  for (std::size_t i = 0; i < time.size(); ++i)
    worst = std::max(worst, std::abs(y[i] - exact(time[i])));
  return worst;
}

// The smallest distance from `time` to a step of the run.
double nearest_step(const Table& t, double time) {
  double nearest = 1e300;
  for (double step : t.times()) nearest = std::min(nearest, std::abs(step - time));
  return nearest;
}

// max_step: an integrand that is piecewise constant (or linear) has a zero error estimate,
// so dopri5's steps grow without bound, and a step of 1.6 s from t = 5/12 stepped over the
// whole window [13/12, 17/12] of sin 2 pi t >= 1/2 with no stage inside it: the engine sees a
// sign change only at a step's ends and stages. A maximum step under the window's width
// keeps every switch visible.
const char* kDopri5 =
    R"(<simulation stop="2" solver="dopri5" rtol="1e-10" atol="1e-12" max_step="0.1"/>)";
const char* kDopri5Off =
    R"(<simulation stop="2" solver="dopri5" rtol="1e-10" atol="1e-12" max_step="0.1" )"
    R"(zero_crossings="off"/>)";

}  // namespace

// --- RelationalOperator -----------------------------------------------------------------

TEST_CASE("RelationalOperator: ports, widths, feedthrough and every operator's truth table",
          "[blocks][logic]") {
  const auto block = make_builtin_block("RelationalOperator");
  CHECK(names(block->inputs()) == std::vector<std::string>{"u1", "u2"});
  CHECK(names(block->outputs()) == std::vector<std::string>{"y"});
  CHECK(all_direct(*block));
  CHECK(output_width(*block, {3, 1}) == 3);
  CHECK(output_width(*block, {1, 4}) == 4);
  const Counts counts = declared(*block, {3, 1});
  CHECK(counts.modes == 3);
  CHECK(counts.crossings == 3);

  // u1 = 1, 2, 3 against u2 = 2 (expanded), and NaN, which compares false but for ~=.
  const std::map<std::string, std::vector<double>> truth = {
      {"==", {0, 1, 0, 0}}, {"~=", {1, 0, 1, 1}}, {"!=", {1, 0, 1, 1}}, {"<", {1, 0, 0, 0}},
      {"<=", {1, 1, 0, 0}}, {">=", {0, 1, 1, 0}}, {">", {0, 0, 1, 0}}};
  for (const auto& [op, expected] : truth) {
    INFO(op);
    const auto r = make_builtin_block("RelationalOperator", {{"operator", " " + op + " "}});
    BlockHarness h(*r, {4, 1});
    h.set_input(0, {1, 2, 3, std::nan("")});
    h.set_input(1, {2});
    CHECK(outputs(h, 4) == expected);
  }
}

TEST_CASE("RelationalOperator: < as the XML writes it, and its errors", "[blocks][logic]") {
  const Table t = run_text(diagram(R"(
    <block type="Constant" name="a" value="1, 2, 3"/><block type="Constant" name="b" value="2"/>
    <block type="RelationalOperator" name="lt" operator="&lt;"/>
    <block type="RelationalOperator" name="le" operator="&lt;="/>
    <connect from="a" to="lt.1"/><connect from="b" to="lt.u2"/>
    <connect from="a" to="le.1"/><connect from="b" to="le.2"/>
    <log signal="lt" name="lt"/><log signal="le" name="le"/>)",
                                   R"(<simulation stop="0" step="1"/>)"));
  CHECK(t.rows.at(0) == std::vector<double>{0, 1, 0, 0, 1, 1, 0});

  CHECK(error_of(R"(<block type="RelationalOperator" name="r" operator="=&lt;"/>)") ==
        "test.xml:3: error: block 'r' (RelationalOperator): operator must be '==', '~=', '<', "
        "'<=', '>=' or '>' (or '!='), not '=<'; did you mean '==', '<' or '<='?");
  CHECK(error_of(R"(<block type="RelationalOperator" name="r" operator="equals"/>)") ==
        "test.xml:3: error: block 'r' (RelationalOperator): operator must be '==', '~=', '<', "
        "'<=', '>=' or '>' (or '!='), not 'equals'");
  CHECK(compile_error(diagram(R"(
    <block type="Constant" name="a" value="1, 2, 3"/><block type="Constant" name="b" value="1, 2"/>
    <block type="RelationalOperator" name="r"/>
    <connect from="a" to="r.1"/><connect from="b" to="r.2"/>)")) ==
        "test.xml:5: error: block 'r' (RelationalOperator): input 'u2' has width 2, expected 3 "
        "or 1");
}

TEST_CASE("RelationalOperator: a Clock against a constant, integrated across the switch",
          "[blocks][logic][zc]") {
  // y = (t OP 0.3): its integral is max(0, t - 0.3) for > and >=, min(t, 0.3) for < and <=.
  for (const char* op : {"&gt;", "&gt;=", "&lt;", "&lt;="}) {
    const bool above = op[1] == 'g';
    INFO(op);
    const std::string body = std::string(R"(
      <block type="Clock" name="t"/><block type="Constant" name="c" value="0.3"/>
      <block type="RelationalOperator" name="r" operator=")") +
                             op + R"("/>
      <block type="Integrator" name="area"/>
      <connect from="t" to="r.1"/><connect from="c" to="r.2"/><connect from="r" to="area"/>
      <log signal="area" name="area"/>)";
    const auto exact = [&](double t) { return above ? std::max(0.0, t - 0.3) : std::min(t, 0.3); };
    const Table on = run_text(diagram(body, kDopri5));
    CHECK(on.summary.zero_crossings == 1);
    CHECK(nearest_step(on, 0.3) < 1e-12);
    const double error = worst_error(on, "area", exact);
    WARN("RelationalOperator " << op << " 0.3 on a Clock: max |area - exact| = " << error);
    CHECK(error < 1e-12);
    // Without the crossing the solver steps over the switch: the check above can fail.
    const Table off = run_text(diagram(body, kDopri5Off));
    CHECK(off.summary.zero_crossings == 0);
    CHECK(worst_error(off, "area", exact) > 1e-12);
  }
}

// --- CompareToConstant ------------------------------------------------------------------

TEST_CASE("CompareToConstant: ports, widths, truth table, errors", "[blocks][logic]") {
  const auto block =
      make_builtin_block("CompareToConstant", {{"operator", ">="}, {"constant", "2"}});
  CHECK(names(block->inputs()) == std::vector<std::string>{"u"});
  CHECK(all_direct(*block));
  CHECK(output_width(*block, {3}) == 3);
  CHECK(declared(*block, {3}).crossings == 3);
  BlockHarness h(*block, {3});
  h.set_input(0, {1, 2, 3});
  CHECK(outputs(h, 3) == std::vector<double>{0, 1, 1});

  // A vector constant, element by element; a scalar input expands against it.
  const auto vector =
      make_builtin_block("CompareToConstant", {{"operator", "=="}, {"constant", "1, 2, 3"}});
  CHECK(output_width(*vector, {1}) == 3);
  BlockHarness hv(*vector, {1});
  hv.set_input(0, {2});
  CHECK(outputs(hv, 3) == std::vector<double>{0, 1, 0});

  CHECK(error_of(R"(<block type="CompareToConstant" name="c" operator="=>"/>)") ==
        "test.xml:3: error: block 'c' (CompareToConstant): operator must be '==', '~=', '<', "
        "'<=', '>=' or '>' (or '!='), not '=>'; did you mean '==', '>=' or '>'?");
  CHECK(error_of(R"(<block type="CompareToConstant" name="c" constant=""/>)") ==
        "test.xml:3: error: block 'c' (CompareToConstant): constant is empty; give a number, or "
        "one per element");
  CHECK(compile_error(diagram(R"(<block type="Constant" name="a" value="1, 2"/>
    <block type="CompareToConstant" name="c" constant="1, 2, 3"/><connect from="a" to="c"/>)")) ==
        "test.xml:4: error: block 'c' (CompareToConstant): input 'u' has width 2, but the "
        "constant has 3 elements (one of them may be a scalar, or both as wide)");
  // A constant shorter than the input: refused, not read past its end.
  CHECK(compile_error(diagram(R"(<block type="Constant" name="a" value="1, 2, 3"/>
    <block type="CompareToConstant" name="c" constant="1, 2"/><connect from="a" to="c"/>)")) ==
        "test.xml:4: error: block 'c' (CompareToConstant): input 'u' has width 3, but the "
        "constant has 2 elements (one of them may be a scalar, or both as wide)");
}

TEST_CASE("CompareToConstant: a sine above 1/2, integrated across its switches",
          "[blocks][logic][zc]") {
  // sin 2 pi t >= 1/2 on [1/12, 5/12] + k: the area grows by 1/3 per period.
  const std::string body = R"(
    <block type="Sine" name="w" frequency="1"/>
    <block type="CompareToConstant" name="c" operator=">=" constant="0.5"/>
    <block type="Integrator" name="area"/>
    <connect from="w" to="c"/><connect from="c" to="area"/><log signal="area" name="area"/>)";
  const auto exact = [](double t) {
    const double k = std::floor(t), s = t - k;
    return k / 3 + std::clamp(s - 1.0 / 12, 0.0, 1.0 / 3);
  };
  const Table on = run_text(diagram(body, kDopri5));
  CHECK(on.summary.zero_crossings == 4);
  const double error = worst_error(on, "area", exact);
  WARN("CompareToConstant sin >= 1/2: max |area - exact| = " << error);
  CHECK(error < 1e-10);
  CHECK(worst_error(run_text(diagram(body, kDopri5Off)), "area", exact) > 1e-9);
}

// --- LogicalOperator --------------------------------------------------------------------

TEST_CASE("LogicalOperator: every operator's truth table, nonzero as true", "[blocks][logic]") {
  // The four combinations, with true written as numbers other than 1.
  const std::vector<double> a = {0, 0, -2.5, 1}, b = {0, 3, 0, 1e-300};
  const std::map<std::string, std::vector<double>> truth = {
      {"AND", {0, 0, 0, 1}},  {"OR", {0, 1, 1, 1}},  {"XOR", {0, 1, 1, 0}},
      {"NAND", {1, 1, 1, 0}}, {"NOR", {1, 0, 0, 0}}, {"and", {0, 0, 0, 1}}};
  for (const auto& [op, expected] : truth) {
    INFO(op);
    const auto block = make_builtin_block("LogicalOperator", {{"operator", op}});
    CHECK(names(block->inputs()) == std::vector<std::string>{"1", "2"});
    CHECK(all_direct(*block));
    CHECK(declared(*block, {4, 4}).crossings == 0);
    BlockHarness h(*block, {4, 4});
    h.set_input(0, a);
    h.set_input(1, b);
    CHECK(outputs(h, 4) == expected);
  }

  const auto no = make_builtin_block("LogicalOperator", {{"operator", "NOT"}});
  CHECK(names(no->inputs()) == std::vector<std::string>{"1"});
  BlockHarness h(*no, {3});
  h.set_input(0, {0, 2, -1});
  CHECK(outputs(h, 3) == std::vector<double>{1, 0, 0});

  // Three inputs, one scalar: XOR is true for an odd number of trues.
  const auto x3 = make_builtin_block("LogicalOperator", {{"operator", "XOR"}, {"inputs", "3"}});
  CHECK(output_width(*x3, {2, 1, 2}) == 2);
  BlockHarness h3(*x3, {2, 1, 2});
  h3.set_input(0, {1, 1});
  h3.set_input(1, {1});
  h3.set_input(2, {1, 0});
  CHECK(outputs(h3, 2) == std::vector<double>{1, 0});

  // One input: over its elements.
  for (const auto& [op, expected] :
       std::map<std::string, double>{{"AND", 0}, {"OR", 1}, {"XOR", 0}, {"NAND", 1}, {"NOR", 0}}) {
    INFO(op << " over elements");
    const auto one = make_builtin_block("LogicalOperator", {{"operator", op}, {"inputs", "1"}});
    CHECK(output_width(*one, {3}) == 1);
    BlockHarness h1(*one, {3});
    h1.set_input(0, {1, 0, 5});
    CHECK(outputs(h1, 1) == std::vector<double>{expected});
  }
}

TEST_CASE("LogicalOperator: parameter errors", "[blocks][logic]") {
  CHECK(error_of(R"(<block type="LogicalOperator" name="l" operator="NOT" inputs="2"/>)") ==
        "test.xml:3: error: block 'l' (LogicalOperator): operator 'NOT' takes one input, not 2 "
        "(inputs=\"2\")");
  CHECK(error_of(R"(<block type="LogicalOperator" name="l" operator="XAND"/>)") ==
        "test.xml:3: error: block 'l' (LogicalOperator): operator must be 'AND', 'OR', 'NOT', "
        "'XOR', 'NAND' or 'NOR', not 'XAND'; did you mean 'AND' or 'NAND'?");
  CHECK(error_of(R"(<block type="LogicalOperator" name="l" inputs="0"/>)") ==
        "test.xml:3: error: block 'l' (LogicalOperator): inputs must be a whole number >= 1 "
        "(got 0)");
  CHECK(error_of(R"(<block type="LogicalOperator" name="l" inputs="2.5"/>)") ==
        "test.xml:3: error: block 'l' (LogicalOperator): inputs must be a whole number >= 1 "
        "(got 2.5)");
}

// --- Switch -----------------------------------------------------------------------------

TEST_CASE("Switch: ports, widths, each criterion element-wise", "[blocks][logic]") {
  const auto block = make_builtin_block("Switch");
  CHECK(names(block->inputs()) == std::vector<std::string>{"u1", "u2", "u3"});
  CHECK(all_direct(*block));
  CHECK(output_width(*block, {4, 1, 1}) == 4);
  CHECK(output_width(*block, {1, 4, 1}) == 4);
  const Counts scalar_control = declared(*block, {4, 1, 4});
  CHECK(scalar_control.modes == 1);
  CHECK(scalar_control.crossings == 1);
  CHECK(declared(*block, {4, 4, 1}).crossings == 4);

  const std::map<std::string, std::vector<double>> truth = {{"u2>=threshold", {-1, -1, 30, 40}},
                                                            {"u2 > Threshold", {-1, -1, -1, 40}},
                                                            {"u2~=0", {10, -1, 30, 40}},
                                                            {"u2!=0", {10, -1, 30, 40}}};
  for (const auto& [criterion, expected] : truth) {
    INFO(criterion);
    const auto sw = make_builtin_block("Switch", {{"criterion", criterion}, {"threshold", "0.5"}});
    BlockHarness h(*sw, {4, 4, 1});
    h.set_input(0, {10, 20, 30, 40});
    h.set_input(1, {-1, 0, 0.5, 1});
    h.set_input(2, {-1});
    CHECK(outputs(h, 4) == expected);
  }
  // A scalar control switches the whole vector.
  BlockHarness h(*block, {2, 1, 2});
  h.set_input(0, {1, 2});
  h.set_input(1, {0});
  h.set_input(2, {3, 4});
  CHECK(outputs(h, 2) == std::vector<double>{1, 2});
  h.set_input(1, {-1e-300});
  CHECK(outputs(h, 2) == std::vector<double>{3, 4});

  CHECK(error_of(R"(<block type="Switch" name="s" criterion="u2=>threshold"/>)") ==
        "test.xml:3: error: block 's' (Switch): criterion must be 'u2>=threshold', "
        "'u2>threshold' or 'u2~=0' (or 'u2!=0'), not 'u2=>threshold'; did you mean 'u2>=threshold' "
        "or "
        "'u2>threshold'?");
  CHECK(error_of(R"(<block type="Switch" name="s" criterion="u1>0"/>)") ==
        "test.xml:3: error: block 's' (Switch): criterion must be 'u2>=threshold', "
        "'u2>threshold' or 'u2~=0' (or 'u2!=0'), not 'u1>0'");
}

TEST_CASE("Switch: a sine criterion, integrated across the switches", "[blocks][logic][zc]") {
  // y = t while sin 2 pi t >= 1/2 (on [1/12, 5/12] + k), else 2. Over [0, T] its integral is
  // 2 T plus, over each window [a, b] inside, the integral of t - 2.
  const std::string body = R"(
    <block type="Clock" name="t"/><block type="Sine" name="w" frequency="1"/>
    <block type="Constant" name="two" value="2"/>
    <block type="Switch" name="sw" criterion="u2 >= threshold" threshold="0.5"/>
    <block type="Integrator" name="area"/>
    <connect from="t" to="sw.1"/><connect from="w" to="sw.2"/><connect from="two" to="sw.3"/>
    <connect from="sw" to="area"/><log signal="area" name="area"/>)";
  const auto exact = [](double t) {
    double area = 2 * t;
    for (int k = 0; k < 2; ++k) {
      const double a = std::min(t, k + 1.0 / 12), b = std::min(t, k + 5.0 / 12);
      area += (b * b - a * a) / 2 - 2 * (b - a);
    }
    return area;
  };
  const Table on = run_text(diagram(body, kDopri5));
  CHECK(on.summary.zero_crossings == 4);  // the four switches in [0, 2]
  for (double s : {1.0 / 12, 5.0 / 12, 13.0 / 12, 17.0 / 12}) {
    INFO("switch at " << s);
    CHECK(nearest_step(on, s) < 1e-12);
  }
  const double error = worst_error(on, "area", exact);
  WARN("Switch on sin >= 1/2: max |area - exact| = " << error);
  CHECK(error < 1e-11);
  const Table off = run_text(diagram(body, kDopri5Off));
  CHECK(off.summary.zero_crossings == 0);
  CHECK(worst_error(off, "area", exact) > 1e-9);
}

// --- MultiportSwitch --------------------------------------------------------------------

TEST_CASE("MultiportSwitch: ports, widths, truncated selector, out of range", "[blocks][logic]") {
  const auto block = make_builtin_block("MultiportSwitch");  // 3 data inputs
  CHECK(names(block->inputs()) == std::vector<std::string>{"1", "2", "3", "4"});
  CHECK(block->inputs()[0].width == 1);  // the selector
  CHECK(all_direct(*block));
  CHECK(output_width(*block, {1, 1, 3, 1}) == 3);
  const Counts counts = declared(*block, {1, 1, 3, 1});
  CHECK(counts.modes == 1);
  CHECK(counts.crossings == 4);  // at 1, 2, 3 and 4

  BlockHarness h(*block, {1, 1, 3, 1});
  h.set_input(1, {10});
  h.set_input(2, {20, 21, 22});
  h.set_input(3, {30});
  const std::map<double, std::vector<double>> chosen = {
      {1, {10, 10, 10}},   {1.999, {10, 10, 10}}, {2, {20, 21, 22}},
      {2.7, {20, 21, 22}}, {3, {30, 30, 30}},     {3.999999, {30, 30, 30}}};
  for (const auto& [selector, expected] : chosen) {
    INFO("selector " << selector);
    h.set_input(0, {selector});
    CHECK(outputs(h, 3) == expected);
  }
  const auto failure = [&](double selector) {
    h.set_input(0, {selector});
    try {
      h.output();
    } catch (const BlockError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK(failure(0.5) ==
        "input 1 (the selector) is 0.5, which truncates to 0; the data inputs are numbered 1 "
        "to 3 (ports 2 to 4)");
  CHECK(failure(-0.5) ==
        "input 1 (the selector) is -0.5, which truncates to -0; the data inputs are numbered 1 "
        "to 3 (ports 2 to 4)");
  CHECK(failure(4) ==
        "input 1 (the selector) is 4, which truncates to 4; the data inputs are numbered 1 to 3 "
        "(ports 2 to 4)");
  CHECK(failure(std::nan("")) ==
        "input 1 (the selector) is nan, which truncates to nan; the data inputs are numbered 1 "
        "to 3 (ports 2 to 4)");

  CHECK(error_of(R"(<block type="MultiportSwitch" name="m" inputs="0"/>)") ==
        "test.xml:3: error: block 'm' (MultiportSwitch): inputs must be a whole number >= 1 "
        "(got 0)");
  CHECK(compile_error(diagram(R"(<block type="Constant" name="a" value="1, 2"/>
    <block type="Constant" name="b" value="1, 2, 3"/><block type="Constant" name="s" value="1"/>
    <block type="MultiportSwitch" name="m" inputs="2"/>
    <connect from="s" to="m.1"/><connect from="a" to="m.2"/><connect from="b" to="m.3"/>)")) ==
        "test.xml:5: error: block 'm' (MultiportSwitch): input 2 has width 2, but the widest "
        "data input has 3; give the data inputs one width, or scalars");
  // The selector is declared scalar: the engine itself refuses a vector there.
  CHECK(compile_error(diagram(R"(<block type="Constant" name="b" value="1, 2, 3"/>
    <block type="MultiportSwitch" name="m" inputs="2"/>
    <connect from="b" to="m.1"/><connect from="b" to="m.2"/><connect from="b" to="m.3"/>)")) ==
        "test.xml:4: error: width mismatch: input '1' of block 'm' (MultiportSwitch) takes "
        "width 1, but output 'y' of block 'b' (Constant) has width 3");
}

TEST_CASE("MultiportSwitch: a rising selector, integrated, and the run's end past its range",
          "[blocks][logic][zc]") {
  // selector = 1 + t picks 1, 2, 3 on [0, 1), [1, 2), [2, 2.5]: the area is piecewise linear.
  const std::string body = R"(
    <block type="Clock" name="t"/><block type="Constant" name="one" value="1"/>
    <block type="Sum" name="s"/>
    <block type="Constant" name="d1" value="1"/><block type="Constant" name="d2" value="2"/>
    <block type="Constant" name="d3" value="3"/>
    <block type="MultiportSwitch" name="m" inputs="3"/>
    <block type="Integrator" name="area"/>
    <connect from="t" to="s.1"/><connect from="one" to="s.2"/><connect from="s" to="m.1"/>
    <connect from="d1" to="m.2"/><connect from="d2" to="m.3"/><connect from="d3" to="m.4"/>
    <connect from="m" to="area"/><log signal="area" name="area"/>)";
  const auto exact = [](double t) { return t < 1 ? t : t < 2 ? 1 + 2 * (t - 1) : 3 + 3 * (t - 2); };
  const std::string dopri5 = R"(<simulation stop="2.5" solver="dopri5" rtol="1e-10"/>)";
  const Table on = run_text(diagram(body, dopri5));
  CHECK(on.summary.zero_crossings == 2);
  const double error = worst_error(on, "area", exact);
  WARN("MultiportSwitch on 1 + t: max |area - exact| = " << error);
  CHECK(error < 1e-12);

  // Past 4 the selector names no data input: the run stops there, naming block and time.
  const CompiledModel model =
      compile_text(diagram(body, R"(<simulation stop="4" solver="rk4" step="0.25"/>)"));
  const SimulationError failure = run_failure(model);
  CHECK(std::string(failure.what()) ==
        "test.xml:8: error: block 'm' (MultiportSwitch, built-in) threw at t = 3: input 1 (the "
        "selector) is 4, which truncates to 4; the data inputs are numbered 1 to 3 (ports 2 "
        "to 4)");
  CHECK(failure.time() == 3);
}
