// Fixed-step solvers: convergence order and agreement with analytic solutions.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <memory>

#include "blockflow/diagram.h"
#include "library.h"
#include "support.h"

using namespace blockflow;
using namespace blockflow::testing;

namespace {

// x' = -x, x(0) = 1, to t = 1 with `solver` at step h: the error at t = 1.
double decay_error(const std::string& solver, double h) {
  CompileOptions options;
  options.solver = solver;
  options.step = std::to_string(h);
  const Table t = run_text(diagram(R"(
    <block type="Integrator" name="x" initial="1"/>
    <block type="Gain" name="minus" gain="-1"/>
    <connect from="x" to="minus"/>
    <connect from="minus" to="x"/>
    <log signal="x" name="x"/>)",
                                   R"(<simulation stop="1"/>)"),
                           options);
  REQUIRE(t.times().back() == 1.0);
  return std::abs(t.column("x").back() - std::exp(-1.0));
}

// First-order lags x_i' = 100 (x_{i-1} - x_i) driven by a unit step, each a Sum, a Gain and
// an Integrator, logged at the last one.
struct LagChain {
  int lags;
  bool reversed = false;  // written last lag first
  bool closed = false;    // the first lag driven by 1 - x_last: a loop around the chain
  // The Integrators written first, in the order x_0, x_last, x_1, x_last-1, ...: their
  // states' order is not the order their derivatives are called in.
  bool states_interleaved = false;
};
std::string diagram_of(const LagChain& chain) {
  const int n = chain.lags;
  std::string blocks = R"(<block type="Constant" name="u" value="1"/>)";
  const auto integrator = [](int i) {
    return "<block type=\"Integrator\" name=\"x" + std::to_string(i) + "\"/>";
  };
  if (chain.states_interleaved) {
    for (int i = 0; i < n; ++i) blocks += integrator(i % 2 == 0 ? i / 2 : n - 1 - i / 2);
  }
  const std::string last = "x" + std::to_string(n - 1);
  if (chain.closed) {
    blocks += R"(<block type="Sum" name="loop" signs="+-"/><connect from="u" to="loop.1"/>)"
              "<connect from=\"" +
              last + "\" to=\"loop.2\"/>";
  }
  for (int j = 0; j < n; ++j) {
    const int i = chain.reversed ? n - 1 - j : j;
    const std::string k = std::to_string(i);
    std::string previous = chain.closed ? "loop" : "u";
    if (i > 0) previous = std::string("x").append(std::to_string(i - 1));
    blocks += "<block type=\"Sum\" name=\"e" + k +
              "\" signs=\"+-\"/><block type=\"Gain\" name=\"g" + k + "\" gain=\"100\"/>";
    if (!chain.states_interleaved) blocks += integrator(i);
    blocks += "<connect from=\"" + previous + "\" to=\"e" + k + ".1\"/><connect from=\"x" + k +
              "\" to=\"e" + k + ".2\"/><connect from=\"e" + k + "\" to=\"g" + k +
              "\"/><connect from=\"g" + k + "\" to=\"x" + k + "\"/>";
  }
  return blocks + "<log signal=\"" + last + "\" name=\"y\"/>";
}

// x_i' = -(i + 1) x_i, in two parts of two states when `parts`, with a buffer for the
// solver's stages.
class Decays final : public OdeSystem, private OdeSystemParts {
 public:
  explicit Decays(bool parts) {
    if (parts) set_parts(this);
  }
  int size() const override { return 4; }
  void derivatives(double, const double* x, double* dx, bool) override {
    for (int i = 0; i < 4; ++i) dx[i] = -(i + 1) * x[i];
  }
  double* stage_state() override { return stage.data(); }
  std::array<double, 4> stage{};

 private:
  int count() const override { return 2; }
  std::span<const StateRange> states(int p) const override { return ranges[p]; }
  void derivatives(int p, int, double, const double* x, double* dx, bool) override {
    for (int i = ranges[p][0].begin; i < ranges[p][0].end; ++i) dx[i] = -(i + 1) * x[i];
  }
  std::array<std::array<StateRange, 1>, 2> ranges{{{{0, 2}}, {{2, 4}}}};
};

// y = u until t passes 0.15; then its output call throws at the next solver stage (not at
// a major step): the run fails inside the step after a major step.
class ThrowsInStep final : public Block {
 public:
  ThrowsInStep() {
    declare_input("u", 1);
    declare_output("y", 1);
  }
  void output(Context& context) const override {
    if (context.time() > 0.15 && !context.major_step()) throw std::runtime_error("gave up");
    context.output(0)[0] = context.input(0)[0];
  }
};

}  // namespace

TEST_CASE("a fixed-step solver leaves the state it reached where it built its stages", "[solver]") {
  // The engine's next outputs read the state there without copying it.
  const std::string name = GENERATE("euler", "heun", "rk4");
  const bool parts = GENERATE(false, true);
  INFO(name << (parts ? " in parts" : ""));
  Decays f(parts);
  std::array<double, 4> x{1, 1, 1, 1};
  std::unique_ptr<Solver> solver = make_solver(name, 4);
  REQUIRE(solver->leaves_state_in_stage());
  for (int step = 0; step < 3; ++step) {
    solver->step(f, 0.1 * step, 0.1, x);
    CHECK(f.stage == x);
  }
  CHECK(x[3] < x[0]);
  CHECK(x[0] == Approx(std::exp(-0.3)).epsilon(0.02));  // euler: 0.9³
}

TEST_CASE("rk4 is fourth order, heun second, euler first", "[solver]") {
  const double rk4 = decay_error("rk4", 0.1) / decay_error("rk4", 0.05);
  const double heun = decay_error("heun", 0.1) / decay_error("heun", 0.05);
  const double euler = decay_error("euler", 0.01) / decay_error("euler", 0.005);
  INFO("error ratios when the step halves: rk4 " << rk4 << ", heun " << heun << ", euler "
                                                 << euler);
  CHECK(rk4 == Approx(16).epsilon(0.05));
  CHECK(heun == Approx(4).epsilon(0.05));
  CHECK(euler == Approx(2).epsilon(0.05));
}

TEST_CASE("a solver stage's derivatives see that stage's outputs however far down the order",
          "[solver][order]") {
  // 50 lags x_i' = 100 (x_{i-1} - x_i) after a step, each a Sum, a Gain and an Integrator,
  // written last lag first: an Integrator's derivative is due a hundred output calls after
  // some of the stage's outputs (more than the engine batches), and before others.
  constexpr int kLags = 50;
  const std::string blocks = diagram_of({.lags = kLags, .reversed = true});
  CompileOptions options;
  options.solver = "rk4";
  const double h = 0.001;
  options.step = std::to_string(h);
  const Table t = run_text(diagram(blocks, R"(<simulation stop="0.5"/>)"), options);

  // The same mathematics by hand.
  std::vector<double> x(kLags, 0.0), k1(kLags), k2(kLags), k3(kLags), k4(kLags), stage(kLags);
  const auto f = [](const std::vector<double>& at, std::vector<double>& dx) {
    for (int i = 0; i < kLags; ++i) dx[i] = 100 * ((i == 0 ? 1.0 : at[i - 1]) - at[i]);
  };
  const std::vector<double> y = t.column("y");
  double worst = 0;
  for (std::size_t n = 1; n < y.size(); ++n) {
    f(x, k1);
    for (int i = 0; i < kLags; ++i) stage[i] = x[i] + h / 2 * k1[i];
    f(stage, k2);
    for (int i = 0; i < kLags; ++i) stage[i] = x[i] + h / 2 * k2[i];
    f(stage, k3);
    for (int i = 0; i < kLags; ++i) stage[i] = x[i] + h * k3[i];
    f(stage, k4);
    for (int i = 0; i < kLags; ++i) x[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    worst = std::max(worst, std::abs(y[n] - x[kLags - 1]));
  }
  REQUIRE(y.size() == 501);
  INFO("y(0.5) = " << y.back() << ", max |engine - by hand| = " << worst);
  CHECK(y.back() > 0.1);  // the step has come through the chain
  CHECK(worst < 1e-12);
}

TEST_CASE(
    "rk4 and heun integrating a model part after part give the numbers of the whole bit for bit",
    "[solver][parts]") {
  // Parts of a few calls each, so that small models are cut too: every run's CSV must be
  // the whole model's, character for character.
  CompileOptions fixed;
  fixed.solver = GENERATE(as<std::string>{}, "rk4", "heun");
  fixed.stop = "2";
  INFO(*fixed.solver);
  // A run that fails must fail alike: the same rows, the same message.
  const auto check_parts = [](const CompiledModel& model, bool fails = false) {
    const Outcome whole = run_outcome(model, SimulationOptions{0});
    REQUIRE(whole.parts == 1);
    CHECK(whole.error.empty() != fails);
    INFO(whole.error);
    int most = 1;
    for (int calls : {1, 2, 3, 5, 8, 40}) {
      const Outcome parted = run_outcome(model, SimulationOptions{calls});
      INFO(calls << " calls per part: " << parted.parts << " parts");
      CHECK(parted.csv == whole.csv);
      CHECK(parted.error == whole.error);
      most = std::max(most, parted.parts);
    }
    return most;
  };
  SECTION("the shipped diagrams that split") {
    // Only these two are cut at any number of calls per part; the others (the paper's two,
    // mass_spring_damper, multirate) run whole whatever the option, so running them "in
    // parts" compared a run with itself.
    for (const char* file :
         {"diagrams/examples/first_order.xml", "diagrams/examples/servo_reversals.xml"}) {
      INFO(file);
      CHECK(check_parts(compile_file(source_path(file), fixed)) > 1);
    }
  }
  SECTION("chains of lags") {
    fixed.step = "0.001";
    fixed.stop = "0.3";
    // In order, a part may end after each batch of derivative calls (core/src/plan).
    CHECK(check_parts(compile_text(diagram(diagram_of({.lags = 200})), fixed)) > 5);
    CHECK(check_parts(compile_text(diagram(diagram_of({.lags = 200, .states_interleaved = true})),
                                   fixed)) > 5);
    // Each lag reads the state of the lag after it in the order: no cut is possible.
    CHECK(check_parts(compile_text(diagram(diagram_of({.lags = 60, .reversed = true})), fixed)) ==
          1);
    // Nor with a loop around everything: the first lag reads the last one's state.
    CHECK(check_parts(compile_text(diagram(diagram_of({.lags = 60, .closed = true})), fixed)) == 1);
  }
  SECTION("discrete blocks among the parts") {
    // W3's chain of (Gain, Sum, UnitDelay, Integrator) units: the delays' outputs and
    // updates at the hits between parted steps.
    fixed.step = "0.001";
    fixed.stop = "0.3";
    std::string blocks = R"(<block type="Sine" name="u" frequency="2"/>)";
    std::string previous = "u";
    for (int i = 0; i < 60; ++i) {
      const std::string k = std::to_string(i);
      blocks += "<block type=\"Gain\" name=\"g" + k +
                "\" gain=\"0.9\"/><block type=\"Sum\" name=\"s" + k +
                "\" signs=\"+-\"/><block type=\"UnitDelay\" name=\"d" + k +
                "\" sample_time=\"0.002\"/><block type=\"Integrator\" name=\"x" + k + "\"/>";
      blocks += "<connect from=\"" + previous + "\" to=\"g" + k + "\"/><connect from=\"g" + k +
                "\" to=\"s" + k + ".1\"/><connect from=\"d" + k + "\" to=\"s" + k +
                ".2\"/><connect from=\"s" + k + "\" to=\"d" + k + "\"/><connect from=\"s" + k +
                "\" to=\"x" + k + "\"/>";
      previous = "x" + k;
    }
    // Logged and measured at every step and at the hits, from the parts and from before
    // them (a state, a sampled signal and what a discrete block reads from it).
    for (const char* logged : {"s0", "d0", "s30", "d59", "x59"}) {
      blocks += "<log signal=\"";
      blocks += logged;
      blocks += "\"/>";
    }
    blocks += R"(<block type="ZeroOrderHold" name="sampled" sample_time="0.004"/>
      <block type="Gain" name="scaled" gain="3"/><block type="UnitDelay" name="held" sample_time="0.004"/>
      <connect from="s40" to="scaled"/><connect from="scaled" to="sampled"/><connect from="sampled" to="held"/>
      <log signal="held" name="held" every="0.004"/><log signal="s40" name="s40" every="0.002"/>
      <metric name="rms" signal="g20" reduce="rms"/><metric name="peak" signal="d50" reduce="max_abs"/>)";
    const CompiledModel model = compile_text(diagram(blocks), fixed);
    CHECK(check_parts(model) > 5);
    const auto metrics = [&](int calls) {
      std::vector<double> values;
      for (const MetricValue& m : run(model, SimulationOptions{calls}).summary.metrics) {
        values.push_back(m.value);
      }
      return values;
    };
    CHECK(metrics(1) == metrics(0));
    CHECK(metrics(8) == metrics(0));
    // A stop requested between parted steps: the same rows, the same message.
    CompileOptions longer = fixed;
    longer.stop = "5";
    const CompiledModel stopped = compile_text(diagram(blocks), longer);
    const Outcome whole = run_outcome(stopped, SimulationOptions{0}, true);
    CHECK(whole.error.find("stopped on request at t = 4.09") != std::string::npos);
    for (int calls : {1, 8}) {
      const Outcome parted = run_outcome(stopped, SimulationOptions{calls}, true);
      CHECK(parted.parts > 1);
      CHECK(parted.csv == whole.csv);
      CHECK(parted.error == whole.error);
    }
  }
  SECTION("a fault as the whole model reports it") {
    // The chain of lags, into a loop that grows as exp(800 t) and overflows near t = 0.89
    // s, and a delay of it that a stage reads: the first output that is not finite, and the
    // rows before it, must be the whole model's.
    fixed.step = "0.001";
    fixed.stop = "1.2";
    std::string blocks = diagram_of({.lags = 200});
    blocks += R"(<block type="Sum" name="boom" signs="+++"/><block type="Gain" name="k" gain="800"/>
      <block type="Integrator" name="z"/><block type="UnitDelay" name="dz" sample_time="0.002"/>
      <block type="Gain" name="kd" gain="1e-3"/>
      <connect from="x5" to="boom.1"/><connect from="k" to="boom.2"/><connect from="kd" to="boom.3"/>
      <connect from="boom" to="z"/><connect from="z" to="k"/><connect from="k" to="dz"/>
      <connect from="dz" to="kd"/><log signal="z" name="z" every="0.01"/>)";
    CHECK(check_parts(compile_text(diagram(blocks), fixed), true) > 5);
    // The same chain into a gain of 1e308 on a (continuous) copy of a delay of a ramp: it
    // overflows at a hit while every state is still finite.
    blocks = diagram_of({.lags = 200});
    blocks += R"(<block type="Gain" name="ten" gain="10"/><block type="Sum" name="ramp" signs="++"/>
      <block type="Integrator" name="z"/><block type="UnitDelay" name="dz" sample_time="0.002"/>
      <block type="Gain" name="zero" gain="0"/><block type="Sum" name="copy" signs="++"/>
      <block type="Gain" name="huge" gain="1e308"/><block type="Gain" name="tiny" gain="1e-320"/>
      <connect from="x5" to="ten"/><connect from="ten" to="ramp.1"/><connect from="tiny" to="ramp.2"/>
      <connect from="ramp" to="z"/><connect from="z" to="dz"/><connect from="x5" to="zero"/>
      <connect from="dz" to="copy.1"/><connect from="zero" to="copy.2"/><connect from="copy" to="huge"/>
      <connect from="huge" to="tiny"/><log signal="z" name="z" every="0.01"/>)";
    CHECK(check_parts(compile_text(diagram(blocks), fixed), true) > 5);
  }
  SECTION("a block whose code throws in the step after a major step") {
    // The row of that major step is written, as it is whole.
    fixed.step = "0.001";
    fixed.stop = "0.3";
    BlockRegistry registry = builtin_registry();
    add_test_block<ThrowsInStep>(registry, "ThrowsInStep");
    std::string blocks = diagram_of({.lags = 200});
    blocks += R"(<block type="ThrowsInStep" name="late"/><block type="Integrator" name="z"/>
      <connect from="x100" to="late"/><connect from="late" to="z"/><log signal="z" name="z"/>)";
    const CompiledModel model =
        compile(load_diagram_text(diagram(blocks), "test.xml"), registry, fixed);
    CHECK(check_parts(model, true) > 5);
    const Outcome whole = run_outcome(model, SimulationOptions{0});
    // At the step's first stage past 0.15: rk4's midpoint, heun's end.
    const std::string at = *fixed.solver == "rk4" ? "0.15049999999999999" : "0.151";
    CHECK_THAT(
        whole.error,
        Catch::EndsWith("block 'late' (ThrowsInStep, built-in) threw at t = " + at + ": gave up"));
    CHECK(whole.csv.find("\n0.15,") != std::string::npos);
  }
  SECTION("blocks whose outputs read their own states") {
    // A chain of LuGre friction models, each driven by the last one's force: a part must
    // not end between a block's output and its derivatives.
    fixed.step = "0.001";
    fixed.stop = "0.3";
    std::string blocks = R"(<block type="Sine" name="u" amplitude="0.05" frequency="2"/>)";
    std::string previous = "u";
    for (int i = 0; i < 100; ++i) {
      const std::string k = std::to_string(i);
      blocks += "<block type=\"LuGreFriction\" name=\"f" + k + "\"/><block type=\"Gain\" name=\"k" +
                k + "\" gain=\"0.1\"/><connect from=\"" + previous + "\" to=\"f" + k +
                "\"/><connect from=\"f" + k + "\" to=\"k" + k + "\"/>";
      previous = "k" + k;
    }
    blocks += "<log signal=\"" + previous + "\" name=\"y\"/>";
    CHECK(check_parts(compile_text(diagram(blocks), fixed)) > 5);
  }
}

TEST_CASE("mass-spring-damper matches its analytic solution to 1e-8 with rk4 at 1 ms",
          "[solver][examples]") {
  const Table t = run(compile_file(source_path("diagrams/examples/mass_spring_damper.xml")));
  const double m = 1, c = 0.4, k = 4, x0 = 1;
  const double wn = std::sqrt(k / m), zeta = c / (2 * std::sqrt(k * m));
  const double wd = wn * std::sqrt(1 - zeta * zeta), sigma = zeta * wn;
  const std::vector<double> time = t.times(), x = t.column("x"), v = t.column("v");
  REQUIRE(time.size() == 10001);
  double worst = 0;
  for (std::size_t i = 0; i < time.size(); ++i) {
    const double s = time[i];
    const double exact =
        std::exp(-sigma * s) * x0 * (std::cos(wd * s) + sigma / wd * std::sin(wd * s));
    worst = std::max(worst, std::abs(x[i] - exact));
  }
  INFO("max |x - exact| = " << worst);
  CHECK(worst < 1e-8);
}

TEST_CASE("solver steps land on sample hits that fall between grid points", "[solver][rates]") {
  // Grid 0.1 s; a hold at 0.25 s forces major steps at 0.25, 0.75, ...
  const Table t = run_text(diagram(R"(
    <block type="Clock" name="clock"/>
    <block type="ZeroOrderHold" name="hold" sample_time="0.25"/>
    <block type="Integrator" name="ramp"/>
    <block type="Constant" name="one"/>
    <connect from="clock" to="hold"/>
    <connect from="one" to="ramp"/>
    <log signal="ramp" name="ramp"/>)",
                                   R"(<simulation stop="1" step="0.1"/>)"));
  const std::vector<double> time = t.times(), ramp = t.column("ramp");
  REQUIRE(time.size() == 13);  // 11 grid points and 0.25, 0.75
  CHECK(time[3] == 0.25);
  for (std::size_t i = 0; i < time.size(); ++i) CHECK(ramp[i] == Approx(time[i]).margin(1e-14));
}
