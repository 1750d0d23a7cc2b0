// How a run is laid out for speed, checked for correctness: blocks side by side in an
// arena, logs handed to sinks (in memory, or CSV formatted on a thread of its own), and
// outputs nobody reads between hits left uncomputed; state outputs read in place.
#include <catch2/catch.hpp>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "arithmetic.h"
#include "blockflow/block_arena.h"
#include "blockflow/csv_writer.h"
#include "blockflow/diagram.h"
#include "blockflow/log_sink.h"
#include "library.h"
#include "plan/run_plan.h"
#include "support.h"

using namespace blockflow;
using namespace blockflow::testing;

namespace {

class Wide final : public Block {
 public:
  Wide() {
    declare_output("y", 1);
    declare_sample_time(SampleTime::constant());
  }
  void output(Context& c) const override { c.output_value(0) = weights_[0]; }
  alignas(64) double weights_[8] = {};
};

class Small final : public Block {
 public:
  Small() { declare_output("y", 1); }
  void output(Context& c) const override { c.output_value(0) = 1; }
};

std::string written(const std::function<void(CsvWriter&)>& fill) {
  char* buffer = nullptr;
  std::size_t size = 0;
  std::FILE* memory = open_memstream(&buffer, &size);
  {
    CsvWriter csv(memory);
    fill(csv);
  }
  std::fclose(memory);
  std::string text(buffer, size);
  std::free(buffer);
  return text;
}

constexpr int kRows = 50000;  // several batches for the CSV formatter thread

}  // namespace

TEST_CASE("a compiled model's blocks lie side by side in its arena", "[layout][arena]") {
  const CompiledModel model = compile_text(diagram(R"(
    <block type="Constant" name="a" value="1"/>
    <block type="Gain" name="b" gain="2"/>
    <block type="Gain" name="c" gain="3"/>
    <connect from="a" to="b"/><connect from="b" to="c"/>
    <log signal="c" name="c"/>)"));
  REQUIRE(model.blocks.size() == 3);
  const auto address = [&](int i) {
    return reinterpret_cast<std::uintptr_t>(model.blocks[i].block.get());
  };
  // Consecutive, as close as a Gain and its header allow.
  CHECK(address(1) > address(0));
  CHECK(address(2) - address(1) <= sizeof(blocks::Gain) + 16);
  CHECK(run(model).column("c").back() == 6);
}

TEST_CASE("blocks outlive nothing they need: arena or heap, over-aligned or not",
          "[layout][arena]") {
  std::unique_ptr<Block> in_arena, on_heap;
  {
    BlockArena::Handle arena;
    {
      const BlockArena::Scope scope(arena.get());
      in_arena = std::make_unique<Wide>();
    }
    on_heap = std::make_unique<Wide>();
  }  // the handle goes first: the arena stays while its block lives
  CHECK(reinterpret_cast<std::uintptr_t>(&static_cast<Wide&>(*in_arena).weights_) % 64 == 0);
  CHECK(reinterpret_cast<std::uintptr_t>(&static_cast<Wide&>(*on_heap).weights_) % 64 == 0);
  static_cast<Wide&>(*in_arena).weights_[7] = 1;  // writable, not freed (ASan checks)
  in_arena.reset();
  on_heap.reset();
}

TEST_CASE("an over-aligned block after small ones in an arena is aligned", "[layout][arena]") {
  // Several chunks' worth, so that blocks start at every offset a chunk allows.
  std::vector<std::unique_ptr<Block>> blocks;
  BlockArena::Handle arena;
  const BlockArena::Scope scope(arena.get());
  for (int i = 0; i < 3000; ++i) {
    for (int k = 0; k < i % 5; ++k) {
      blocks.push_back(std::make_unique<Small>());
      REQUIRE(reinterpret_cast<std::uintptr_t>(blocks.back().get()) %
                  __STDCPP_DEFAULT_NEW_ALIGNMENT__ ==
              0);
    }
    auto wide = std::make_unique<Wide>();
    REQUIRE(reinterpret_cast<std::uintptr_t>(&wide->weights_) % 64 == 0);
    wide->weights_[7] = 1;  // inside its own memory (ASan checks)
    blocks.push_back(std::move(wide));
  }
}

TEST_CASE("a run logs into memory exactly what it writes as CSV", "[layout][log]") {
  const CompiledModel model = compile_file(source_path("diagrams/examples/multirate.xml"));
  const Table csv = run(model);
  SignalTable table;
  Simulation simulation(model);
  const RunSummary summary = simulation.run(&table);
  REQUIRE(summary.rows == static_cast<long>(table.rows()));
  REQUIRE(table.rows() == csv.rows.size());
  REQUIRE(table.names().size() + 1 == csv.header.size());
  for (std::size_t r = 0; r < table.rows(); ++r) {
    REQUIRE(table.times()[r] == csv.rows[r][0]);
    for (std::size_t c = 0; c < table.names().size(); ++c) {
      const double v = table.at(r, static_cast<int>(c)), text = csv.rows[r][c + 1];
      REQUIRE((std::isnan(v) ? std::isnan(text) : v == text));  // NaN: an empty field
    }
  }
  CHECK(table.find("slow") >= 0);
  CHECK(table.find("no such column") == -1);
}

TEST_CASE("CSV rows come out whole and in order across many batches", "[layout][csv]") {
  const std::string text = written([](CsvWriter& csv) {
    csv.columns({"a", "b"});
    for (int k = 0; k < kRows; ++k) {
      const double row[2] = {k * 0.5, k % 3 == 0 ? std::nan("") : -k / 7.0};
      csv.row(k * 1e-3, row);
    }
    CHECK(csv.rows() == kRows);
  });
  std::string expected = "time,a,b\n";
  char line[96];
  for (int k = 0; k < kRows; ++k) {
    char b[32] = "";
    if (k % 3 != 0) std::snprintf(b, sizeof b, "%.17g", -k / 7.0);
    std::snprintf(line, sizeof line, "%.17g,%.17g,%s\n", k * 1e-3, k * 0.5, b);
    expected += line;
  }
  // The shortest round trip and %.17g read back as the same doubles: compare values.
  std::size_t at = text.find('\n') + 1, at_expected = expected.find('\n') + 1;
  REQUIRE(text.substr(0, at) == "time,a,b\n");
  int rows = 0;
  while (at < text.size()) {
    const std::size_t end = text.find('\n', at), end_expected = expected.find('\n', at_expected);
    const std::string got = text.substr(at, end - at),
                      want = expected.substr(at_expected, end_expected - at_expected);
    double g[3], w[3];
    const int n = std::sscanf(got.c_str(), "%lf,%lf,%lf", &g[0], &g[1], &g[2]);
    const int m = std::sscanf(want.c_str(), "%lf,%lf,%lf", &w[0], &w[1], &w[2]);
    REQUIRE(n == m);
    for (int i = 0; i < n; ++i) REQUIRE(g[i] == w[i]);
    REQUIRE((got.back() == ',') == (want.back() == ','));
    at = end + 1;
    at_expected = end_expected + 1;
    ++rows;
  }
  CHECK(rows == kRows);
}

TEST_CASE("a repeated value is written as its own text, whatever came between", "[layout][csv]") {
  // The writer reuses a column's last text when the value repeats (a held signal): the
  // same bits, the same text; anything else formatted afresh, across batch boundaries too.
  const std::string text = written([](CsvWriter& csv) {
    csv.columns({"held"});
    const double values[] = {0.1, 0.1, -0.0, 0.0, 0.0, std::nan(""), 0.0, 1e300, 0.1};
    for (int k = 0; k < kRows; ++k) {
      const double row[1] = {values[k % 9]};
      csv.row(k, row);
    }
  });
  const char* expected[] = {"0.1", "0.1", "-0", "0", "0", "", "0", "1e+300", "0.1"};
  std::size_t at = text.find('\n') + 1;
  for (int k = 0; k < kRows; ++k) {
    const std::size_t end = text.find('\n', at);
    const std::string line = text.substr(at, end - at);
    REQUIRE(line == std::to_string(k) + "," + expected[k % 9]);
    at = end + 1;
  }
}

TEST_CASE("rows logged faster than they are formatted are formatted by both threads in order",
          "[layout][csv]") {
  // Rows handed over in a tight loop outrun the formatter thread, so the queue fills and the
  // run's thread formats batches too; the file must still be to_chars' text, row by row.
  constexpr int kMany = 600000;  // about 110 batches, more than the queue holds
  auto value = [](int k, int c) { return (k + 0.1) / (c + 3.0); };  // cheap, all 17 digits
  long by_caller = 0;
  const std::string text = written([&](CsvWriter& csv) {
    csv.columns({"a", "b"});
    for (int k = 0; k < kMany; ++k) {
      const double row[2] = {value(k, 0), k % 5 == 0 ? std::nan("") : value(k, 1)};
      csv.row(k * 1e-4, row);
    }
    CHECK(csv.flush());
    by_caller = csv.batches_formatted_by_caller();
  });
  CHECK(by_caller > 0);
  std::string expected = "time,a,b\n";
  char number[32];
  auto append = [&](double v) {
    expected.append(number, std::to_chars(number, number + 32, v).ptr);
  };
  for (int k = 0; k < kMany; ++k) {
    append(k * 1e-4);
    expected += ',';
    append(value(k, 0));
    expected += ',';
    if (k % 5 != 0) append(value(k, 1));
    expected += '\n';
  }
  REQUIRE(text.size() == expected.size());
  CHECK(text == expected);
}

TEST_CASE("a failed CSV write is reported by flush()", "[layout][csv]") {
  std::FILE* full = std::fopen("/dev/full", "w");
  if (full == nullptr) {
    WARN("no /dev/full here");
    return;
  }
  {
    CsvWriter csv(full);
    csv.columns({"x"});
    for (int k = 0; k < 100000; ++k) {
      const double x[1] = {static_cast<double>(k)};
      csv.row(k, x);
    }
    CHECK_FALSE(csv.flush());
  }
  std::fclose(full);
}

TEST_CASE("an output read only at hits is computed only at hits", "[layout][schedule]") {
  const std::string body = R"(
    <block type="Sine" name="reference" frequency="1"/>
    <block type="ZeroOrderHold" name="sampled" sample_time="0.1"/>
    <block type="Integrator" name="plant"/>
    <connect from="reference" to="sampled"/>
    <connect from="sampled" to="plant"/>
    <log signal="plant" name="x"/>)";
  auto every_step = [](const CompiledModel& m) {
    std::vector<std::string> names;
    for (const detail::PlannedCall& c : detail::plan_run(m).every_step)
      names.push_back(m.blocks[c.block].name);
    return names;
  };
  const CompiledModel sampled = compile_text(diagram(body));
  // (The plant's output is its state: never called for it.)
  CHECK(every_step(sampled).empty());
  // Logged at every step, the reference must be computed at every step.
  const CompiledModel logged =
      compile_text(diagram(body + R"(<log signal="reference" name="r"/>)"));
  CHECK(every_step(logged) == std::vector<std::string>{"reference"});
  const Table t = run(logged);
  const std::vector<double> time = t.times(), r = t.column("r");
  for (std::size_t i = 0; i < time.size(); ++i) {
    REQUIRE(r[i] == Approx(std::sin(2 * M_PI * time[i])).margin(1e-15));
  }
  // Sampled at 0.1 s, the plant integrates the same staircase either way.
  CHECK(run(sampled).column("x") == t.column("x"));
}

namespace {

// x'' = -x, its outputs x and v its two states: declared as state outputs (never called
// for them), or as plain outputs that output() copies the states into.
template <bool kStateOutputs>
class Oscillator final : public Block {
 public:
  Oscillator() {
    if (kStateOutputs) {
      declare_state_output("x", 0, 1);
      declare_state_output("v", 1, 1);
    } else {
      declare_output("x", 1);
      declare_output("v", 1);
    }
    declare_sample_time(SampleTime::continuous());
  }
  void configure(Configuration& config) override { config.set_continuous_state_size(2); }
  void initialize(InitialContext& c) const override { c.continuous_state()[0] = 1; }
  void output(Context& c) const override {
    if (kStateOutputs) throw std::logic_error("output() was called");
    c.output_value(0) = c.continuous_state()[0];
    c.output_value(1) = c.continuous_state()[1];
  }
  void derivatives(Context& c) const override {
    c.derivatives()[0] = c.continuous_state()[1];
    c.derivatives()[1] = -c.continuous_state()[0];
  }
};

// A state output wider than the state that configure() declares.
class Overreaching final : public Block {
 public:
  Overreaching() {
    declare_state_output("y", 1, 2);
    declare_sample_time(SampleTime::continuous());
  }
  void configure(Configuration& config) override { config.set_continuous_state_size(2); }
  void output(Context&) const override {}
};

// A state size no model can hold.
class Unbounded final : public Block {
 public:
  Unbounded() { declare_sample_time(SampleTime::continuous()); }
  void configure(Configuration& config) override { config.set_continuous_state_size(-1); }
  void output(Context&) const override {}
};

// One state, seen by no output, that turns NaN.
class Diverging final : public Block {
 public:
  Diverging() { declare_sample_time(SampleTime::continuous()); }
  void configure(Configuration& config) override { config.set_continuous_state_size(1); }
  void output(Context&) const override {}
  void derivatives(Context& c) const override { c.derivatives()[0] = std::nan(""); }
};

BlockRegistry with_state_blocks() {
  BlockRegistry registry = builtin_registry();
  add_test_block<Oscillator<true>>(registry, "Oscillator");
  add_test_block<Oscillator<false>>(registry, "CopyingOscillator");
  add_test_block<Overreaching>(registry, "Overreaching");
  add_test_block<Diverging>(registry, "Diverging");
  add_test_block<Unbounded>(registry, "Unbounded");
  return registry;
}

CompiledModel compile_with_state_blocks(const std::string& xml) {
  return compile(load_diagram_text(xml, "test.xml"), with_state_blocks());
}

// The DiagramError's text compiling `xml` with the test blocks, or "" if it compiled.
std::string state_blocks_error(const std::string& xml) {
  return diagram_error([&] { compile_with_state_blocks(xml); });
}

}  // namespace

TEST_CASE("state outputs read the state the solver evaluates and run no output()",
          "[layout][state]") {
  // Against the same block copying its states into plain outputs: the same arithmetic, so
  // the same digits, under every solver (stages built in place or copied, rows interpolated
  // inside steps).
  auto oscillator = [](const char* type, const char* solver) {
    return run(compile_with_state_blocks(
        diagram(std::string(R"(<block type=")") + type + R"(" name="o"/>
          <block type="Gain" name="x" gain="1"/><block type="Gain" name="v" gain="1"/>
          <connect from="o.x" to="x"/><connect from="o.v" to="v"/>
          <log signal="x" name="x"/><log signal="o.v" name="v"/>
          <log signal="o.x" name="x_every" every="0.0123"/>)",
                std::string(R"(<simulation stop="2" step="0.01" solver=")") + solver + "\"/>")));
  };
  for (const char* solver : {"rk4", "euler", "heun", "dopri5", "bs23", "rosenbrock23"}) {
    INFO(solver);
    const Table in_place = oscillator("Oscillator", solver);
    CHECK(in_place.csv == oscillator("CopyingOscillator", solver).csv);
    if (std::string(solver) == "euler") continue;  // first order: far from cos at h = 0.01
    const std::vector<double> time = in_place.times();
    for (const char* column : {"x", "x_every", "v"}) {
      const std::vector<double> y = in_place.column(column);
      for (std::size_t i = 0; i < time.size(); ++i) {
        const double exact = column[0] == 'x' ? std::cos(time[i]) : -std::sin(time[i]);
        if (!std::isnan(y[i])) REQUIRE(y[i] == Approx(exact).margin(1e-4));  // empty: not due
      }
    }
  }
}

TEST_CASE("a state output beyond the block's state is a compile error", "[layout][state]") {
  CHECK(state_blocks_error(diagram(R"(<block type="Overreaching" name="o"/>)")) ==
        "test.xml:3: error: output 'y' of block 'o' (Overreaching) is the block's continuous "
        "state [1, 3), but the block has 2 continuous states");
}

TEST_CASE("a state size that no model can hold is a compile error", "[layout][state]") {
  CHECK_THAT(state_blocks_error(diagram(R"(<block type="Unbounded" name="u"/>)")),
             Catch::StartsWith("test.xml:3: error: block 'u' (Unbounded) declares -1 "
                               "continuous states (0 to "));
}

TEST_CASE("a non-finite state that no output shows stops the run naming its block",
          "[layout][state]") {
  const CompiledModel m =
      compile_with_state_blocks(diagram(R"(<block type="Diverging" name="d"/>)"));
  CHECK(std::string(run_failure(m).what()) ==
        "test.xml:3: error: continuous state 0 of block 'd' (Diverging) is NaN at t = 0.01");
}
