// Problems of the standard test sets (tests/ivp/*.xml, each citing its source) against
// their reference values: the significant correct digits of the end values at each
// tolerance; the stiff ones under cvode and rosenbrock23 (E5 as a robustness test), the
// non-stiff Pleiades and Arenstorf orbit under dopri5 and cvode_adams.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "blockflow/text.h"
#include "support.h"

using namespace blockflow;
using namespace blockflow::testing;

namespace {

struct Problem {
  const char* file;
  std::vector<double> reference;  // at the diagram's stop time, from the Test Set
  double atol_per_rtol;           // atol = rtol * this: the size of the small components
  double floor;                   // digits of components below it count against it
};

const std::vector<Problem>& problems() {
  static const std::vector<Problem> all = {
      {"hires.xml",
       {0.7371312573325668e-3, 0.1442485726316185e-3, 0.5888729740967575e-4, 0.1175651343283149e-2,
        0.2386356198831331e-2, 0.6238968252742796e-2, 0.2849998395185769e-2, 0.2850001604814231e-2},
       1e-4,
       0},
      {"rober.xml",
       {0.2083340149701255e-07, 0.8333360770334713e-13, 0.9999999791665050},
       1e-8,
       1e-12},
      {"orego.xml", {0.1000814870318523e1, 0.1228178521549917e4, 0.1320554942846706e3}, 1, 0},
      {"vdpol.xml", {1.706167732170483, -0.8928097010247975e-3}, 1, 0},
      {"pollu.xml",
       {0.5646255480022769e-1, 0.1342484130422339, 0.4139734331099427e-8, 0.5523140207484359e-2,
        0.2018977262302196e-6, 0.1464541863493966e-6, 0.7784249118997964e-1, 0.3245075353396018,
        0.7494013383880406e-2, 0.1622293157301561e-7, 0.1135863833257075e-7, 0.2230505975721359e-2,
        0.2087162882798630e-3, 0.1396921016840158e-4, 0.8964884856898295e-2, 0.4352846369330103e-17,
        0.6899219696263405e-2, 0.1007803037365946e-3, 0.1772146513969984e-5,
        0.5682943292316392e-4},
       1e-4,
       0},
  };
  return all;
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
    "the Test Set's stiff problems: digits follow the tolerance under cvode and "
    "rosenbrock23",
    "[solver][cvode][ivp]") {
  for (const Problem& p : problems()) {
    for (const char* solver : {"cvode", "rosenbrock23"}) {
      for (double rtol : {1e-4, 1e-6, 1e-8}) {
        INFO(p.file << " " << solver << " rtol " << rtol);
        // Measured 1.9 to 7.1 digits; within 3.5 of the tolerance's on every one (POLLU's
        // 4.0 at 1e-6 under cvode: its 4e-18 species, held by atol).
        CHECK(digits(p, solver, rtol) > -std::log10(rtol) - 3.5);
      }
    }
  }
}

TEST_CASE("cvode at rtol 1e-10 gives at least 6 digits on every stiff problem of the set",
          "[solver][cvode][ivp]") {
  for (const Problem& p : problems()) {
    INFO(p.file);
    CHECK(digits(p, "cvode", 1e-10) >= 6);  // measured 7.1 (vdpol) to 9.1 (pollu)
  }
}

TEST_CASE("the Arenstorf orbit comes back to its start under dopri5 and cvode_adams",
          "[solver][cvode][ivp]") {
  // Periodic: the reference at T is the initial state (digits against 1 at least).
  const Problem orbit{"arenstorf.xml", {0.994, 0, 0, -2.00158510637908252240537862224}, 1e-2, 1};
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
  // error counted against 1e-22 at least; atol is rtol * 1e-20. At rtol 1e-4 the answer is
  // not expected to be right (measured -4.6 and -0.7 digits) but the run must end.
  const Problem e5{"e5.xml",
                   {0.1152903278711829e-290, 0.8867655517642120e-22, 0.8854814626268838e-22, 0},
                   1e-20,
                   1e-22};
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
  const Problem plei{
      "plei.xml",
      {0.3706139143970502,   0.3237284092057233e1,  -0.3222559032418324e1, 0.6597091455775310,
       0.3425581707156584,   0.1562172101400631e1,  -0.7003092922212495,   -0.3943437585517392e1,
       -0.3271380973972550e1, 0.5225081843456543e1,  -0.2590612434977470e1, 0.1198213693392275e1,
       -0.2429682344935824,  0.1091449240428980e1,  0.3417003806314313e1,  0.1354584501625501e1,
       -0.2590065597810775e1, 0.2025053734714242e1,  -0.1155815100160448e1, -0.8072988170223021,
       0.5952396354208710,   -0.3741244961234010e1, 0.3773459685750630,    0.9386858869551073,
       0.3667922227200571,   -0.3474046353808490,   0.2344915448180937e1,  -0.1947020434263292e1},
      1,
      1};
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
