// The paper's experiment end to end: the two diagrams against their hand-written twins, and
// the results the paper reports (docs/paper.md).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "paper_twins.h"
#include "support.h"

using namespace blockflow;
using namespace blockflow::testing;

namespace {

struct ErrorStats {
  double max_abs = 0;         // whole run
  double steady_max_abs = 0;  // t >= 10 s
};

ErrorStats stats(const Table& t) {
  ErrorStats s;
  const std::vector<double> time = t.times(), e = t.column("e");
  for (std::size_t i = 0; i < e.size(); ++i) {
    s.max_abs = std::max(s.max_abs, std::abs(e[i]));
    if (time[i] >= 10) s.steady_max_abs = std::max(s.steady_max_abs, std::abs(e[i]));
  }
  return s;
}

const Table& fixed_run() {
  static const Table t = run(compile_file(source_path("diagrams/pid_lugre.xml")));
  return t;
}

const Table& rbf_run() {
  static const Table t = run(compile_file(source_path("diagrams/rbf_pid_lugre.xml")));
  return t;
}

// Sample by sample, the largest |engine - twin| of one column.
double worst_difference(const Table& engine, const std::vector<twins::Sample>& twin,
                        const std::string& column, double twins::Sample::*field) {
  const std::vector<double> values = engine.column(column);
  REQUIRE(values.size() == twin.size());
  double worst = 0;
  for (std::size_t k = 0; k < twin.size(); ++k) {
    worst = std::max(worst, std::abs(values[k] - twin[k].*field));
  }
  return worst;
}

}  // namespace

TEST_CASE("the diagrams log the paper's signals at every control sample", "[paper]") {
  CHECK(fixed_run().header == std::vector<std::string>{"time", "yd", "y", "e", "u"});
  CHECK(rbf_run().header ==
        std::vector<std::string>{"time", "yd", "y", "e", "u", "kp", "ki", "kd", "jacobian", "ym"});
  REQUIRE(fixed_run().rows.size() == 20001);
  REQUIRE(rbf_run().rows.size() == 20001);
  CHECK(rbf_run().times()[1234] == 1.234);
}

TEST_CASE("the fixed PID agrees with its hand-written twin to 1e-9 rad", "[paper][twin]") {
  const std::vector<twins::Sample> twin = twins::fixed_pid({});
  const double y = worst_difference(fixed_run(), twin, "y", &twins::Sample::y);
  INFO("max |y_engine - y_twin| = " << y);
  CHECK(y < 1e-9);
  CHECK(worst_difference(fixed_run(), twin, "u", &twins::Sample::u) < 1e-6);
}

TEST_CASE("the RBF-PID agrees with its hand-written twin to 1e-6 rad", "[paper][twin]") {
  const std::vector<twins::Sample> twin = twins::rbf_pid({});
  const double y = worst_difference(rbf_run(), twin, "y", &twins::Sample::y);
  INFO("max |y_engine - y_twin| = " << y);
  CHECK(y < 1e-6);
  CHECK(worst_difference(rbf_run(), twin, "kp", &twins::Sample::kp) < 1e-6 * 100);
  CHECK(worst_difference(rbf_run(), twin, "jacobian", &twins::Sample::jacobian) < 1e-9);
}

TEST_CASE("the paper's result: 0.22 rad for the fixed PID, 20x better for the RBF-PID", "[paper]") {
  const ErrorStats fixed = stats(fixed_run()), rbf = stats(rbf_run());
  INFO("steady-state max |e|: fixed " << fixed.steady_max_abs << ", RBF " << rbf.steady_max_abs);
  CHECK(fixed.steady_max_abs >= 0.20);
  CHECK(fixed.steady_max_abs <= 0.24);
  CHECK(rbf.steady_max_abs * 20 <= fixed.steady_max_abs);
}

TEST_CASE("the fixed PID at the RBF-PID's final gains does as well", "[paper]") {
  const Table& rbf = rbf_run();
  CompileOptions at_final_gains;
  for (const char* gain : {"kp", "ki", "kd"}) {
    char text[32];
    std::snprintf(text, sizeof text, "%.17g", rbf.column(gain).back());
    at_final_gains.parameter_overrides.push_back({gain, text});
  }
  const Table fixed = run(compile_file(source_path("diagrams/pid_lugre.xml"), at_final_gains));
  const double a = stats(fixed).steady_max_abs, b = stats(rbf).steady_max_abs;
  INFO("steady-state max |e|: fixed at final gains " << a << ", RBF-PID " << b);
  CHECK(std::abs(a - b) <= 0.05 * b);
}
