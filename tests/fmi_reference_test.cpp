// The FMU block against the Modelica Association's Reference-FMUs, which no one here wrote
// (tests/fmi_reference_test.sh builds them from ../shared/reference-fmus and runs these;
// hidden from a plain run, since the FMUs may not be there):
//   co-simulation: each model's shipped *_out.csv (the FMU's own fixed-step run) to 1e-12
//     at the same output times, FMI 2.0 and 3.0;
//   model exchange under dopri5 at rtol 1e-10: Dahlquist against exp(-t), VanDerPol
//     against the same equations as blocks, BouncingBall's bounce times against the closed
//     form, Stair's counter stepping at each second.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "support.h"

using namespace blockflow;
using namespace blockflow::testing;

namespace {

std::string environment(const char* name) {
  const char* value = std::getenv(name);
  if (value == nullptr) FAIL(name << " is not set: run tests/fmi_reference_test.sh");
  return value;
}

std::string fmu(int version, const std::string& model) {
  return environment("BLOCKFLOW_REFERENCE_FMUS") + "/fmi" + std::to_string(version) + "/" + model +
         ".fmu";
}

// A shipped *_out.csv: a header, then rows whose cells hold numbers, Booleans, an array's
// elements separated by spaces, or text (String and Binary columns, left out).
struct Reference {
  std::vector<std::string> header;
  std::vector<std::vector<std::vector<double>>> cells;  // per row, per column
  std::vector<std::vector<double>> rows;                // the kept columns' numbers
};
Reference read_reference(const std::string& model) {
  const std::string path =
      environment("BLOCKFLOW_REFERENCE_SOURCES") + "/" + model + "/" + model + "_out.csv";
  std::ifstream in(path);
  REQUIRE(in);
  Reference r;
  std::string line;
  std::getline(in, line);
  std::istringstream header(line);
  for (std::string cell; std::getline(header, cell, ',');) r.header.push_back(cell);
  while (std::getline(in, line)) {
    std::vector<std::vector<double>> row;
    std::istringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) {
      std::vector<double> numbers;
      std::istringstream words(cell);
      for (std::string w; words >> w;) {
        if (w == "true" || w == "false") {
          numbers.push_back(w == "true" ? 1.0 : 0.0);
          continue;
        }
        char* end = nullptr;
        const double d = std::strtod(w.c_str(), &end);
        if (*end != '\0') break;  // text
        numbers.push_back(d);
      }
      row.push_back(numbers);
    }
    r.cells.push_back(row);
  }
  return r;
}

// The run's rows against the reference's at the same times (to 1e-12 in time: the
// reference's are sums of steps, blockflow's k * step), every number of each row.
void check_against_reference(const Table& run, const Reference& reference, double tolerance) {
  REQUIRE(run.rows.size() == reference.rows.size());
  double worst = 0;
  for (std::size_t i = 0; i < run.rows.size(); ++i) {
    INFO("row " << i + 1);
    REQUIRE(run.rows[i].size() == reference.rows[i].size());
    REQUIRE(std::abs(run.rows[i][0] - reference.rows[i][0]) < 1e-12);
    for (std::size_t c = 1; c < run.rows[i].size(); ++c) {
      worst = std::max(worst, std::abs(run.rows[i][c] - reference.rows[i][c]));
    }
  }
  INFO("the largest difference " << worst);
  CHECK(worst <= tolerance);
}

std::string logs_of(const Reference& r) {
  std::string logs;
  for (std::size_t c = 1; c < r.header.size(); ++c) {
    logs += "<log signal=\"f." + r.header[c] + "\" name=\"" + r.header[c] + "\"/>\n";
  }
  return logs;
}

std::string outputs_of(const Reference& r) {
  std::string names;
  for (std::size_t c = 1; c < r.header.size(); ++c) names += (c > 1 ? "," : "") + r.header[c];
  return names;
}

struct CoSimulationCase {
  const char* model;
  double stop;
  const char* attributes;  // sample_time where the FMU gives none
  const char* inputs;      // blocks driving its inputs, at their start values
};

const CoSimulationCase kCoSimulation[] = {
    {"BouncingBall", 3, "", ""},
    {"Dahlquist", 10, "", ""},
    {"VanDerPol", 20, "", ""},
    {"Stair", 10, "", ""},
    {"Resource", 1, R"(sample_time="1")", ""},
    {"Feedthrough", 2, R"(sample_time="0.1")", "feedthrough"},
    {"StateSpace", 10, R"(sample_time="1")", "statespace"},
};

std::string input_blocks(const std::string& which, int version) {
  if (which == "statespace") {
    return R"(<block type="Constant" name="u" value="1, 2, 3"/><connect from="u" to="f.u"/>)";
  }
  if (which != "feedthrough") return "";
  // Every number input at its start value: 0, but Enumeration's 1.
  std::string inputs = R"(<block type="Constant" name="zero" value="0"/>
                          <block type="Constant" name="one" value="1"/>)";
  std::vector<std::string> names = {"Float64_continuous_input", "Float64_discrete_input",
                                    "Int32_input", "Boolean_input"};
  if (version == 3) {
    names.insert(names.end(),
                 {"Float32_continuous_input", "Float32_discrete_input", "Int8_input", "UInt8_input",
                  "Int16_input", "UInt16_input", "UInt32_input", "Int64_input", "UInt64_input"});
  }
  for (const std::string& n : names) {
    inputs += "<connect from=\"zero\" to=\"f." + n + "\"/>\n";
  }
  return inputs + R"(<connect from="one" to="f.Enumeration_input"/>)";
}

}  // namespace

TEST_CASE("Reference FMUs in co-simulation give their shipped output", "[.reference-fmus]") {
  for (int version : {2, 3}) {
    for (const CoSimulationCase& c : kCoSimulation) {
      if (version == 2 && std::string(c.model) == "StateSpace") continue;  // FMI 3.0 only
      INFO("FMI " << version << ".0 " << c.model);
      Reference reference = read_reference(c.model);
      // Strings and binaries are not signals: the reference's String and Binary columns
      // are left out of the comparison, and the FMU's output ports, by name.
      std::vector<std::size_t> kept = {0};
      Reference numbers;
      numbers.header = {"time"};
      for (std::size_t col = 1; col < reference.header.size(); ++col) {
        const std::string& name = reference.header[col];
        if (name.find("String") == 0 || name.find("Binary") == 0) continue;
        if (version == 2 &&
            (name.find("Float32") == 0 || name.find("Int8") == 0 || name.find("UInt") == 0 ||
             name.find("Int16") == 0 || name.find("Int64") == 0)) {
          continue;
        }
        kept.push_back(col);
        numbers.header.push_back(name);
      }
      for (const auto& row : reference.cells) {
        std::vector<double> r;
        for (std::size_t col : kept) r.insert(r.end(), row[col].begin(), row[col].end());
        numbers.rows.push_back(r);
      }
      const std::string xml =
          "<diagram name=\"ref\"><simulation stop=\"" + std::to_string(c.stop) +
          "\" solver=\"rk4\" step=\"0.01\"/>\n<block type=\"FMU\" name=\"f\" file=\"" +
          fmu(version, c.model) + "\" interface=\"cs\" outputs=\"" + outputs_of(numbers) + "\" " +
          c.attributes + "/>\n" + input_blocks(c.inputs, version) + logs_of(numbers) + "</diagram>";
      check_against_reference(run_text(xml), numbers, 1e-12);
    }
  }
}

TEST_CASE("Reference FMUs in model exchange agree with closed forms", "[.reference-fmus]") {
  const std::string simulation =
      R"(<simulation stop="STOP" solver="dopri5" rtol="1e-10" atol="1e-12"/>)";
  auto diagram_of = [&](int version, const std::string& model, const std::string& stop,
                        const std::string& body) {
    std::string s = simulation;
    s.replace(s.find("STOP"), 4, stop);
    return "<diagram name=\"me\">" + s + "<block type=\"FMU\" name=\"f\" file=\"" +
           fmu(version, model) + "\" interface=\"me\"/>\n" + body + "</diagram>";
  };
  for (int version : {2, 3}) {
    INFO("FMI " << version << ".0");
    SECTION("Dahlquist gives exp(-t) to 1e-9") {
      const Table t =
          run_text(diagram_of(version, "Dahlquist", "10", R"(<log signal="f.x" every="0.1"/>)"));
      REQUIRE(t.rows.size() == 101);
      double worst = 0;
      for (const auto& row : t.rows) worst = std::max(worst, std::abs(row[1] - std::exp(-row[0])));
      CHECK(worst < 1e-9);
    }
    SECTION("VanDerPol agrees with its equations as blocks to 1e-8") {
      // x0' = x1, x1' = mu (1 - x0^2) x1 - x0, mu = 1, from (2, 0).
      const Table fmu_run = run_text(
          diagram_of(version, "VanDerPol", "20",
                     R"(<log signal="f.x0" every="0.5"/><log signal="f.x1" every="0.5"/>)"));
      const Table blocks_run = run_text(R"(<diagram name="vdp">
        <simulation stop="20" solver="dopri5" rtol="1e-10" atol="1e-12"/>
        <block type="ODE" name="f" states="2" initial="2, 0"
               derivatives="x2; (1 - x1^2) * x2 - x1"/>
        <block type="Demux" name="x" outputs="2"/>
        <connect from="f" to="x"/>
        <log signal="x.1" name="x0" every="0.5"/><log signal="x.2" name="x1" every="0.5"/>
      </diagram>)");
      CHECK(max_difference(fmu_run.column("f.x0"), blocks_run.column("x0")) < 1e-8);
      CHECK(max_difference(fmu_run.column("f.x1"), blocks_run.column("x1")) < 1e-8);
    }
    SECTION("BouncingBall bounces when the closed form says, to 1e-8") {
      const Table t = run_text(
          diagram_of(version, "BouncingBall", "2.5", R"(<log signal="f.h"/><log signal="f.v"/>)"));
      // Dropped from h = 1 at rest, g = 9.81, e = 0.7.
      const std::vector<double> expected = bounce_times(1, 9.81, 0.7, 6);
      // A bounce: two rows at one time, v negative then positive.
      std::vector<double> bounces;
      const auto times = t.column("time");
      const auto speeds = t.column("f.v");
      for (std::size_t i = 1; i < times.size(); ++i) {
        if (times[i] == times[i - 1] && speeds[i - 1] < 0 && speeds[i] > 0) {
          bounces.push_back(times[i]);
        }
      }
      REQUIRE(bounces.size() >= expected.size());
      for (std::size_t k = 0; k < expected.size(); ++k) {
        INFO("bounce " << k + 1);
        CHECK(std::abs(bounces[k] - expected[k]) < 1e-8);
      }
    }
    SECTION("Stair's counter steps at each second, under any solver") {
      // Stair has no state: its time events end the steps, each stepped to exactly, under
      // dopri5 and under rk4 on a grid that misses the seconds (0.012).
      for (const char* solver : {"dopri5", "rk4"}) {
        INFO(solver);
        std::string xml = diagram_of(version, "Stair", "9.5", R"(<log signal="f.counter"/>)");
        xml.replace(xml.find("dopri5"), 6, std::string(solver) + "\" step=\"0.012");
        const Table t = run_text(xml);
        std::vector<double> steps;
        for (std::size_t i = 1; i < t.rows.size(); ++i) {
          const double time = t.rows[i][0], counter = t.rows[i][1];
          INFO("t = " << time);
          if (counter != t.rows[i - 1][1]) steps.push_back(time);
          // Every row but the first of an event's two shows the count since the start.
          const bool before_event = i + 1 < t.rows.size() && t.rows[i + 1][0] == time;
          if (!before_event) CHECK(counter == std::floor(time) + 1);
        }
        REQUIRE(steps.size() == 9);  // at 1, ..., 9, where it asks to terminate
        for (std::size_t k = 0; k < steps.size(); ++k) CHECK(steps[k] == k + 1.0);
      }
    }
  }
}

TEST_CASE("The StateSpace FMU in a loop of blocks agrees with the same plant as blocks",
          "[.reference-fmus]") {
  // x' = A x + B u, y = C x + D u with A = B = C = D = I (n = 3, the FMU's defaults; its x
  // starts at 0), fed back through u = r + 2 y: an algebraic loop through the FMU's direct
  // feedthrough, solved by Newton's method. u = -(r + 2 x), so x' = -x - r and
  // y = -x - r = -r exp(-t).
  const std::string loop = R"(<block type="Constant" name="r" value="1, 2, 3"/>
    <block type="Gain" name="k" gain="2"/><block type="Sum" name="s" signs="++"/>
    <connect from="plant.y" to="k"/><connect from="r" to="s.1"/><connect from="k" to="s.2"/>
    <connect from="s" to="plant.u"/>
    <log signal="plant.y" name="y" every="0.25"/>)";
  const std::string simulation =
      R"(<simulation stop="3" solver="dopri5" rtol="1e-10" atol="1e-12"/>)";
  const Table fmu_run =
      run_text("<diagram name=\"ss\">" + simulation + "<block type=\"FMU\" name=\"plant\" file=\"" +
               fmu(3, "StateSpace") + "\" interface=\"me\"/>" + loop + "</diagram>");
  const Table blocks_run = run_text(
      "<diagram name=\"ss\">" + simulation +
      R"(<block type="StateSpace" name="plant" A="[1 0 0; 0 1 0; 0 0 1]" B="[1 0 0; 0 1 0; 0 0 1]"
             C="[1 0 0; 0 1 0; 0 0 1]" D="[1 0 0; 0 1 0; 0 0 1]"/>)" +
      loop + "</diagram>");
  REQUIRE(fmu_run.rows.size() == 13);
  for (const auto& row : fmu_run.rows) {
    for (int i = 0; i < 3; ++i) CHECK(std::abs(row[1 + i] + (i + 1) * std::exp(-row[0])) < 1e-9);
  }
  REQUIRE(blocks_run.rows.size() == fmu_run.rows.size());
  for (std::size_t r = 0; r < fmu_run.rows.size(); ++r) {
    CHECK(max_difference(fmu_run.rows[r], blocks_run.rows[r]) < 1e-9);
  }
}

TEST_CASE("A model-exchange FMU that asks to terminate ends the run there", "[.reference-fmus]") {
  for (int version : {2, 3}) {
    INFO("FMI " << version << ".0");
    // Stair counts to 10 at its time events, one a second, and then asks to terminate.
    const Table t = run_text(
        "<diagram name=\"stair\"><simulation stop=\"20\" solver=\"dopri5\"/>"
        "<block type=\"FMU\" name=\"f\" file=\"" +
        fmu(version, "Stair") + "\" interface=\"me\"/><log signal=\"f.counter\"/></diagram>");
    CHECK(t.summary.end_time == Approx(9).margin(1e-9));
    CHECK(t.rows.back()[1] == 10);
  }
  // And an input that model exchange could set only at events is refused, for now.
  CHECK_THAT(compile_error("<diagram name=\"ft\"><block type=\"FMU\" name=\"f\" file=\"" +
                           fmu(2, "Feedthrough") + "\" interface=\"me\"/></diagram>"),
             Catch::Contains("input 'Float64_discrete_input' is a discrete Real, which model "
                             "exchange sets only at events"));
}
