// A block written outside the library, as docs/writing-blocks.md shows, runs like a built-in;
// libraries of blocks register all or nothing.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>

#include "blockflow/diagram.h"
#include "blockflow/plugin_loader.h"
#include "library.h"
#include "plan/run_plan.h"
#include "support.h"

void register_lag(blockflow::BlockRegistry& registry);  // examples/blocks/first_order_lag.cpp

using namespace blockflow;
using namespace blockflow::testing;

TEST_CASE("the documented example block compiles, registers and runs", "[blocks][docs]") {
  BlockRegistry registry = builtin_registry();
  register_lag(registry);
  const DiagramDefinition d = load_diagram_text(diagram(R"(
    <block type="Constant" name="u" value="2"/>
    <block type="FirstOrderLag" name="lag" tau="0.25"/>
    <connect from="u" to="lag"/>
    <log signal="lag" name="y"/>)",
                                                        R"(<simulation stop="1" step="1e-3"/>)"),
                                                "test.xml");
  const Table t = run(compile(d, registry));
  CHECK(t.column("y").back() == Approx(2 * (1 - std::exp(-4.0))).epsilon(1e-10));

  const DiagramDefinition bad =
      load_diagram_text(diagram(R"(<block type="FirstOrderLag" name="lag" tau="0"/>)"), "test.xml");
  try {
    compile(bad, registry);
    FAIL("tau = 0 was accepted");
  } catch (const DiagramError& e) {
    CHECK(std::string(e.what()) ==
          "test.xml:3: error: block 'lag' (FirstOrderLag): tau must be positive");
  }
}

TEST_CASE("a library's registration is all or nothing, and names its origin", "[plugins]") {
  BlockRegistry registry = builtin_registry();
  REQUIRE(registry.find_origin("built-in") != nullptr);
  CHECK(registry.find("Gain")->origin.to_string() == "built-in");

  const BlockOrigin mine{"mine", "/plugins/mine.so"};
  auto register_then_throw = [](BlockRegistry& r) {
    register_lag(r);
    throw std::runtime_error("out of ideas");
  };
  try {
    register_blocks(registry, mine, register_then_throw);
    FAIL("the failed registration was accepted");
  } catch (const DiagramError& e) {
    CHECK(std::string(e.what()) ==
          "/plugins/mine.so: error: registering the library's block "
          "types failed: out of ideas");
  }
  CHECK(registry.find("FirstOrderLag") == nullptr);
  CHECK(registry.find_origin("mine") == nullptr);

  register_blocks(registry, mine, register_lag);
  CHECK(registry.find("FirstOrderLag")->origin.to_string() == "plugin mine (/plugins/mine.so)");
  try {
    register_blocks(registry, {"other", "/plugins/other.so"}, register_lag);
    FAIL("a duplicate type was accepted");
  } catch (const DiagramError& e) {
    CHECK(std::string(e.what()) ==
          "/plugins/other.so: error: the library registers the block type 'FirstOrderLag', which "
          "plugin mine (/plugins/mine.so) already has");
  }
  CHECK_THROWS_WITH(register_blocks(registry, {"mine", "/elsewhere/mine.so"}, register_lag),
                    Catch::Contains("a library called 'mine' is already loaded"));
}

TEST_CASE("<requires plugin> is checked, in subsystems too, before the block types", "[plugins]") {
  CHECK(compile_error(diagram(R"(<requires plugin="friction_models"/>
    <block type="StribeckFriction" name="f"/>)")) ==
        "test.xml:3: error: diagram needs plugin friction_models; load it with --plugin or "
        "BLOCKFLOW_PLUGIN_PATH");
  CHECK(compile_error(diagram(R"(<subsystem name="s"><requires plugin="p"/></subsystem>)")) ==
        "test.xml:3: error: diagram needs plugin p; load it with --plugin or "
        "BLOCKFLOW_PLUGIN_PATH");
  // The built-in library counts as loaded under its name.
  CHECK_NOTHROW(compile_text(diagram(R"(<requires plugin="built-in"/>
    <block type="Clock" name="c"/>)")));
}

TEST_CASE("plugins_on_path lists the .so files of each directory, sorted, skipping the absent",
          "[plugins]") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "blockflow_plugins_on_path";
  fs::remove_all(dir);
  fs::create_directories(dir / "a");
  fs::create_directories(dir / "b");
  for (const char* f : {"a/z.so", "a/m.so", "a/notes.txt", "b/b.so"}) {
    std::ofstream(dir / f) << "x";
  }
  const std::string path = (dir / "b").string() + "::/nonexistent:" + (dir / "a").string();
  CHECK(plugins_on_path(path) == std::vector<std::string>{(dir / "b/b.so").string(),
                                                          (dir / "a/m.so").string(),
                                                          (dir / "a/z.so").string()});
  fs::remove_all(dir);
}

// --- What a block keeps: continuous and discrete state, modes, scratch ---------------------

namespace {

template <typename C>
concept writes_continuous_state = requires(const C& c) {
  c.continuous_state()[0] = 1.0;
};
template <typename C>
concept writes_discrete_state = requires(const C& c) {
  c.discrete_state()[0] = 1.0;
};
template <typename C>
concept writes_modes = requires(const C& c) {
  c.modes()[0] = 1.0;
};
template <typename C>
concept writes_scratch = requires(const C& c) {
  c.scratch()[0] = 1.0;
};

// y' = (u - y)/tau as FirstOrderLag, but with dy/dt computed in output() and left in the
// scratch for derivatives(): the same arithmetic, so the same digits, if derivatives()
// always follows output() at the same time and state.
class ScratchLag final : public Block {
 public:
  explicit ScratchLag(double tau) : tau_(tau) {
    declare_input("u", 1, Feedthrough::kNone);
    declare_output("y", 1);
    declare_sample_time(SampleTime::continuous());
  }
  void configure(Configuration& config) override {
    config.set_continuous_state_size(1);
    config.set_scratch_size(1);
    config.set_supplies_jacobian();
  }
  void output(Context& c) const override {
    c.output_value(0) = c.continuous_state()[0];
    c.scratch()[0] = (c.input_value(0) - c.continuous_state()[0]) / tau_;
  }
  void derivatives(Context& c) const override { c.derivatives()[0] = c.scratch()[0]; }
  // As FirstOrderLag's, so that rosenbrock23 forms the same Jacobian for both.
  bool jacobian(const Context&, BlockJacobian& j) const override {
    j.derivative_by_state(0, 0, -1 / tau_);
    j.derivative_by_input(0, 0, 0, 1 / tau_);
    j.output_by_state(0, 0, 0, 1);
    return true;
  }

 private:
  double tau_;
};

// Sign with its mode kept in modes(), as the built-in one.
class ModeSign final : public Block {
 public:
  ModeSign() {
    declare_input("u", 1);
    declare_output("y", 1);
    declare_sample_time(SampleTime::inherited());
  }
  void configure(Configuration& config) override {
    config.set_mode_count(1);
    config.set_zero_crossing_count(1);
  }
  void output(Context& c) const override {
    const double u = c.input_value(0);
    double& mode = c.modes()[0];
    double sign = u > 0 ? 1 : u < 0 ? -1 : 0;
    if (c.hold_mode() && mode != 0) {
      sign = mode;
    } else if (c.major_step()) {
      mode = sign;
    }
    c.output_value(0) = sign;
  }
  void zero_crossings(Context& c, std::span<double> g) const override { g[0] = c.input_value(0); }
};

// x(k+1) = x(k) + u(k), y = x: two states, the sum computed in output() and taken by
// update() from three elements of scratch (the third a check). update() throws unless it
// sees exactly what the block declared.
class ScratchSum final : public Block {
 public:
  explicit ScratchSum(SampleTime sample_time) {
    declare_input("u", 2);
    declare_output("y", 2);
    declare_sample_time(sample_time);
  }
  void configure(Configuration& config) override {
    config.set_discrete_state_size(2);
    config.set_scratch_size(3);
  }
  void output(Context& c) const override {
    c.output(0) = c.discrete_state();
    auto scratch = c.scratch();
    scratch.head(2) = c.discrete_state() + c.input(0);
    scratch[2] = c.time();
  }
  void update(Context& c) const override {
    if (c.discrete_state().size() != 2 || c.scratch().size() != 3 || c.modes().size() != 0) {
      throw std::logic_error("update() sees more than the block declared");
    }
    if (c.scratch()[2] != c.time()) throw std::logic_error("the scratch is not this hit's");
    c.discrete_state() = c.scratch().head(2);
  }
};

BlockRegistry with_keeping_blocks() {
  BlockRegistry registry = builtin_registry();
  register_lag(registry);
  using K = ParameterKind;
  registry.add(
      {"ScratchLag",
       "a test block",
       {{"tau", K::kScalar, std::nullopt, "time constant"}},
       {},
       {},
       [](const ParameterValues& p) { return std::make_unique<ScratchLag>(p.scalar("tau")); }});
  registry.add({"ModeSign", "a test block", {}, {}, {}, [](const ParameterValues&) {
                  return std::make_unique<ModeSign>();
                }});
  registry.add({"ScratchSum",
                "a test block",
                {{"sample_time", K::kVector, std::nullopt, "period"}},
                {},
                {},
                [](const ParameterValues& p) {
                  return std::make_unique<ScratchSum>(
                      SampleTime::periodic(p.vector("sample_time")));
                }});
  registry.add({"InheritedSum", "a test block", {}, {}, {}, [](const ParameterValues&) {
                  return std::make_unique<ScratchSum>(SampleTime::inherited());
                }});
  return registry;
}

CompiledModel compile_with_keeping_blocks(const std::string& xml) {
  return compile(load_diagram_text(xml, "test.xml"), with_keeping_blocks());
}

}  // namespace

TEST_CASE("only initialize() may write the continuous state, a Context all the rest",
          "[blocks][state]") {
  STATIC_REQUIRE(!writes_continuous_state<Context>);
  STATIC_REQUIRE(writes_continuous_state<InitialContext>);
  STATIC_REQUIRE(writes_discrete_state<Context>);
  STATIC_REQUIRE(writes_modes<Context>);
  STATIC_REQUIRE(writes_scratch<Context>);
  // A block's own helper taking a Context (not the InitialContext) reads it only.
  STATIC_REQUIRE(!writes_continuous_state<const Context&>);
}

TEST_CASE("scratch written in output() is what derivatives() reads, under every solver",
          "[blocks][state][scratch]") {
  const auto lags = [](const std::string& type, const std::string& solver) {
    const std::string blocks = R"(<block type="Sine" name="u" amplitude="1" frequency="3"/>
      <block type=")" + type + R"(" name="fast" tau="0.05"/>
      <block type=")" + type + R"(" name="slow" tau="0.4"/>
      <connect from="u" to="fast"/><connect from="fast" to="slow"/>
      <log signal="fast" name="fast"/><log signal="slow" name="slow"/>
      <log signal="slow" name="slow_every" every="0.0123"/>)";
    return run(compile_with_keeping_blocks(
        diagram(blocks, R"(<simulation stop="2" step="0.01" solver=")" + solver + "\"/>")));
  };
  for (const char* solver : {"euler", "heun", "rk4", "bs23", "dopri5", "rosenbrock23"}) {
    INFO(solver);
    CHECK(lags("ScratchLag", solver).csv == lags("FirstOrderLag", solver).csv);
  }
  const CompiledModel model = compile_with_keeping_blocks(diagram(R"(
    <block type="Constant" name="u" value="1"/>
    <block type="ScratchLag" name="a" tau="1"/><block type="ScratchLag" name="b" tau="2"/>
    <connect from="u" to="a"/><connect from="a" to="b"/>)"));
  CHECK(model.scratch_size == 2);  // one each, apart
  CHECK(block_named(model, "b").scratch_offset == 1);
  CHECK(model.discrete_state_size == 0);
  CHECK(model.mode_count == 0);
}

TEST_CASE("modes are held inside a step and apart from the discrete state",
          "[blocks][state][modes]") {
  const auto integrated_sign = [](const std::string& type) {
    const std::string blocks = R"(<block type="Sine" name="u" amplitude="1" frequency="1.3"/>
      <block type=")" + type + R"(" name="s"/><block type="Integrator" name="x"/>
      <connect from="u" to="s"/><connect from="s" to="x"/>
      <log signal="x" name="x"/>)";
    return run(compile_with_keeping_blocks(
        diagram(blocks, R"(<simulation stop="3" solver="dopri5" max_step="0.1"/>)")));
  };
  const Table mine = integrated_sign("ModeSign");
  // As the built-in Sign: the crossings located, and x the triangle wave of sign(sin).
  CHECK(mine.csv == integrated_sign("Sign").csv);
  CHECK(mine.summary.zero_crossings == 7);
  const std::vector<double> time = mine.times(), x = mine.column("x");
  for (std::size_t i = 0; i < time.size(); ++i) {
    const double phase = std::fmod(1.3 * time[i], 1.0) / 1.3;  // time since the last upward zero
    const double half = 0.5 / 1.3;
    const double exact = phase <= half ? phase : 2 * half - phase;
    REQUIRE(x[i] == Approx(exact).margin(1e-6));
  }

  const CompiledModel model = compile_with_keeping_blocks(diagram(R"(
    <block type="Sine" name="u" amplitude="1" frequency="1.3"/>
    <block type="ModeSign" name="s"/>
    <block type="Saturation" name="limit" lower="-0.5" upper="0.5"/>
    <connect from="u" to="s"/><connect from="u" to="limit"/>
    <log signal="s" name="s"/><log signal="limit" name="limit"/>)"));
  CHECK(model.mode_count == 2);
  CHECK(model.discrete_state_size == 0);
  CHECK(block_named(model, "limit").mode_offset == 1);
  CHECK(block_named(model, "limit").mode_count == 1);
  // Per run: each run's modes start at 0 (a Simulation's own), on one thread or several.
  const Table first = run(model);
  CHECK(run(model).csv == first.csv);
  std::string on_threads[2];
  {
    std::jthread a([&] { on_threads[0] = run(model).csv; });
    std::jthread b([&] { on_threads[1] = run(model).csv; });
  }
  CHECK(on_threads[0] == first.csv);
  CHECK(on_threads[1] == first.csv);
}

TEST_CASE("update() sees only its own discrete state, and reads the scratch output() left",
          "[blocks][state][update]") {
  const CompiledModel model = compile_with_keeping_blocks(diagram(R"(
    <block type="Constant" name="u" value="1, 2"/>
    <block type="Gain" name="double" gain="2"/>
    <block type="ScratchSum" name="a" sample_time="0.1"/>
    <block type="ScratchSum" name="b" sample_time="0.1"/>
    <block type="Saturation" name="limit" lower="0" upper="5"/>
    <connect from="u" to="a"/><connect from="u" to="double"/><connect from="double" to="b"/>
    <connect from="b" to="limit"/>
    <log signal="a" name="a"/><log signal="b" name="b"/><log signal="limit" name="limit"/>)"));
  CHECK(model.discrete_state_size == 4);
  CHECK(model.scratch_size == 6);
  // The discrete Saturation keeps modes, not discrete state: it has no update() to make.
  CHECK(block_named(model, "limit").rate >= 0);
  CHECK(block_named(model, "limit").discrete_size == 0);
  CHECK(detail::plan_run(model).updates.size() == 2);
  const Table t = run(model);
  REQUIRE(t.times().size() == 11);  // the hits only
  for (std::size_t k = 0; k < t.times().size(); ++k) {
    INFO("hit " << k);
    const double hits = static_cast<double>(k);  // summed before this one
    for (const auto& [element, u] : {std::pair{"[0]", 1.0}, std::pair{"[1]", 2.0}}) {
      CHECK(t.column(std::string("a") + element)[k] == hits * u);
      CHECK(t.column(std::string("b") + element)[k] == hits * 2 * u);
      CHECK(t.column(std::string("limit") + element)[k] == std::min(hits * 2 * u, 5.0));
    }
  }
}

TEST_CASE("A discrete state at a rate without hits is refused unless updated at major steps",
          "[blocks][state][update]") {
  // ScratchSum does not ask for set_updated_at_major_steps(): at the continuous or the
  // constant rate nothing would update its state.
  const std::string message =
      "test.xml:4: error: block 's' (InheritedSum) keeps a discrete state, updated at sample "
      "hits, but runs at a ";
  const std::string ending =
      " rate, where nothing would update it: give it, or what drives it, a sample time";
  CHECK(diagram_error([] {
          compile_with_keeping_blocks(diagram(R"(<block type="Sine" name="u"/>
    <block type="Mux" name="two" inputs="2"/><block type="InheritedSum" name="s"/>
    <connect from="u" to="two.1"/><connect from="u" to="two.2"/><connect from="two" to="s"/>)"));
        }) == message + "continuous" + ending);
  CHECK(diagram_error([] {
          compile_with_keeping_blocks(diagram(R"(<block type="Constant" name="u" value="1, 2"/>
    <block type="Gain" name="g" gain="1"/><block type="InheritedSum" name="s"/>
    <connect from="u" to="g"/><connect from="g" to="s"/>)"));
        }) == message + "constant" + ending);
  // A continuous block that asks for it is updated after every major step.
  const CompiledModel memory = compile_text(diagram(R"(<block type="Sine" name="u"/>
    <block type="Memory" name="m"/><connect from="u" to="m"/>)"));
  const detail::RunPlan plan = detail::plan_run(memory);
  CHECK(plan.updates.empty());
  REQUIRE(plan.step_updates.size() == 1);
  CHECK(memory.blocks[static_cast<std::size_t>(plan.step_updates[0].block)].name == "m");
}
