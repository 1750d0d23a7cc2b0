// Error-controlled solvers: order, tolerance, stiffness, zero crossings, failures.
#include <catch2/catch.hpp>

#include <cmath>

#include "blockflow/solver.h"
#include "support.h"

using namespace blockflow;
using namespace blockflow::testing;

namespace {

// dx/dt = cos(t)·x: smooth and time-dependent, with no special structure at t = 0.
class Forced final : public OdeSystem {
 public:
  int size() const override { return 1; }
  void derivatives(double t, const double* x, double* dx, bool) override {
    dx[0] = std::cos(t) * x[0];
  }
  // x(0) = 1: x = exp(sin t)
  static double exact(double t) { return std::exp(std::sin(t)); }
};

// One step of size h from x(0) = 1 (the tolerance is loose: it is accepted); x becomes x(h).
std::unique_ptr<Solver> one_step(const std::string& solver, double h, double& x) {
  SolverSettings settings;
  settings.rtol = 0.5;
  settings.atol = {1.0};
  settings.initial_step = h;
  std::unique_ptr<Solver> s = make_solver(solver, 1, settings);
  Forced f;
  x = 1;
  REQUIRE(s->step(f, 0, h, std::span<double>(&x, 1)) == h);
  return s;
}

double one_step_error(const std::string& solver, double h) {
  double x = 0;
  one_step(solver, h, x);
  return std::abs(x - Forced::exact(h));
}

// The error of the dense output at the middle of one step of size h.
double dense_error(const std::string& solver, double h) {
  double x = 0, middle = 0;
  one_step(solver, h, x)->interpolate(0.5, std::span<double>(&middle, 1));
  return std::abs(middle - Forced::exact(h / 2));
}

double order_of(double (*error)(const std::string&, double), const std::string& solver) {
  return std::log2(error(solver, 0.04) / error(solver, 0.02)) - 1;  // local error ~ h^(p+1)
}

const char* kVanDerPol = R"(
  <parameters><parameter name="mu" value="1000"/></parameters>
  <block type="Integrator" name="x1" initial="2"/>
  <block type="Integrator" name="x2" initial="0"/>
  <block type="Product" name="x1sq" ops="**"/>
  <block type="Constant" name="one" value="1"/>
  <block type="Sum" name="damping" signs="+-"/>
  <block type="Product" name="dx2" ops="**"/>
  <block type="Gain" name="mu_damping" gain="mu"/>
  <block type="Sum" name="force" signs="+-"/>
  <connect from="x2" to="x1"/>
  <connect from="x1" to="x1sq.1"/><connect from="x1" to="x1sq.2"/>
  <connect from="one" to="damping.1"/><connect from="x1sq" to="damping.2"/>
  <connect from="damping" to="dx2.1"/><connect from="x2" to="dx2.2"/>
  <connect from="dx2" to="mu_damping"/><connect from="mu_damping" to="force.1"/>
  <connect from="x1" to="force.2"/><connect from="force" to="x2"/>
  <log signal="x1" name="x1" every="100"/>)";

Table run_with(const std::string& body, const std::string& simulation) {
  return run_text(diagram(body, simulation));
}

}  // namespace

TEST_CASE("measured orders: dopri5 5, bs23 3, rosenbrock23 2", "[solver][adaptive]") {
  const double dopri5 = order_of(one_step_error, "dopri5");
  const double bs23 = order_of(one_step_error, "bs23");
  const double rosenbrock = order_of(one_step_error, "rosenbrock23");
  INFO("orders from the local error: dopri5 " << dopri5 << ", bs23 " << bs23 << ", rosenbrock23 "
                                              << rosenbrock);
  CHECK(dopri5 == Approx(5).margin(0.3));
  CHECK(bs23 == Approx(3).margin(0.3));
  CHECK(rosenbrock == Approx(2).margin(0.3));
  // Dense output: order 4 for dopri5 (local error h^5), 3 for bs23.
  const double dopri5_dense = order_of(dense_error, "dopri5");
  const double bs23_dense = order_of(dense_error, "bs23");
  INFO("dense output orders: dopri5 " << dopri5_dense << ", bs23 " << bs23_dense);
  CHECK(dopri5_dense == Approx(4).margin(0.3));
  CHECK(bs23_dense == Approx(3).margin(0.3));
}

TEST_CASE("the global error falls with the tolerance", "[solver][adaptive]") {
  for (const char* solver : {"dopri5", "bs23", "rosenbrock23"}) {
    double previous = 1;
    for (const char* rtol : {"1e-4", "1e-6", "1e-8"}) {
      const Table t = run_with(R"(
        <block type="Integrator" name="x" initial="1"/>
        <block type="Gain" name="minus" gain="-1"/>
        <connect from="x" to="minus"/><connect from="minus" to="x"/>
        <log signal="x" name="x"/>)",
                               std::string("<simulation stop=\"2\" solver=\"") + solver +
                                   "\" rtol=\"" + rtol + "\" atol=\"1e-14\"/>");
      const double error = std::abs(t.column("x").back() - std::exp(-2.0));
      INFO(solver << " at rtol " << rtol << ": error " << error << ", " << t.summary.solver.accepted
                  << " steps");
      CHECK(error < previous / 5);
      // The explicit pairs meet the tolerance itself; rosenbrock23's second-order solution
      // lags its third-order estimate.
      CHECK(error < (std::string(solver) == "rosenbrock23" ? 100 : 10) * std::stod(rtol));
      previous = error;
    }
  }
}

TEST_CASE("a harmonic oscillator over 100 periods", "[solver][adaptive]") {
  const Table t =
      run_with(R"(
    <block type="Integrator" name="x" initial="1"/>
    <block type="Integrator" name="v" initial="0"/>
    <block type="Gain" name="spring" gain="-1"/>
    <connect from="v" to="x"/><connect from="x" to="spring"/><connect from="spring" to="v"/>
    <log signal="x" name="x"/><log signal="v" name="v"/>)",
               R"(<simulation stop="200*pi" solver="dopri5" rtol="1e-10" atol="1e-12"/>)");
  const std::vector<double> x = t.column("x"), v = t.column("v");
  const double error = std::abs(x.back() - 1);
  const double drift = std::abs(x.back() * x.back() + v.back() * v.back() - 1);
  WARN("dopri5 at rtol 1e-10: error after 100 periods "
       << error << ", energy drift " << drift << ", " << t.summary.solver.accepted << " steps");
  CHECK(error < 1e-7);
  CHECK(drift < 1e-7);
}

TEST_CASE("Van der Pol, mu = 1000: the stiff solver needs far fewer steps", "[solver][stiff]") {
  const std::string tolerances = R"( rtol="1e-4" atol="1e-6"/>)";
  const Table stiff =
      run_with(kVanDerPol, R"(<simulation stop="3000" solver="rosenbrock23")" + tolerances);
  // dopri5 is held at its stability limit (h ~ 1e-3) even where the solution is slow; a
  // tenth of the run shows it at a bearable cost.
  const Table explicit_300 =
      run_with(kVanDerPol, R"(<simulation stop="300" solver="dopri5")" + tolerances);
  const Table stiff_300 =
      run_with(kVanDerPol, R"(<simulation stop="300" solver="rosenbrock23")" + tolerances);
  WARN("Van der Pol mu = 1000: rosenbrock23 takes "
       << stiff.summary.solver.accepted << " steps over [0, 3000] ("
       << stiff.summary.solver.rejected << " rejected, " << stiff.summary.solver.evaluations
       << " evaluations); over [0, 300] rosenbrock23 " << stiff_300.summary.solver.accepted
       << ", dopri5 " << explicit_300.summary.solver.accepted << " steps");
  CHECK(stiff.summary.solver.accepted > 100);
  CHECK(stiff.summary.solver.accepted < 5000);
  CHECK(explicit_300.summary.solver.accepted >= 10 * stiff_300.summary.solver.accepted);
  // Both land on the same slow branch at t = 300.
  CHECK(std::abs(explicit_300.column("x1").back() - stiff_300.column("x1").back()) < 1e-2);
  CHECK(std::abs(stiff.column("x1").back()) < 2.1);  // still on the limit cycle
}

TEST_CASE("the LuGre servo: dopri5, rk4 and rosenbrock23 agree through velocity reversals",
          "[solver][lugre]") {
  auto servo = [](const char* solver, const char* rtol, const char* atol, const char* step) {
    CompileOptions o;
    o.solver = solver;
    o.rtol = rtol;
    o.atol = atol;
    o.step = step;
    return run(compile_file(source_path("diagrams/examples/servo_reversals.xml"), o));
  };
  const Table reference = servo("rk4", "1e-6", "1e-9", "1e-6");
  const Table dopri5 = servo("dopri5", "1e-10", "1e-12", "1e-3");
  const Table stiff = servo("rosenbrock23", "1e-6", "1e-9", "1e-3");
  auto worst = [&](const Table& t) {
    const std::vector<double> a = t.column("theta"), b = reference.column("theta");
    REQUIRE(a.size() == b.size());
    double w = 0;
    for (std::size_t i = 0; i < a.size(); ++i) w = std::max(w, std::abs(a[i] - b[i]));
    return w;
  };
  int reversals = 0;
  const std::vector<double> omega = reference.column("omega");
  for (std::size_t i = 1; i < omega.size(); ++i) reversals += (omega[i - 1] > 0) != (omega[i] > 0);
  WARN("LuGre servo, 2 s, " << reversals
                            << " velocity reversals: max |theta - rk4(1e-6)| = " << worst(dopri5)
                            << " for dopri5 (rtol 1e-10, " << dopri5.summary.solver.accepted
                            << " steps, " << dopri5.summary.zero_crossings << " zero crossings), "
                            << worst(stiff) << " for rosenbrock23 (rtol 1e-6, "
                            << stiff.summary.solver.accepted << " steps)");
  CHECK(reversals >= 15);
  CHECK(worst(dopri5) < 1e-7);
  CHECK(worst(stiff) < 1e-5);
}

TEST_CASE("zero crossings: a saturated sine switches at the analytic times", "[solver][zc]") {
  // 2 sin(2 pi t) meets the limits ±1 at t = 1/12, 5/12, 7/12, 11/12 (+ k).
  const std::string body = R"(
    <block type="Sine" name="wave" amplitude="2" frequency="1"/>
    <block type="Saturation" name="limited" lower="-1" upper="1"/>
    <block type="Integrator" name="area"/>
    <connect from="wave" to="limited"/><connect from="limited" to="area"/>
    <log signal="area" name="area"/>)";
  const Table t = run_with(body, R"(<simulation stop="2" solver="dopri5" rtol="1e-8"/>)");
  CHECK(t.summary.zero_crossings == 8);
  const std::vector<double> time = t.times();
  for (int k = 0; k < 2; ++k) {
    for (double s : {1.0 / 12, 5.0 / 12, 7.0 / 12, 11.0 / 12}) {
      const double exact = k + s;
      double nearest = 1;
      for (double step : time) nearest = std::min(nearest, std::abs(step - exact));
      INFO("switch at " << exact);
      CHECK(nearest < 1e-9);
    }
  }
  // The area under the limited wave over whole periods is zero; with the steps ended at the
  // switches the kinks cost no accuracy.
  CHECK(std::abs(t.column("area").back()) < 1e-8);

  const Table off =
      run_with(body, R"(<simulation stop="2" solver="dopri5" rtol="1e-8" zero_crossings="off"/>)");
  CHECK(off.summary.zero_crossings == 0);
}

TEST_CASE("zero crossings: Abs and Sign of a cosine switch at its zeros, under every solver",
          "[solver][zc][blocks]") {
  // cos 2 pi t is 0 at t = 1/4 and 3/4. Over [0, 1] the integral of |cos| is 2/pi; that of
  // sign(cos) is t, then 1/2 - t, then t - 1. Each block holds its mode over a step, so the
  // steps end at the zeros and the kinks cost no accuracy.
  const std::string solver = GENERATE(as<std::string>{}, "dopri5", "bs23", "rosenbrock23");
  const std::string type = GENERATE(as<std::string>{}, "Abs", "Sign");
  INFO(type << " under " << solver);
  const std::string body = R"(<block type="Sine" name="wave" frequency="1" phase="pi/2"/>
    <block type=")" + type +
                           R"(" name="b"/><block type="Integrator" name="area"/>
    <connect from="wave" to="b"/><connect from="b" to="area"/><log signal="area" name="area"/>)";
  const auto simulation = [&](const char* zero_crossings) {
    return "<simulation stop=\"1\" solver=\"" + solver + "\" rtol=\"1e-8\" atol=\"1e-10\" " +
           "zero_crossings=\"" + zero_crossings + "\"/>";
  };
  const auto sign_area = [](double t) { return t < 0.25 ? t : t < 0.75 ? 0.5 - t : t - 1; };
  // The largest |area - closed form| over the steps, for Sign.
  const auto sign_error = [&](const Table& t) {
    double worst = 0;
    for (std::size_t i = 0; i < t.rows.size(); ++i) {
      worst = std::max(worst, std::abs(t.column("area")[i] - sign_area(t.times()[i])));
    }
    return worst;
  };

  const Table t = run_with(body, simulation("on"));
  CHECK(t.summary.zero_crossings == 2);
  for (double zero : {0.25, 0.75}) {
    double nearest = 1;
    for (double step : t.times()) nearest = std::min(nearest, std::abs(step - zero));
    INFO("zero at " << zero);
    CHECK(nearest < 1e-9);
  }
  if (type == "Sign") {
    CHECK(sign_error(t) < 1e-12);
    // Without the crossings the same tolerances step over the switches: the check above
    // can fail.
    const Table off = run_with(body, simulation("off"));
    CHECK(off.summary.zero_crossings == 0);
    CHECK(sign_error(off) > 1e-10);
  } else {
    // rosenbrock23 is of order 2: its global error at this tolerance is some 1.3e-6.
    CHECK(t.column("area").back() ==
          Approx(2 / M_PI).margin(solver == "rosenbrock23" ? 1e-5 : 1e-8));
  }
}

TEST_CASE("dense output logs at 'every' without shortening the steps", "[solver][adaptive]") {
  const Table t = run_with(R"(
    <block type="Integrator" name="x" initial="1"/>
    <block type="Gain" name="minus" gain="-1"/>
    <connect from="x" to="minus"/><connect from="minus" to="x"/>
    <log signal="x" name="x" every="1e-3"/>)",
                           R"(<simulation stop="1" solver="dopri5" rtol="1e-8"/>)");
  const std::vector<double> time = t.times(), x = t.column("x");
  REQUIRE(time.size() == 1001);
  CHECK(t.summary.major_steps < 100);
  for (std::size_t i = 0; i < time.size(); ++i) {
    CHECK(time[i] == static_cast<double>(i) / 1000);
    CHECK(x[i] == Approx(std::exp(-time[i])).epsilon(1e-7));
  }
}

TEST_CASE("a solver that cannot go on names the state and the time", "[solver][errors]") {
  // x' = x^2 from x(0) = 1 blows up at t = 1.
  const CompiledModel m = compile_text(diagram(R"(
    <block type="Integrator" name="x" initial="1"/>
    <block type="Product" name="square" ops="**"/>
    <connect from="x" to="square.1"/><connect from="x" to="square.2"/>
    <connect from="square" to="x"/>)",
                                               R"(<simulation stop="2" solver="dopri5"/>)"));
  Simulation simulation(m);
  try {
    simulation.run(nullptr);
    FAIL("the run went past the blow-up");
  } catch (const SimulationError& e) {
    const std::string message = e.what();
    INFO(message);
    CHECK(std::abs(e.time() - 1) < 1e-3);
    const bool names_the_state =
        message.find("state 0 of block 'x' (Integrator)") != std::string::npos ||
        message.find("of block 'x' (Integrator) is") != std::string::npos;
    CHECK(names_the_state);
  }
}

TEST_CASE("solver settings are checked", "[solver][errors]") {
  const std::string body = R"(<block type="Integrator" name="x"/><block type="Constant" name="c"/>
    <connect from="c" to="x"/>)";
  CHECK(compile_error(diagram(body, R"(<simulation solver="dopri5" rtol="0"/>)")) ==
        "test.xml:2: error: rtol must be in (0, 1)");
  CHECK(compile_error(diagram(body, R"(<simulation solver="dopri5" atol="1, 2"/>)")) ==
        "test.xml:2: error: atol needs one value, or one per continuous state (1)");
  CHECK(compile_error(diagram(body, R"(<simulation zero_crossings="maybe"/>)")) ==
        "test.xml:2: error: zero_crossings is 'on' or 'off', not 'maybe'");
}
