// Problems of the standard test sets (tests/ivp/*.xml, each citing its source) against
// their reference values: the significant correct digits of the end values at each
// tolerance; the stiff ones under cvode and rosenbrock23 (E5 as a robustness test), the
// non-stiff Pleiades and Arenstorf orbit under dopri5 and cvode_adams.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "blockflow/text.h"
#include "support.h"

using namespace blockflow;
using namespace blockflow::testing;

namespace {

struct Problem {
  std::string file;
  std::string kind;               // stiff, robustness, dae or nonstiff
  double atol_per_rtol = 1;       // atol = rtol * this: the size of the small components
  double floor = 0;               // digits of components below it count against it
  std::vector<double> reference;  // at the diagram's stop time
};

// tests/ivp/problems.csv, which scripts/bench reads too.
const std::vector<Problem>& all_problems() {
  static const std::vector<Problem> all = [] {
    std::vector<Problem> problems;
    std::ifstream in(source_path("tests/ivp/problems.csv"));
    std::string line;
    bool header = true;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      if (std::exchange(header, false)) continue;
      std::istringstream fields(line);
      Problem p;
      std::string atol, floor, reference;
      std::getline(fields, p.file, ',');
      std::getline(fields, p.kind, ',');
      std::getline(fields, atol, ',');
      std::getline(fields, floor, ',');
      std::getline(fields, reference);
      p.atol_per_rtol = std::strtod(atol.c_str(), nullptr);
      p.floor = std::strtod(floor.c_str(), nullptr);
      std::istringstream values(reference);
      for (std::string v; values >> v;) p.reference.push_back(std::strtod(v.c_str(), nullptr));
      problems.push_back(p);
    }
    return problems;
  }();
  return all;
}

const Problem& problem(const std::string& file) {
  for (const Problem& p : all_problems()) {
    if (p.file == file) return p;
  }
  throw std::invalid_argument(file + " is not in tests/ivp/problems.csv");
}

std::vector<Problem> problems_of_kind(const std::string& kind) {
  std::vector<Problem> chosen;
  for (const Problem& p : all_problems()) {
    if (p.kind == kind) chosen.push_back(p);
  }
  return chosen;
}

// -log10 of the largest relative error of the end values (relative to `floor` at least).
double digits(const Problem& p, const std::string& solver, double rtol) {
  CompileOptions options;
  options.solver = solver;
  options.rtol = number_text(rtol);
  options.atol = number_text(rtol * p.atol_per_rtol);
  const Table t = run(compile_file(source_path(std::string("tests/ivp/") + p.file), options));
  double worst = 0;
  for (std::size_t i = 0; i < p.reference.size(); ++i) {
    const double y = t.column("y[" + std::to_string(i) + "]").back();
    const double r = p.reference[i];
    worst = std::max(worst, std::abs(y - r) / std::max(std::abs(r), p.floor));
  }
  return -std::log10(worst);
}

}  // namespace

TEST_CASE(
    "the Test Set's stiff problems: digits follow the tolerance under cvode, ida and "
    "rosenbrock23",
    "[solver][cvode][ivp]") {
  const std::vector<Problem> stiff = problems_of_kind("stiff");
  REQUIRE(stiff.size() == 5);
  for (const Problem& p : stiff) {
    for (const char* solver : {"cvode", "ida", "rosenbrock23"}) {
      for (double rtol : {1e-4, 1e-6, 1e-8}) {
        INFO(p.file << " " << solver << " rtol " << rtol);
        // Measured 1.9 to 7.7 digits; within 3.5 of the tolerance's on every one (POLLU's
        // 4.0 at 1e-6 under cvode: its 4e-18 species, held by atol).
        CHECK(digits(p, solver, rtol) > -std::log10(rtol) - 3.5);
      }
    }
  }
}

TEST_CASE("cvode at rtol 1e-10 gives at least 6 digits on every stiff problem of the set",
          "[solver][cvode][ivp]") {
  for (const Problem& p : problems_of_kind("stiff")) {
    INFO(p.file);
    CHECK(digits(p, "cvode", 1e-10) >= 6);  // measured 7.1 (vdpol) to 9.1 (pollu)
  }
}

TEST_CASE("the Arenstorf orbit comes back to its start under dopri5 and cvode_adams",
          "[solver][cvode][ivp]") {
  // Periodic: the reference at T is the initial state (digits against 1 at least).
  const Problem& orbit = problem("arenstorf.xml");
  for (const char* solver : {"dopri5", "cvode_adams"}) {
    INFO(solver);
    const double loose = digits(orbit, solver, 1e-6), tight = digits(orbit, solver, 1e-10);
    // Measured: dopri5 2.3 and 6.7, cvode_adams 1.4 and 5.4 digits.
    CHECK(loose > 1);
    CHECK(tight > 5);
    CHECK(tight - loose > 2);  // the error falls more than a hundredfold
  }
}

TEST_CASE("E5 runs its 13 decades under cvode and rosenbrock23, to a few digits",
          "[solver][cvode][ivp]") {
  // A robustness test: the concentrations end near 1e-22 (x4 at 0, x1 at 1e-290), each
  // error counted against 1e-22 at least; atol is rtol * 1e-20 (tests/ivp/problems.csv). At rtol
  // 1e-4 the answer is not expected to be right (measured -4.6 and -0.7 digits) but the run must
  // end.
  const Problem& e5 = problem("e5.xml");
  for (const char* solver : {"cvode", "rosenbrock23"}) {
    INFO(solver);
    CHECK_NOTHROW(digits(e5, solver, 1e-4));
    for (double rtol : {1e-6, 1e-8, 1e-10}) {
      INFO("rtol " << rtol);
      CHECK(digits(e5, solver, rtol) > 1);  // measured 1.25 to 3.75
    }
  }
}

TEST_CASE("the Pleiades under dopri5 and cvode_adams: digits follow the tolerance",
          "[solver][cvode][ivp]") {
  const Problem& plei = problem("plei.xml");
  for (const char* solver : {"dopri5", "cvode_adams"}) {
    double previous = -HUGE_VAL;
    for (double rtol : {1e-4, 1e-6, 1e-8, 1e-10}) {
      INFO(solver << " rtol " << rtol);
      const double measured = digits(plei, solver, rtol);
      // Measured: dopri5 0.8, 2.8, 5.5, 8.3; cvode_adams 0.3, 2.1, 3.9, 5.8.
      CHECK(measured > -std::log10(rtol) - 4.5);
      CHECK(measured > previous + 1);
      previous = measured;
    }
    CHECK(previous >= 5);
  }
}

TEST_CASE("every diagram of tests/ivp is in problems.csv, with its reference", "[ivp]") {
  for (const auto& entry : std::filesystem::directory_iterator(source_path("tests/ivp"))) {
    if (entry.path().extension() != ".xml") continue;
    INFO(entry.path().filename().string());
    const Problem& p = problem(entry.path().filename().string());
    const CompiledModel model = compile_file(entry.path().string());
    const auto logged = std::count_if(model.logs.begin(), model.logs.end(), [](const LogColumn& c) {
      return c.name.rfind("y[", 0) == 0;
    });
    CHECK(p.reference.size() == static_cast<std::size_t>(logged));
  }
}

TEST_CASE(
    "ROBER as a DAE: ida integrates its algebraic variable, cvode solves it, both to "
    "the ODE's digits",
    "[solver][ida][ivp]") {
  const Problem& p = problem("rober_dae.xml");
  for (const char* solver : {"ida", "cvode"}) {
    for (double rtol : {1e-4, 1e-6, 1e-8, 1e-10}) {
      INFO(solver << " rtol " << rtol);
      // Measured: ida 4.7, 5.4, 7.1, 8.5; cvode 3.0, 5.2, 6.9, 8.5.
      CHECK(digits(p, solver, rtol) > -std::log10(rtol) - 3.5);
    }
  }
}
