// The FMU block (blocks/fmi/) on the project's own FMUs (tests/fmus/: a first-order lag with
// both interfaces, a bouncing ball in model exchange; FMI 2.0 and 3.0), so that the FMI code
// is tested on any machine:
//   co-simulation: the lag's exact step against its closed form, <set> and --set of its
//     parameters, its integer and Boolean outputs;
//   model exchange: the lag in a feedback loop against the closed form, and against the
//     same lag built of blocks; the ball's bounce times (state events) and its ticks (time
//     events) against the closed form;
//   the errors: a missing file, not a zip, a path out of the archive, no such interface, no
//   binary for this platform, a GUID the binary does not know, a String port, an unknown
//   variable or setting, a setting on a block that takes none, a call failing in the run;
//   the temporary directory removed when the model goes.
#include <catch2/catch.hpp>

#include <zip.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "support.h"

using namespace blockflow;
using namespace blockflow::testing;

namespace {

namespace fs = std::filesystem;

std::string test_fmu(const std::string& name) {
  return std::string(BLOCKFLOW_TEST_FMUS) + "/" + name + ".fmu";
}

std::string fmu_diagram(const std::string& simulation, const std::string& block,
                        const std::string& rest) {
  return "<diagram name=\"fmu\">" + simulation + "\n" + block + "\n" + rest + "</diagram>";
}

// A zip holding one file of that name and text, written with minizip.
void write_zip(const std::string& path, const std::string& entry, const std::string& text) {
  zipFile z = zipOpen64(path.c_str(), APPEND_STATUS_CREATE);
  REQUIRE(z != nullptr);
  zip_fileinfo info{};
  REQUIRE(zipOpenNewFileInZip64(z, entry.c_str(), &info, nullptr, 0, nullptr, 0, nullptr,
                                Z_DEFLATED, Z_DEFAULT_COMPRESSION, 0) == ZIP_OK);
  REQUIRE(zipWriteInFileInZip(z, text.data(), static_cast<unsigned>(text.size())) == ZIP_OK);
  REQUIRE(zipCloseFileInZip(z) == ZIP_OK);
  REQUIRE(zipClose(z, nullptr) == ZIP_OK);
}

// A directory of its own for one test case, removed after.
struct TempDir {
  fs::path path;
  TempDir() {
    std::string templ = (fs::temp_directory_path() / "blockflow-fmi-test-XXXXXX").string();
    REQUIRE(mkdtemp(templ.data()) != nullptr);
    path = templ;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

const char* kCoSimulation = R"(<simulation stop="2" solver="rk4" step="0.01"/>)";
const char* kModelExchange = R"(<simulation stop="2" solver="dopri5" rtol="1e-10" atol="1e-12"/>)";

}  // namespace

TEST_CASE("A co-simulation FMU steps exactly: the lag's closed form at every hit", "[fmi]") {
  for (const char* fmu : {"TestLag2", "TestLag3"}) {
    INFO(fmu);
    // u held at 0.25 from x0: x(t) = u + (x0 - u) exp(-t / tau), each doStep exact.
    const std::string block =
        "<block type=\"FMU\" name=\"lag\" file=\"" + test_fmu(fmu) +
        "\" interface=\"cs\" sample_time=\"0.1\" outputs=\"y,steps,positive\">"
        "<set name=\"tau\" value=\"0.7\"/></block>";
    const std::string rest = R"(<block type="Constant" name="u" value="0.25"/>
      <connect from="u" to="lag.u"/>
      <log signal="lag.y" name="y"/><log signal="lag.steps" name="steps"/>
      <log signal="lag.positive" name="positive"/>)";
    const std::string xml = fmu_diagram(kCoSimulation, block, rest);
    auto check = [](const Table& t, double tau, double x0) {
      REQUIRE(t.rows.size() == 21);
      for (std::size_t k = 0; k < t.rows.size(); ++k) {
        const double time = t.rows[k][0];
        INFO("t = " << time);
        CHECK(std::abs(time - 0.1 * static_cast<double>(k)) < 1e-15);
        CHECK(std::abs(t.rows[k][1] - (0.25 + (x0 - 0.25) * std::exp(-time / tau))) < 1e-12);
        CHECK(t.rows[k][2] == static_cast<double>(k));  // doStep calls before this hit
        CHECK(t.rows[k][3] == 1);
      }
    };
    check(run_text(xml), 0.7, 1);
    SECTION("--set reaches the FMU's parameters, over a <set>") {
      CompileOptions options;
      options.parameter_overrides = {{"lag.tau", "0.4"}, {"lag.x0", "2"}};
      check(run_text(xml, options), 0.4, 2);
    }
    SECTION("each run has its own instance: two runs of one model give the same rows") {
      const CompiledModel model = compile_text(xml);
      CHECK(run(model).csv == run(model).csv);
    }
  }
}

TEST_CASE("A model-exchange FMU in a feedback loop meets the closed form", "[fmi]") {
  for (const char* fmu : {"TestLag2", "TestLag3"}) {
    INFO(fmu);
    // u = 1 - y: x' = (1 - 2x) / tau, x = 1/2 + (x0 - 1/2) exp(-2t / tau), tau = 0.5, x0 = 1.
    // y depends on the state only (ModelStructure), so the loop is no algebraic loop.
    const std::string block = "<block type=\"FMU\" name=\"lag\" file=\"" + test_fmu(fmu) +
                              "\" interface=\"me\" outputs=\"y\"/>";
    const std::string rest = R"(<block type="Constant" name="one" value="1"/>
      <block type="Sum" name="e" signs="+-"/>
      <connect from="one" to="e.1"/><connect from="lag.y" to="e.2"/>
      <connect from="e" to="lag.u"/>
      <log signal="lag.y" name="y" every="0.1"/>)";
    const Table t = run_text(fmu_diagram(kModelExchange, block, rest));
    REQUIRE(t.rows.size() == 21);
    double worst = 0;
    for (const auto& row : t.rows) {
      worst = std::max(worst, std::abs(row[1] - (0.5 + 0.5 * std::exp(-4 * row[0]))));
    }
    CHECK(worst < 1e-9);

    // The same lag as blocks, driven by a sine: the two agree to the solver's tolerance.
    const std::string driven = R"(<block type="Sine" name="u" amplitude="1" frequency="3"/>
      <connect from="u" to="lag.u"/>
      <block type="Sum" name="d" signs="+-"/><block type="Gain" name="k" gain="1/0.5"/>
      <block type="Integrator" name="x" initial="1"/>
      <connect from="u" to="d.1"/><connect from="x" to="d.2"/>
      <connect from="d" to="k"/><connect from="k" to="x"/>
      <log signal="lag.y" name="fmu" every="0.05"/><log signal="x" name="blocks" every="0.05"/>)";
    const Table both = run_text(fmu_diagram(kModelExchange, block, driven));
    CHECK(max_difference(both.column("fmu"), both.column("blocks")) < 1e-8);
  }
}

TEST_CASE("A model-exchange FMU's state and time events: the ball bounces on time", "[fmi]") {
  for (const char* fmu : {"TestBall2", "TestBall3"}) {
    INFO(fmu);
    const std::string block =
        "<block type=\"FMU\" name=\"ball\" file=\"" + test_fmu(fmu) + "\" interface=\"me\"/>";
    const std::string rest = R"(<log signal="ball.h" name="h"/><log signal="ball.v" name="v"/>
      <log signal="ball.bounces" name="bounces"/><log signal="ball.ticks" name="ticks"/>)";
    const Table t = run_text(fmu_diagram(
        R"(<simulation stop="2.4" solver="dopri5" rtol="1e-10" atol="1e-12"/>)", block, rest));
    // Dropped from h = 1 at rest, g = 9.81, e = 0.7.
    const std::vector<double> expected = bounce_times(1, 9.81, 0.7, 6);
    std::vector<double> bounces;
    const auto time = t.column("time");
    const auto count = t.column("bounces");
    const auto ticks = t.column("ticks");
    for (std::size_t i = 1; i < time.size(); ++i) {
      if (count[i] == count[i - 1] + 1) {
        CHECK(time[i] == time[i - 1]);  // the event's two rows
        bounces.push_back(time[i]);
      }
      // A tick at each multiple of period = 0.5, a time event stepped to exactly: its two
      // rows there, the tick in the second.
      if (ticks[i] == ticks[i - 1] + 1) {
        CHECK(time[i] == time[i - 1]);
        CHECK(time[i] == 0.5 * ticks[i]);
      }
      const bool before_event = i + 1 < time.size() && time[i + 1] == time[i];
      if (!before_event) CHECK(ticks[i] == std::floor(time[i] / 0.5));
    }
    REQUIRE(bounces.size() >= expected.size());
    for (std::size_t k = 0; k < expected.size(); ++k) {
      INFO("bounce " << k + 1);
      CHECK(std::abs(bounces[k] - expected[k]) < 1e-8);
    }
    CHECK(ticks.back() == 4);
  }
}

TEST_CASE("A faulty FMU or FMU block gets one error naming the FMU", "[fmi]") {
  TempDir dir;
  auto error_of = [](const std::string& attributes, const std::string& children = "") {
    return compile_error(fmu_diagram(
        kCoSimulation, "<block type=\"FMU\" name=\"f\" " + attributes + ">" + children + "</block>",
        ""));
  };
  const std::string lag2 = test_fmu("TestLag2");
  CHECK(error_of("file=\"" + (dir.path / "none.fmu").string() + "\"") ==
        "test.xml:2: error: block 'f' (FMU): FMU " + (dir.path / "none.fmu").string() +
            " no such file");
  const std::string text = (dir.path / "text.fmu").string();
  std::ofstream(text) << "not a zip";
  CHECK_THAT(error_of("file=\"" + text + "\""),
             Catch::Contains("FMU " + text + " is not a zip archive"));
  const std::string escaping = (dir.path / "escaping.fmu").string();
  write_zip(escaping, "../escaped.txt", "outside");
  CHECK_THAT(error_of("file=\"" + escaping + "\""),
             Catch::Contains("holds '../escaped.txt', a path outside the FMU: refused"));
  CHECK_FALSE(fs::exists(dir.path / "escaped.txt"));
  const std::string no_description = (dir.path / "empty.fmu").string();
  write_zip(no_description, "readme.txt", "no model here");
  CHECK_THAT(error_of("file=\"" + no_description + "\""),
             Catch::Contains("has no modelDescription.xml"));
  CHECK_THAT(error_of("file=\"" + test_fmu("TestLag2_csonly") + "\" interface=\"me\""),
             Catch::Contains("offers no model exchange (its modelDescription.xml has no "
                             "<ModelExchange>): choose interface=\"cs\""));
  CHECK_THAT(error_of("file=\"" + test_fmu("TestLag3_nobinary") + "\""),
             Catch::Contains("has no binary for this platform (binaries/"));
  CHECK_THAT(error_of("file=\"" + test_fmu("TestLag2_badguid") + "\""),
             Catch::Contains("fmi2Instantiate returned no instance"));
  CHECK_THAT(error_of("file=\"" + lag2 + "\" outputs=\"y,label\""),
             Catch::Contains("output 'label' is a String: a signal is numbers"));
  CHECK_THAT(error_of("file=\"" + lag2 + "\" outputs=\"speed\""),
             Catch::Contains("the FMU has no output variable 'speed' (its outputs: y, steps, "
                             "positive, label)"));
  CHECK_THAT(error_of("file=\"" + lag2 + "\" interface=\"me\" sample_time=\"0.1\""),
             Catch::Contains("sample_time is the co-simulation's communication step"));
  CHECK_THAT(error_of("file=\"" + lag2 + "\" interface=\"xx\""),
             Catch::Contains("interface=\"xx\" is neither me"));
  CHECK_THAT(error_of("file=\"" + lag2 + "\" outputs=\"y\"", "<set name=\"tau2\" value=\"1\"/>"),
             Catch::Contains("the FMU has no parameter 'tau2' to set (its parameters: tau, x0, "
                             "fail_at)"));
  CHECK_THAT(error_of("file=\"" + lag2 + "\" outputs=\"y\"", "<set name=\"tau\" value=\"1, 2\"/>"),
             Catch::Contains("parameter 'tau' has 1 element; <set> gives 2"));
  CHECK(compile_error(fmu_diagram(kCoSimulation,
                                  "<block type=\"Gain\" name=\"k\" gain=\"2\">\n"
                                  "<set name=\"gain\" value=\"3\"/></block>",
                                  "")) ==
        "test.xml:3: error: block 'k' (Gain), <set> of 'gain': block 'k' (Gain) takes no "
        "settings: its parameters are attributes");
  CHECK(compile_error(
            fmu_diagram(kCoSimulation, "<block type=\"Gain\" name=\"k\"><log/></block>", "")) ==
        "test.xml:2: error: a <block> holds only <set> elements, not <log>");
}

TEST_CASE("An FMU call that fails ends the run naming the FMU, the call and the time", "[fmi]") {
  for (const char* fmu : {"TestLag2", "TestLag3"}) {
    INFO(fmu);
    const std::string xml = fmu_diagram(
        kCoSimulation,
        "<block type=\"FMU\" name=\"lag\" file=\"" + test_fmu(fmu) +
            "\" sample_time=\"0.1\" outputs=\"y\"><set name=\"fail_at\" value=\"0.5\"/></block>",
        R"(<block type="Constant" name="u" value="0"/><connect from="u" to="lag.u"/>
           <log signal="lag.y"/>)");
    const SimulationError e = run_failure(compile_text(xml));
    const std::string version = std::string(fmu) == "TestLag2" ? "fmi2" : "fmi3";
    // The step from the hit at 0.5 is taken when its end is due, at the next hit.
    CHECK_THAT(std::string(e.what()),
               Catch::Contains("block 'lag' (FMU, built-in) threw at t = 0.59999999999999998: " +
                               version + "DoStep(0.5, 0.09999999999999998) returned " + version +
                               "Error: logStatusError: failure requested at t = 0.5"));
    CHECK(e.time() == Approx(0.6).margin(1e-15));
  }
}

TEST_CASE("An FMU's temporary directory lives as long as its model", "[fmi]") {
  TempDir dir;
  REQUIRE(setenv("TMPDIR", dir.path.c_str(), 1) == 0);
  auto entries = [&] {
    return std::distance(fs::directory_iterator(dir.path), fs::directory_iterator());
  };
  {
    const CompiledModel model = compile_text(fmu_diagram(
        kCoSimulation,
        "<block type=\"FMU\" name=\"lag\" file=\"" + test_fmu("TestLag3") + "\" outputs=\"y\"/>",
        R"(<block type="Constant" name="u" value="0"/><connect from="u" to="lag.u"/>)"));
    CHECK(entries() == 1);
    run(model);
    CHECK(entries() == 1);
  }
  CHECK(entries() == 0);
  unsetenv("TMPDIR");
}

TEST_CASE("blockflow blocks DIAGRAM lists an FMU's variables", "[fmi][cli]") {
  TempDir dir;
  const std::string diagram = (dir.path / "lag.xml").string();
  std::ofstream(diagram) << fmu_diagram(
      kCoSimulation,
      "<block type=\"FMU\" name=\"lag\" file=\"" + test_fmu("TestLag2") + "\" outputs=\"y\"/>",
      R"(<block type="Constant" name="u" value="0"/><connect from="u" to="lag.u"/>)");
  const std::string listing = (dir.path / "listing.txt").string();
  REQUIRE(std::system(
              (std::string(BLOCKFLOW_BINARY) + " blocks " + diagram + " > " + listing).c_str()) ==
          0);
  std::ifstream in(listing);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK_THAT(text, Catch::StartsWith("block 'lag' (FMU):\n  " + test_fmu("TestLag2") +
                                     ": FMI 2.0 model 'TestLag', co-simulation every"));
  CHECK_THAT(text, Catch::Contains("  inputs (ports, in order):\n    u  Real continuous = 0"));
  CHECK_THAT(text, Catch::Contains("  outputs (ports, in order):\n    y  Real continuous"));
  CHECK_THAT(text,
             Catch::Contains("  parameters (<set name=… value=…/>):\n    tau  Real fixed = 0.5"));
  // Outputs left out, and the String one, which is never a port.
  CHECK_THAT(text, Catch::Contains("  not ports:\n    steps  Integer discrete"));
  CHECK_THAT(text, Catch::Contains("    label  String constant = \"lag\""));
}

TEST_CASE("An FMU that can be instantiated only once per process refuses a second instance",
          "[fmi]") {
  const CompiledModel model = compile_text(
      fmu_diagram(R"(<simulation stop="10" solver="rk4" step="0.001"/>)",
                  "<block type=\"FMU\" name=\"lag\" file=\"" + test_fmu("TestLag3_once") +
                      "\" sample_time=\"0.001\" outputs=\"y\"/>",
                  R"(<block type="Constant" name="u" value="0"/><connect from="u" to="lag.u"/>)"));
  // A second run while the first is running (from its progress report), as a threaded
  // sweep would start one.
  std::string second;
  Simulation first(model);
  first.run(nullptr, [&](double) {
    if (!second.empty()) return;
    try {
      Simulation(model).run(nullptr);
      second = "ran";
    } catch (const SimulationError& e) {
      second = e.what();
    }
  });
  CHECK_THAT(second, Catch::Contains("TestLag3_once.fmu can be instantiated only once per "
                                     "process (canBeInstantiatedOnlyOncePerProcess), and "
                                     "another run has it: sweep it with --jobs 1"));
  // Once the first has ended, a run may make its instance.
  CHECK_NOTHROW(Simulation(model).run(nullptr));
}

TEST_CASE("A co-simulation FMU steps from where it is to each hit, and never past the stop",
          "[fmi]") {
  const std::string lag = "<block type=\"FMU\" name=\"lag\" file=\"" + test_fmu("TestLag2") +
                          "\" sample_time=\"0.1\" outputs=\"y\">";
  const std::string rest = R"(<block type="Constant" name="u" value="0"/>
    <connect from="u" to="lag.u"/><log signal="lag.y" name="y"/>)";
  SECTION("from a start between hits: the first step is the rest of the period") {
    const Table t = run_text(fmu_diagram(R"(<simulation start="0.05" stop="0.5" step="0.01"/>)",
                                         lag + "</block>", rest));
    // x = exp(-(t - 0.05) / 0.5) at each hit 0.1, 0.2, ...
    for (const auto& row : t.rows) {
      if (row[0] < 0.1 - 1e-12) continue;  // before the first hit: not computed yet
      INFO("t = " << row[0]);
      CHECK(std::abs(row[1] - std::exp(-(row[0] - 0.05) / 0.5)) < 1e-12);
    }
  }
  SECTION("the step after the stop time is never taken: a failure there is no failure") {
    const Table t =
        run_text(fmu_diagram(R"(<simulation stop="0.5" step="0.01"/>)",
                             lag + "<set name=\"fail_at\" value=\"0.5\"/></block>", rest));
    CHECK(t.rows.back()[0] == Approx(0.5).margin(1e-15));
  }
}

TEST_CASE("An FMU in an enabled subsystem has its instance, a fresh one at each reset", "[fmi]") {
  for (const char* reset : {"held", "reset"}) {
    INFO(reset);
    // Enabled from t = 0.3: with "reset", the lag starts again from x0 = 1 when enabled.
    const std::string xml =
        fmu_diagram(R"(<simulation stop="1" solver="dopri5" rtol="1e-10" atol="1e-12"/>)",
                    std::string(R"(<block type="Step" name="on" time="0.3"/>
        <subsystem name="s" enable="on" states_when_enabling=")") +
                        reset + R"(">
          <outport name="y"/>
          <block type="FMU" name="lag" file=")" +
                        test_fmu("TestLag3") +
                        R"(" interface="me" outputs="y"/>
          <block type="Constant" name="u" value="0"/>
          <connect from="u" to="lag.u"/><connect from="lag.y" to="y"/>
        </subsystem>)",
                    R"(<log signal="s.y" name="y" every="0.1"/>)");
    const Table t = run_text(xml);
    for (const auto& row : t.rows) {
      if (row[0] < 0.35) continue;
      INFO("t = " << row[0]);
      // Frozen until enabled at 0.3, then x' = -x / 0.5 from x(0.3) = 1 either way (held:
      // the state it had, 1, at t = 0, when the subsystem was first initialized).
      CHECK(std::abs(row[1] - std::exp(-(row[0] - 0.3) / 0.5)) < 1e-8);
    }
  }
}

TEST_CASE("An FMU whose entry name is longer than minizip's buffer is refused", "[fmi]") {
  TempDir dir;
  const std::string fmu = (dir.path / "long.fmu").string();
  write_zip(fmu, std::string(5000, 'a'), "x");
  CHECK_THAT(compile_error(fmu_diagram(
                 kCoSimulation, "<block type=\"FMU\" name=\"f\" file=\"" + fmu + "\"/>", "")),
             Catch::Contains("holds a file name longer than 4095 bytes"));
}
