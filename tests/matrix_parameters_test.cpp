// Vectors and matrices as diagram parameters, and MATLAB's bracket literals wherever a vector
// or matrix is written (issue 21): `<parameter name="A" value="[0 1; -4 -0.4]"/>`, `A="A"`.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "blockflow/diagram.h"

#include "blockflow/expression.h"
#include "library.h"
#include "routing.h"
#include "support.h"

using namespace blockflow;
using namespace blockflow::testing;

namespace {

Eigen::MatrixXd rows_of(std::initializer_list<std::initializer_list<double>> rows) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(rows.size()),
                    static_cast<Eigen::Index>(rows.begin()->size()));
  Eigen::Index r = 0;
  for (const auto& row : rows) {
    Eigen::Index c = 0;
    for (double x : row) m(r, c++) = x;
    ++r;
  }
  return m;
}

}  // namespace

TEST_CASE("bracket literals spell the shapes lists and rows do", "[expression][matrix]") {
  ExpressionScope scope;
  scope.define("k", 2);
  bool rows = true;
  // A row without ';' is a list: a column, as "1, 2, 3" is.
  CHECK(scope.matrix("[1 2 3]", &rows) == Eigen::Vector3d(1, 2, 3));
  CHECK(!rows);
  CHECK(scope.vector("[1, 2, 3]") == Eigen::Vector3d(1, 2, 3));
  CHECK(scope.matrix(" [0 1; -4 -0.4] ", &rows) == rows_of({{0, 1}, {-4, -0.4}}));
  CHECK(rows);
  // A column: rows of one, usable as a vector too.
  const Eigen::MatrixXd column = scope.matrix("[0.5; k]", &rows);
  CHECK((rows && column.rows() == 2 && column.cols() == 1));
  CHECK(scope.vector("[0.5; k]") == Eigen::Vector2d(0.5, 2));
  // Spaces separate elements between operands only, as in MATLAB.
  CHECK(scope.vector("[1 -2]") == Eigen::Vector2d(1, -2));
  CHECK(scope.vector("[1 - 2]") == Eigen::VectorXd::Constant(1, -1));
  CHECK(scope.vector("[1 -  2]") == Eigen::VectorXd::Constant(1, -1));
  CHECK(scope.vector("[k*2 k]") == Eigen::Vector2d(4, 2));
  CHECK(scope.vector("[k ^ 2, -k]") == Eigen::Vector2d(4, -2));
  CHECK(scope.vector("[min(1, 3) (k + 1)]") == Eigen::Vector2d(1, 3));
  // Line ends separate rows; a ';' before one makes no empty row.
  CHECK(scope.matrix("[1 2\n 3 4]", &rows) == rows_of({{1, 2}, {3, 4}}));
  CHECK(scope.matrix("[1 2;\n 3 4;]", &rows) == rows_of({{1, 2}, {3, 4}}));
  CHECK(scope.matrix("[1 1;]", &rows) == rows_of({{1, 1}}));
  CHECK(rows);
  CHECK(scope.vector("[]").size() == 0);
  CHECK(scope.scalar("[2.5]") == 2.5);
  CHECK(scope.scalar("[k]") == 2);
  // An operator with spaces on both sides joins its operands, whichever it is.
  CHECK(scope.vector("[k > 1 ? 3 : 4  k != 2]") == Eigen::Vector2d(3, 0));
  CHECK(scope.vector("[\t1\t-2\r\n]") == Eigen::Vector2d(1, -2));
}

TEST_CASE("a bad bracket literal is one error saying what is wrong", "[expression][matrix]") {
  ExpressionScope scope;
  CHECK_THROWS_WITH(scope.matrix("[1 2; 3]"), "matrix rows have different lengths in '[1 2; 3]'");
  CHECK_THROWS_WITH(scope.vector("[1 2] * 2"),
                    "a vector or matrix in brackets stands alone, without arithmetic: '[1 2] * 2'");
  CHECK_THROWS_WITH(scope.matrix("[[1 2]; [3 4]]"),
                    "one vector or matrix in one pair of brackets, without arithmetic, brackets "
                    "inside or joining: write '[1 2; 3 4]', not '[[1 2]; [3 4]]'");
  CHECK_THROWS_WITH(scope.vector("[1 2] + [3 4]"),
                    "one vector or matrix in one pair of brackets, without arithmetic, brackets "
                    "inside or joining: write '[1 2; 3 4]', not '[1 2] + [3 4]'");
  CHECK_THROWS_WITH(scope.vector("[1 2 3]'"),
                    "transposing (') is not supported: write a column with ';', as [1; 2; 3], not "
                    "'[1 2 3]''");
  CHECK_THROWS_WITH(scope.vector("[(1 2]"), "unbalanced parentheses in '[(1 2]'");
  CHECK_THROWS_WITH(scope.vector("[1) (2]"), "unbalanced parentheses in '[1) (2]'");
  CHECK_THROWS_WITH(scope.vector("[0:0.1:1]"),
                    "ranges (a:step:b) are not supported: write the elements, not '[0:0.1:1]'");
  CHECK_THROWS_WITH(scope.vector("[1,,2]"), "an empty element in '[1,,2]'");
  CHECK_THROWS_WITH(scope.vector("[1 2; 3 4]"),
                    "expected a vector, got a 2x2 matrix: '[1 2; 3 4]'");
  CHECK_THROWS_WITH(scope.scalar("[1 2]"), "expected one value, got a vector of 2: '[1 2]'");
  CHECK_THROWS_WITH(scope.vector("[1 x]"), "unknown parameter 'x' in 'x' (in '[1 x]')");
  CHECK_THROWS_WITH(scope.vector("[1 1/0]"), "'1/0' is not a finite number (in '[1 1/0]')");
}

TEST_CASE("a scope holds vectors and matrices by name, for naming whole only",
          "[expression][matrix]") {
  ExpressionScope outer;
  outer.define("A", outer.value("[0 1; -4 -0.4]"));
  outer.define("v", outer.value("1, 2, 3"));
  outer.define("one", outer.value("[7]"));  // a 1x1 value is a number
  outer.define("seven", outer.value("[7;]"));
  CHECK(outer.scalar("seven + one") == 14);
  CHECK(outer.defines("A"));
  CHECK(outer.names() == std::vector<std::string>{"A", "one", "pi", "seven", "v"});
  bool rows = false;
  CHECK(outer.matrix("A", &rows) == rows_of({{0, 1}, {-4, -0.4}}));
  CHECK(rows);
  CHECK(outer.vector(" v ") == Eigen::Vector3d(1, 2, 3));
  CHECK(outer.scalar("one + 1") == 8);
  CHECK_THROWS_WITH(outer.scalar("A"), "expected one value, got a 2x2 matrix: 'A'");
  CHECK_THROWS_WITH(outer.scalar("2*A"),
                    "'A' is a 2x2 matrix: arithmetic is for numbers only, and '2*A' uses it in "
                    "some; an attribute that takes a vector or matrix may name it alone");
  CHECK_THROWS_WITH(outer.vector("A"), "expected a vector, got a 2x2 matrix: 'A'");
  CHECK_THROWS_WITH(outer.vector("v, 1"), "expected one value, got a vector of 3: 'v'");
  CHECK_THROWS_WITH(outer.vector("[v 1]"),
                    "brackets do not join vectors or matrices: 'v' in '[v 1]' is a vector of 3");

  // A nested scope starts with its parent's values, and may hide one with another kind.
  ExpressionScope inner;
  inner.define_all(outer);
  CHECK(inner.vector("v") == Eigen::Vector3d(1, 2, 3));
  inner.define("A", 3.0);
  CHECK(inner.scalar("2*A") == 6);
  inner.define("one", inner.value("[1 2]"));
  CHECK_THROWS_WITH(inner.scalar("one"), "expected one value, got a vector of 2: 'one'");
  CHECK(outer.scalar("one") == 7);
}

TEST_CASE("diagram and subsystem parameters hold matrices, and --set and <set> replace them",
          "[expression][matrix][hierarchy]") {
  // y = K u: [1 2; 3 4] [1; -1] = [-1; -1]; the column c = [0.5; k].
  const std::string body = R"(
    <parameters>
      <parameter name="K" value="[1 2; 3 4]"/>
      <parameter name="u0" value="[1 -1]"/>
      <parameter name="k" value="2"/>
      <parameter name="c" value="[0.5; k]"/>
    </parameters>
    <block type="Constant" name="u" value="u0"/>
    <block type="Gain" name="g" gain="K"/>
    <block type="Constant" name="c" value="c"/>
    <subsystem name="s">
      <parameters><parameter name="M" value="[2 0; 0 2]"/></parameters>
      <inport name="in"/><outport name="out"/>
      <block type="Gain" name="m" gain="M"/>
      <connect from="in" to="m"/><connect from="m" to="out"/>
    </subsystem>
    <connect from="u" to="g"/><connect from="g" to="s.in"/>
    <log signal="g" name="g"/><log signal="c" name="c"/><log signal="s.out" name="s"/>)";
  const Table t = run_text(diagram(body));
  CHECK(t.column("g[0]").back() == -1);
  CHECK(t.column("g[1]").back() == -1);
  CHECK(t.column("c[0]").back() == 0.5);
  CHECK(t.column("c[1]").back() == 2);
  CHECK(t.column("s[1]").back() == -2);

  CompileOptions options;
  options.parameter_overrides = {{"K", "[0 1; 1 0]"}, {"s.M", "[1 0; 0 -1]"}, {"k", "5"}};
  const Table set = run_text(diagram(body), options);
  CHECK(set.column("g[0]").back() == -1);  // [0 1; 1 0] [1; -1] = [-1; 1]
  CHECK(set.column("g[1]").back() == 1);
  CHECK(set.column("s[1]").back() == -1);  // [1 0; 0 -1] [-1; 1]
  CHECK(set.column("c[1]").back() == 5);

  // A <set> is evaluated outside the subsystem: it may name the diagram's matrix.
  std::string with_set = body;
  with_set.replace(with_set.find(R"(<subsystem name="s">)"), 20,
                   R"(<subsystem name="s"><set name="M" value="K"/>)");
  const Table outside = run_text(diagram(with_set));
  CHECK(outside.column("s[0]").back() == -3);  // K [-1; -1]
  CHECK(outside.column("s[1]").back() == -7);
}

TEST_CASE("arithmetic on a matrix parameter is an error at the attribute's line",
          "[expression][matrix][errors]") {
  CHECK(compile_error(diagram(R"(
    <parameters><parameter name="K" value="[1 2; 3 4]"/></parameters>
    <block type="Constant" name="u" value="1, 1"/>
    <block type="Gain" name="g" gain="2*K"/>
    <connect from="u" to="g"/>)")) ==
        "test.xml:6: error: block 'g' (Gain), parameter 'gain': 'K' is a 2x2 matrix: arithmetic "
        "is for numbers only, and '2*K' uses it in some; an attribute that takes a vector or "
        "matrix may name it alone");
  CHECK(compile_error(diagram(R"(
    <parameters><parameter name="K" value="[1 2; 3]"/></parameters>)")) ==
        "test.xml:4: error: parameter 'K': matrix rows have different lengths in '[1 2; 3]'");
  CHECK(compile_error(diagram(R"(
    <parameters><parameter name="K" value="[1 2]"/><parameter name="k" value="K + 1"/>
    </parameters>)")) ==
        "test.xml:4: error: parameter 'k': 'K' is a vector of 2: arithmetic is for numbers only, "
        "and 'K + 1' uses it in some; an attribute that takes a vector or matrix may name it "
        "alone");
}

TEST_CASE("a block's factory sees the numbers of its scope, a subsystem's inside one",
          "[expression][registry]") {
  using Numbers = std::vector<std::pair<std::string, double>>;
  std::vector<Numbers> seen;
  BlockRegistry registry = builtin_registry();
  registry.add({"Probe",
                "records the numbers in its scope",
                {},
                {},
                {{"y", "zero"}},
                [&seen](const ParameterValues& p) {
                  seen.push_back(p.numbers_in_scope());
                  return std::make_unique<blocks::Ground>(1);
                }});
  compile(load_diagram_text(diagram(R"(
    <parameters><parameter name="k" value="2"/><parameter name="A" value="[1 2; 3 4]"/>
    </parameters>
    <block type="Probe" name="top"/>
    <subsystem name="s">
      <parameters><parameter name="k" value="5"/><parameter name="tau" value="k/10"/></parameters>
      <block type="Probe" name="inner"/>
    </subsystem>)"),
                            "test.xml"),
          registry);
  REQUIRE(seen.size() == 2);
  CHECK(seen[0] == Numbers{{"k", 2}, {"pi", M_PI}});  // the matrix A is not a number
  CHECK(seen[1] == Numbers{{"k", 5}, {"pi", M_PI}, {"tau", 0.5}});
  // Built outside a diagram, a block's parameters have no scope.
  CHECK(ParameterValues().numbers_in_scope().empty());
}

TEST_CASE("a line end inside a matrix attribute ends a row as in MATLAB", "[expression][matrix]") {
  // The XML parser turns a line end in an attribute into a space; the loader keeps it, and
  // what a reference stands for (&#10; is a line end too, &amp; an ampersand).
  const DiagramDefinition d = load_diagram_text(R"(<diagram name="m" format="1">
  <parameters><parameter name="A" value="[0 1
      -2 -3]"/><parameter name="B" value="[1&#10;2]"/></parameters>
  <block type="Constant" name="c" value="[1	2
 3 4]" note="a &amp; b
c"/>
</diagram>)",
                                                "m.xml");
  REQUIRE(d.parameters.size() == 2);
  CHECK(d.parameters[0].expression == "[0 1\n      -2 -3]");
  CHECK(d.parameters[1].expression == "[1\n2]");
  REQUIRE(d.blocks.size() == 1);
  REQUIRE(d.blocks[0].parameters.size() == 2);
  CHECK(d.blocks[0].parameters[0].second == "[1\t2\n 3 4]");
  CHECK(d.blocks[0].parameters[1].second == "a & b\nc");
  // A "\r\n" reads as one line end.
  const DiagramDefinition crlf = load_diagram_text(
      "<diagram name=\"m\">\r\n<parameters><parameter name=\"A\" "
      "value=\"[1 2\r\n3 4]\"/></parameters></diagram>",
      "m.xml");
  REQUIRE(crlf.parameters.size() == 1);
  CHECK(crlf.parameters[0].expression == "[1 2\n3 4]");

  // And the matrix has two rows.
  const Table t = run_text(diagram(R"(<block type="StateSpace" name="p" A="[0 1
      -2 -3]" B="[0; 1]" C="[1 0]" D="0"/><block type="Step" name="u" time="0"/>
    <connect from="u" to="p"/><log signal="p" name="y"/>)",
                                   R"(<simulation stop="1" step="1e-3" solver="rk4"/>)"));
  // y = 1/2 - e^{-t} + e^{-2t}/2 for 1/((s+1)(s+2)).
  const double y = t.column("y").back();
  CHECK(std::abs(y - (0.5 - std::exp(-1.0) + 0.5 * std::exp(-2.0))) < 1e-9);
}
