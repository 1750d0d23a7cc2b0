// The servo plant's blocks: Inertia (eq. 1) and LuGreFriction (eqs. 2-4).
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "mechanical.h"
#include "support.h"

using namespace blockflow;
using namespace blockflow::testing;

namespace {

const blocks::LuGreParameters kPaper;  // the paper's values are the defaults

// The Stribeck curve: steady-state friction at constant velocity v.
double stribeck(double v) {
  const double p = (v / kPaper.vs) * (v / kPaper.vs);
  return (kPaper.Fc + (kPaper.Fs - kPaper.Fc) * std::exp(-p)) * (v > 0 ? 1 : -1) +
         kPaper.sigma2 * v;
}

// The LuGre block's friction after 20 s at the constant velocity v (as text: the
// parameter override is a string).
double settled_friction(const std::string& v) {
  CompileOptions options;
  options.parameter_overrides = {{"v", v}};
  const Table t = run_text(diagram(R"(
    <parameters><parameter name="v" value="0"/></parameters>
    <block type="Constant" name="velocity" value="v"/>
    <block type="LuGreFriction" name="friction"/>
    <connect from="velocity" to="friction"/>
    <log signal="friction" name="F"/>)",
                                   R"(<simulation stop="20" step="1e-3"/>)"),
                           options);
  return t.column("F").back();
}

}  // namespace

TEST_CASE("LuGre at constant velocity settles on the Stribeck curve", "[blocks][lugre]") {
  for (double v : {-1.0, -0.1, -0.01, -0.002, 0.002, 0.01, 0.1, 1.0}) {
    INFO("v = " << v);
    CHECK(settled_friction(std::to_string(v)) == Approx(stribeck(v)).epsilon(1e-9));
  }
}

TEST_CASE("LuGre gives the formula's bits at every velocity, past the Stribeck cut too",
          "[blocks][lugre]") {
  // The block takes exp(-(v/vs)²) as 0 beyond (v/vs)² = 746 without calling exp; its force
  // and dz/dt must still be eqs. (2)-(4) with libm's exp, bit for bit, on both sides of the
  // cut and in the Coulomb regime, where the Stribeck term is below an ulp of Fc.
  blocks::LuGreFriction friction(kPaper);
  BlockHarness h(friction, {1});
  long compared = 0;
  for (double s = 0; s < 800; s += 1.0 / 64) {
    for (double direction : {1.0, -1.0}) {
      const double v = direction * std::sqrt(s) * kPaper.vs;
      for (double z : {-1e-3, 2e-4}) {
        h.continuous_state[0] = z;
        h.set_input(0, {v});
        h.output();
        h.derivatives();
        const double ratio = v / kPaper.vs;
        const double g = kPaper.Fc + (kPaper.Fs - kPaper.Fc) * std::exp(-(ratio * ratio));
        const double zdot = v - kPaper.sigma0 * std::abs(v) * z / g;
        INFO("s = " << s << ", v = " << v << ", z = " << z);
        REQUIRE(h.derivative[0] == zdot);
        REQUIRE(h.value(0) == kPaper.sigma0 * z + kPaper.sigma1 * zdot + kPaper.sigma2 * v);
        ++compared;
      }
    }
  }
  CHECK(compared == 4 * 800 * 64);
}

TEST_CASE("LuGre pre-sliding: a small displacement meets a spring of stiffness sigma0",
          "[blocks][lugre]") {
  // x(t) = A sin(2 pi t), far below the break-away displacement Fs/sigma0 = 1.3e-3 rad:
  // the bristles follow, z ~ x, and F ~ sigma0 x + (sigma1 + sigma2) v.
  const double A = 1e-6;
  const Table t = run_text(diagram(R"(
    <parameters><parameter name="A" value="1e-6"/></parameters>
    <block type="Sine" name="velocity" amplitude="2*pi*A" frequency="1" phase="pi/2"/>
    <block type="Integrator" name="x" initial="0"/>
    <block type="LuGreFriction" name="friction"/>
    <connect from="velocity" to="x"/>
    <connect from="velocity" to="friction"/>
    <log signal="friction" name="F"/><log signal="x" name="x"/>
    <log signal="velocity" name="v"/>)",
                                   R"(<simulation stop="2" step="1e-4"/>)"));
  const std::vector<double> F = t.column("F"), x = t.column("x"), v = t.column("v");
  double worst = 0;
  for (std::size_t i = 0; i < F.size(); ++i) {
    const double spring = kPaper.sigma0 * x[i] + (kPaper.sigma1 + kPaper.sigma2) * v[i];
    worst = std::max(worst, std::abs(F[i] - spring));
  }
  INFO("max deviation from the spring " << worst << " N·m, peak spring force "
                                        << kPaper.sigma0 * A);
  CHECK(worst < 1e-2 * kPaper.sigma0 * A);
}

TEST_CASE("LuGre declares feedthrough from velocity and one state", "[blocks][lugre]") {
  blocks::LuGreFriction friction(kPaper);
  REQUIRE(friction.inputs().size() == 1);
  CHECK(friction.inputs()[0].feedthrough == Feedthrough::kDirect);
  BlockHarness h(friction, {1});
  REQUIRE(h.continuous_state.size() == 1);
  h.continuous_state[0] = 1e-4;
  h.set_input(0, {0.05});
  h.output();
  h.derivatives();
  const double zdot = h.derivative[0];
  CHECK(zdot == Approx(0.05 - kPaper.sigma0 * 0.05 * 1e-4 /
                                  (kPaper.Fc + (kPaper.Fs - kPaper.Fc) * std::exp(-25.0))));
  CHECK(h.value(0) == Approx(kPaper.sigma0 * 1e-4 + kPaper.sigma1 * zdot + kPaper.sigma2 * 0.05));
}

TEST_CASE("Inertia integrates a constant torque exactly", "[blocks][inertia]") {
  // theta = theta0 + omega0 t + tau t^2 / (2 J): rk4 is exact on a quadratic.
  const Table t = run_text(diagram(R"(
    <block type="Constant" name="tau" value="0.3"/>
    <block type="Inertia" name="load" J="0.01" theta0="0.5" omega0="-2"/>
    <connect from="tau" to="load"/>
    <log signal="load.theta" name="theta"/><log signal="load.omega" name="omega"/>)",
                                   R"(<simulation stop="2" step="0.1"/>)"));
  const std::vector<double> time = t.times(), theta = t.column("theta"), omega = t.column("omega");
  for (std::size_t i = 0; i < time.size(); ++i) {
    const double s = time[i];
    CHECK(theta[i] == Approx(0.5 - 2 * s + 0.3 * s * s / (2 * 0.01)).epsilon(1e-13));
    CHECK(omega[i] == Approx(-2 + 0.3 * s / 0.01).epsilon(1e-13));
  }
}

TEST_CASE("plant parameter errors name the block and its line", "[blocks][errors]") {
  CHECK(compile_error(diagram(R"(<block type="Inertia" name="load" J="0"/>)")) ==
        "test.xml:3: error: block 'load' (Inertia): J must be positive");
  CHECK(compile_error(diagram(R"(<block type="Inertia" name="load"/>)")) ==
        "test.xml:3: error: block 'load' (Inertia) needs the parameter 'J' (moment of inertia "
        "[kg·m²], > 0)");
  CHECK(compile_error(diagram(R"(<block type="LuGreFriction" name="f" Fs="0.1"/>)")) ==
        "test.xml:3: error: block 'f' (LuGreFriction): need 0 < Fc <= Fs");
  CHECK(compile_error(diagram(R"(<block type="LuGreFriction" name="f" vs="0"/>)")) ==
        "test.xml:3: error: block 'f' (LuGreFriction): vs must be positive");
}
