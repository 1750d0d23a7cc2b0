// FromFile (blocks/from_file.h): ports and widths, no feedthrough (no inputs), outputs at
// given times for each interpolation and extrapolation, the file's and the parameters'
// errors pinned as text, and runs against exact answers: a piecewise-linear file and a zoh
// file integrated by dopri5, every time of the file landed on; a blockflow log played back.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "from_file.h"
#include "support.h"

using namespace blockflow;
using namespace blockflow::testing;

namespace {

namespace fs = std::filesystem;

const std::string kPwl = source_path("tests/data/from_file_pwl.csv");
const std::string kSteps = source_path("tests/data/from_file_steps.csv");

// tests/data/from_file_pwl.csv, by hand: u and v at the file's times (a jump at 2.5).
const std::vector<double> kPwlTimes = {0, 1, 1.5, 2.5, 2.5, 4};
const std::vector<double> kPwlU = {0, 2, -1, 1, 4, 4};
const std::vector<double> kPwlV = {1, 1, 3, 3, 0, 2};
// tests/data/from_file_steps.csv: a jump at 1 by two rows at that time.
const std::vector<double> kStepTimes = {0.5, 1, 1, 2.25, 3};
const std::vector<double> kStepLevels = {1, 3, -2, 0.5, 0.5};

// A directory of its own for one test case (ctest runs the cases in parallel), removed after.
class TempDir {
 public:
  explicit TempDir(const std::string& name)
      : path_(fs::temp_directory_path() /
              ("blockflow_from_file_" + name + "_" + std::to_string(::getpid()))) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  // Writes `text` to `name` in the directory; returns its path.
  std::string write(const std::string& name, const std::string& text) const {
    const fs::path file = path_ / name;
    fs::create_directories(file.parent_path());
    std::ofstream(file, std::ios::binary) << text;
    return file.string();
  }
  std::string path(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

std::string from_file(const std::string& file, const std::string& column,
                      const std::string& more = "") {
  return R"(<block type="FromFile" name="f" file=")" + file + R"(" column=")" + column + "\" " +
         more + "/>";
}

std::string error_of(const std::string& block) {
  return compile_error(diagram(block));
}

// --- By hand: a scan over the rows, not the block's search -----------------------------------

// The value at t of rows (times, values) at a major step: zoh the last row at or before t,
// linear along the segment [t_j, t_j+1) holding t; outside, the extrapolation.
double hand_value(const std::vector<double>& times, const std::vector<double>& values, double t,
                  bool linear, const std::string& extrapolation) {
  const std::size_t n = times.size();
  if (t < times[0] || t >= times[n - 1]) {
    if (extrapolation == "zero") return 0;
    return t < times[0] ? values[0] : values[n - 1];
  }
  std::size_t j = 0;
  while (times[j + 1] <= t) ++j;  // the last row at or before t
  if (!linear) return values[j];
  return values[j] + (values[j + 1] - values[j]) * (t - times[j]) / (times[j + 1] - times[j]);
}

// The integral of the same from `start` to t, exactly: a trapezoid (linear) or a rectangle
// (zoh) per segment, the extrapolation a rectangle before the first time and after the last.
double hand_integral(const std::vector<double>& times, const std::vector<double>& values,
                     double start, double t, bool linear, const std::string& extrapolation) {
  const std::size_t n = times.size();
  const double before = extrapolation == "zero" ? 0 : values[0];
  const double after = extrapolation == "zero" ? 0 : values[n - 1];
  double sum = before * (std::min(t, times[0]) - start);
  for (std::size_t j = 0; j + 1 < n && times[j] < t; ++j) {
    const double h = std::min(t, times[j + 1]) - times[j];
    if (h == 0) continue;  // two rows at one time: a jump
    const double slope = linear ? (values[j + 1] - values[j]) / (times[j + 1] - times[j]) : 0;
    sum += (values[j] + slope * h / 2) * h;
  }
  if (t > times[n - 1]) sum += after * (t - times[n - 1]);
  return sum;
}

double worst_error(const Table& run, const std::string& column,
                   const std::function<double(double)>& exact) {
  double worst = 0;
  const std::vector<double> time = run.times(), values = run.column(column);
  for (std::size_t i = 0; i < time.size(); ++i) {
    worst = std::max(worst, std::abs(values[i] - exact(time[i])));
  }
  return worst;
}

// The run's row at t or just past it (the engine ends a step where a crossing's sign has
// changed): its index, or the row count when there is none within 1e-14.
std::size_t row_at(const Table& run, double t) {
  const std::vector<double> rows = run.times();
  const auto row = std::lower_bound(rows.begin(), rows.end(), t);
  if (row == rows.end() || *row - t > 1e-14) return rows.size();
  return static_cast<std::size_t>(row - rows.begin());
}

// Whether the run has a row at each of `times` after its start: steps that ended there.
bool lands_on(const Table& run, const std::vector<double>& times) {
  for (double t : times) {
    if (t > run.times().front() && row_at(run, t) == run.times().size()) return false;
  }
  return true;
}

}  // namespace

TEST_CASE("FromFile: ports and widths and no inputs with one crossing and one mode",
          "[blocks][from_file]") {
  const auto block = make_builtin_block("FromFile", {{"file", kPwl}, {"column", "v, u"}});
  CHECK(block->inputs().empty());  // no feedthrough: nothing to feed through
  REQUIRE(block->outputs().size() == 1);
  CHECK(block->outputs()[0].name == "y");
  CHECK(block->outputs()[0].width == 2);  // the columns named, in that order
  CHECK(block->sample_time().is_continuous());
  std::vector<int> in, out{block->outputs()[0].width};
  block->infer_output_widths(in, out);
  CHECK(out[0] == 2);
  Configuration config(in, out);
  block->configure(config);
  CHECK(config.mode_count() == 1);  // the segment, held through a step
  CHECK(config.zero_crossing_count() == 1);
  CHECK(config.continuous_state_size() == 0);
  CHECK(dynamic_cast<const blocks::FromFile&>(*block).times() == kPwlTimes);

  const auto one = make_builtin_block("FromFile", {{"file", kSteps}, {"column", "level"}});
  CHECK(one->outputs()[0].width == 1);
}

TEST_CASE("FromFile: outputs at given times for each interpolation and extrapolation",
          "[blocks][from_file]") {
  // Major steps, as a log sees them: at a time of the file the segment after it (past the
  // jump at 2.5: u = 4, v = 0), from the last time on the extrapolation.
  const std::vector<double> at = {-1, 0, 0.25, 1, 1.2, 1.5, 2, 2.5, 3.25, 4, 4.5, 100};
  for (const char* interpolation : {"linear", "zoh"}) {
    for (const char* extrapolation : {"hold", "zero"}) {
      INFO(interpolation << ", " << extrapolation);
      const auto block = make_builtin_block("FromFile", {{"file", kPwl},
                                                         {"column", "u, v"},
                                                         {"interpolation", interpolation},
                                                         {"extrapolation", extrapolation}});
      BlockHarness h(*block, {});
      const bool linear = std::string(interpolation) == "linear";
      for (double t : at) {
        INFO("t = " << t);
        h.output(t);
        CHECK(h.value(0, 0) ==
              Approx(hand_value(kPwlTimes, kPwlU, t, linear, extrapolation)).margin(1e-15));
        CHECK(h.value(0, 1) ==
              Approx(hand_value(kPwlTimes, kPwlV, t, linear, extrapolation)).margin(1e-15));
      }
    }
  }
  // Spot values a reader can check against the file.
  const auto linear = make_builtin_block("FromFile", {{"file", kPwl}, {"column", "u, v"}});
  BlockHarness h(*linear, {});
  h.output(1.25);  // halfway from (2, 1) at 1 to (-1, 3) at 1.5
  CHECK(h.value(0, 0) == 0.5);
  CHECK(h.value(0, 1) == 2);
  h.output(2.5);  // the later of the two rows at 2.5
  CHECK(h.value(0, 0) == 4);
  CHECK(h.value(0, 1) == 0);
  const auto zoh = make_builtin_block(
      "FromFile",
      {{"file", kSteps}, {"column", "level"}, {"interpolation", "ZOH"}, {"extrapolation", "zero"}});
  BlockHarness z(*zoh, {});
  for (const auto& [t, level] : std::vector<std::pair<double, double>>{
           {0.25, 0}, {0.5, 1}, {0.99, 1}, {1, -2}, {2.25, 0.5}, {2.9, 0.5}, {3, 0}, {7, 0}}) {
    INFO("t = " << t);
    z.output(t);
    CHECK(z.value(0) == level);
  }
  // extrapolation error: the last time is in range, a major step past it or before the
  // first time is not.
  const auto strict = make_builtin_block(
      "FromFile", {{"file", kSteps}, {"column", "level"}, {"extrapolation", "error"}});
  BlockHarness e(*strict, {});
  e.output(3);
  CHECK(e.value(0) == 0.5);
  CHECK_THROWS_WITH(e.output(3.5),
                    "past the file's last time, 3 (extrapolation=\"error\"; \"hold\" or \"zero\" "
                    "would go on)");
  CHECK_THROWS_WITH(e.output(0.25),
                    "before the file's first time, 0.5 (extrapolation=\"error\"; \"hold\" or "
                    "\"zero\" would go on)");
}

TEST_CASE("FromFile: parameter and file errors", "[blocks][from_file]") {
  const TempDir dir("errors");
  const std::string prefix = "test.xml:3: error: block 'f' (FromFile): ";
  const auto file_error = [&](const std::string& text, const std::string& column = "u") {
    return error_of(from_file(dir.write("bad.csv", text), column));
  };
  const std::string bad = dir.path("bad.csv");

  CHECK(error_of(from_file(dir.path("missing.csv"), "u")) ==
        prefix + "cannot read the CSV file '" + dir.path("missing.csv") + "': no such file");
  CHECK(error_of(from_file(dir.path(""), "u")).find("': it is a directory") != std::string::npos);
  CHECK(error_of(from_file("", "u")) == prefix + "file is empty: name a CSV file");
  CHECK(error_of(R"(<block type="FromFile" name="f" column="u"/>)") ==
        "test.xml:3: error: block 'f' (FromFile) needs the parameter 'file' (the CSV file, "
        "relative to the diagram's directory; read once, when the diagram compiles; rows with "
        "equal times make a jump)");
  // The diagrams' cap, on a sparse file that costs no disk.
  {
    const std::string huge = dir.write("huge.csv", "time,u\n");
    fs::resize_file(huge, (std::uintmax_t{64} << 20) + 1);
    CHECK(error_of(from_file(huge, "u")) ==
          prefix + "cannot read the CSV file '" + huge +
              "': it is larger than 64 MiB (the cap on a diagram and the files it reads)");
  }

  // The header and the columns.
  CHECK(file_error("") == prefix + "the CSV file '" + bad +
                              "' is empty; it needs a header 'time,NAME,...' (as blockflow "
                              "writes its logs)");
  CHECK(file_error("0,1\n1,2\n") == prefix + "the CSV file '" + bad +
                                        "' has no header: its first line is numbers; it needs a "
                                        "header 'time,NAME,...' (as blockflow writes its logs)");
  CHECK(file_error("time,speed,angle\n0,1,2\n", "sped") ==
        prefix + "the CSV file '" + bad +
            "' has no column 'sped'; did you mean 'speed'? (columns: speed, angle)");
  CHECK(file_error("time,speed,angle\n0,1,2\n", "speed, torque") ==
        prefix + "the CSV file '" + bad + "' has no column 'torque' (columns: speed, angle)");
  CHECK(file_error("time,u,u\n0,1,2\n") ==
        prefix + "the CSV file '" + bad + "' has two columns named 'u' (columns 2 and 3)");
  CHECK(file_error("time,u\n") ==
        prefix + "the CSV file '" + bad + "' has no rows, only its header");
  CHECK(file_error("time,u,d\n0,,1\n1,,2\n") ==
        prefix + "the CSV file '" + bad +
            "' has no rows with values in the columns asked for, only its header");

  // A bad row: at the CSV file's line, saying whose file it is.
  const std::string whose = " (read by block 'f' (FromFile) at test.xml:3)";
  CHECK(file_error("time,u\n0,1\n1,abc\n") ==
        bad + ":3: error: 'abc' in column 'u' is not a number" + whose);
  CHECK(file_error("time,u\n0,1\nx,2\n") ==
        bad + ":3: error: 'x' in the time is not a number" + whose);
  CHECK(file_error("time,u\n0,1\n1,2,3\n") ==
        bad + ":3: error: the row has 3 cells, but the header has 2" + whose);
  CHECK(file_error("time,u\n0,1\n1\n") ==
        bad + ":3: error: the row has 1 cell, but the header has 2" + whose);
  CHECK(
      file_error("time,u\n0,1\n2,2\n1,3\n") ==
      bad +
          ":4: error: the time 1 is before the previous row's 2: the times must not decrease (two "
          "rows at one time make a jump)" +
          whose);
  CHECK(file_error("time,u\n0,1e400\n") ==
        bad + ":2: error: '1e400' in column 'u' is not within a double's range" + whose);
  CHECK(file_error("time,u\n\n\n") ==
        prefix + "the CSV file '" + bad + "' has no rows, only its header");
  CHECK(file_error("time,u\n0,1\n", "time") ==
        prefix + "column 'time' of the CSV file '" + bad +
            "' is its time, not a signal to play back (columns: u)");
  CHECK(file_error("time,u\n0,nan\n") ==
        bad + ":2: error: 'nan' in column 'u' is not finite" + whose);
  CHECK(file_error("time,u\ninf,1\n") ==
        bad + ":2: error: 'inf' in the time is not finite" + whose);
  CHECK(file_error("time,u\n0,1\n,2\n") == bad + ":3: error: the time is empty" + whose);
  CHECK(file_error("time,u,v\n0,1,2\n1,,3\n", "u, v") ==
        bad +
            ":3: error: column 'u' is empty but column 'v' is not (signals logged at different "
            "rates): "
            "read them with a FromFile each" +
            whose);

  // The choices.
  CHECK(error_of(from_file(kPwl, "u", R"(interpolation="cubic")")) ==
        prefix + "interpolation must be 'linear' or 'zoh', not 'cubic'");
  CHECK(error_of(from_file(kPwl, "u", R"(interpolation="zho")")) ==
        prefix + "interpolation must be 'linear' or 'zoh', not 'zho'; did you mean 'zoh'?");
  CHECK(error_of(from_file(kPwl, "u", R"(extrapolation="clip")")) ==
        prefix + "extrapolation must be 'hold', 'zero' or 'error', not 'clip'");
  CHECK(error_of(from_file(kPwl, "u", R"(extrapolation="eror")")) ==
        prefix +
            "extrapolation must be 'hold', 'zero' or 'error', not 'eror'; did you mean "
            "'error'?");
  CHECK(error_of(from_file(kPwl, "u,,v")) ==
        prefix +
            "column names a column of the file, or several separated by commas; 'u,,v' has "
            "an empty name");
}

TEST_CASE("FromFile: a relative file is found from the diagram's directory",
          "[blocks][from_file]") {
  const TempDir dir("relative");
  dir.write("data/input.csv", "time,u\r\n0,1\r\n2,5\r\n");  // CRLF, as a spreadsheet writes
  const std::string xml = dir.write("model.xml", diagram(R"(
    <block type="FromFile" name="f" file="data/input.csv" column="u"/>
    <block type="FromFile" name="g" file="data/missing.csv" column="u"/>
    <log signal="f" name="u"/>)"));
  const std::string error = diagram_error([&] { compile_file(xml); });
  CHECK(error == xml + ":5: error: block 'g' (FromFile): cannot read the CSV file '" +
                     dir.path("data/missing.csv") + "': no such file");

  const std::string ok = dir.write("ok.xml", diagram(R"(
    <block type="FromFile" name="f" file="data/input.csv" column="u"/>
    <log signal="f" name="u"/>)",
                                                     R"(<simulation stop="2" step="0.5"/>)"));
  const Table t = run(compile_file(ok));
  CHECK(t.column("u") == std::vector<double>{1, 2, 3, 4, 5});
}

TEST_CASE("FromFile: a piecewise-linear file integrated by dopri5 lands on every time",
          "[blocks][from_file][zc]") {
  // u and v of tests/data/from_file_pwl.csv: kinks at 1 and 1.5, a jump at 2.5 (two rows),
  // held from 4 on. Between the file's times the integral is a quadratic, which dopri5
  // integrates exactly: a step over a time would be off by a part of the step past it.
  // Measured: 7.1e-15 (u) and 6.2e-15 (v); 3.2e-9 for u with zero_crossings="off".
  const std::string body = R"(
    <block type="FromFile" name="f" file=")" +
                           kPwl + R"(" column="u, v"/>
    <block type="Integrator" name="x"/>
    <connect from="f" to="x"/><log signal="x" name="x"/><log signal="f" name="f"/>)";
  const std::string dopri5 = R"(<simulation stop="5" solver="dopri5" rtol="1e-10" atol="1e-12"/>)";
  const Table on = run_text(diagram(body, dopri5));
  const auto exact = [](const std::vector<double>& values) {
    return [&values](double t) { return hand_integral(kPwlTimes, values, 0, t, true, "hold"); };
  };
  const double error_u = worst_error(on, "x[0]", exact(kPwlU));
  const double error_v = worst_error(on, "x[1]", exact(kPwlV));
  WARN("FromFile linear, dopri5 rtol 1e-10: max |x - exact| = " << error_u << " (u), " << error_v
                                                                << " (v)");
  CHECK(error_u < 1e-12);
  CHECK(error_v < 1e-12);
  // The closed form at the stop: u's area 1 + 0.25 + 0 + 6 + 4, v's 1 + 1 + 3 + 1.5 + 2.
  CHECK(on.column("x[0]").back() == Approx(11.25).epsilon(1e-12));
  CHECK(on.column("x[1]").back() == Approx(8.5).epsilon(1e-12));
  CHECK(on.summary.zero_crossings == 4);  // at 1, 1.5, 2.5 and 4
  CHECK(lands_on(on, kPwlTimes));
  // The log's rows at the file's times are the file's (the later row at the jump).
  const std::vector<double> u = on.column("f[0]");
  CHECK(u[row_at(on, 1.5)] == Approx(-1).margin(1e-13));
  CHECK(u[row_at(on, 2.5)] == Approx(4).margin(1e-13));

  // Without the crossings the step control alone meets the kinks and the jump.
  const Table off = run_text(diagram(
      body,
      R"(<simulation stop="5" solver="dopri5" rtol="1e-10" atol="1e-12" zero_crossings="off"/>)"));
  WARN("... and with zero_crossings=\"off\": " << worst_error(off, "x[0]", exact(kPwlU)));
}

TEST_CASE("FromFile: a zoh file's jumps integrated exactly and zero after its end",
          "[blocks][from_file][zc]") {
  // level of tests/data/from_file_steps.csv held from each row: 0 before 0.5, 1, then -2
  // from 1 (the later of two rows), 0.5 from 2.25, and 0 from 3 on (extrapolation zero).
  // Its integral at 4: 0.5 - 2.5 + 0.375 = -1.625. Measured: 4.1e-15 at worst.
  const std::string body = R"(
    <block type="FromFile" name="f" file=")" +
                           kSteps +
                           R"(" column="level" interpolation="zoh" extrapolation="zero"/>
    <block type="Integrator" name="x"/>
    <connect from="f" to="x"/><log signal="x" name="x"/>)";
  const Table run = run_text(
      diagram(body, R"(<simulation stop="4" solver="dopri5" rtol="1e-10" atol="1e-12"/>)"));
  const double error = worst_error(run, "x", [](double t) {
    return hand_integral(kStepTimes, kStepLevels, 0, t, false, "zero");
  });
  WARN("FromFile zoh, dopri5 rtol 1e-10: max |x - exact| = " << error);
  CHECK(error < 1e-13);
  CHECK(run.column("x").back() == Approx(-1.625).epsilon(1e-13));
  CHECK(run.summary.zero_crossings == 4);  // at 0.5, 1, 2.25 and 3
  CHECK(lands_on(run, kStepTimes));
}

TEST_CASE("FromFile: extrapolation error stops the run naming the block and the time",
          "[blocks][from_file]") {
  const std::string body =
      from_file(kSteps, "level", R"(extrapolation="error")") +
      R"(<block type="Integrator" name="x"/><connect from="f" to="x"/><log signal="x"/>)";
  // The run starts at 0, before the file's first time.
  CHECK(std::string(run_failure(compile_text(diagram(body))).what()) ==
        "test.xml:3: error: block 'f' (FromFile, built-in) threw at t = 0: before the file's "
        "first time, 0.5 (extrapolation=\"error\"; \"hold\" or \"zero\" would go on)");
  const std::string later = R"(<simulation start="1" stop="4" solver="dopri5"/>)";
  const SimulationError failure = run_failure(compile_text(diagram(body, later)));
  CHECK(failure.time() > 3);
  CHECK(std::string(failure.what()).find("block 'f' (FromFile, built-in) threw at t = ") !=
        std::string::npos);
  CHECK(Catch::endsWith(std::string(failure.what()),
                        ": past the file's last time, 3 (extrapolation=\"error\"; \"hold\" or "
                        "\"zero\" would go on)"));
  // Up to the last time itself the run goes on.
  const Table to_end = run_text(diagram(body, R"(<simulation start="1" stop="3" step="0.25"/>)"));
  REQUIRE(!to_end.times().empty());
  CHECK(to_end.times().back() == 3);
}

TEST_CASE("FromFile: a blockflow log played back gives its values at its times",
          "[blocks][from_file]") {
  // A continuous signal logged every step and a held one every 0.3 s (empty cells in
  // between), as `blockflow run -o` writes them.
  const TempDir dir("log");
  const Table logged = run_text(diagram(R"(
    <block type="Sine" name="s" frequency="0.7"/>
    <block type="ZeroOrderHold" name="d" sample_time="0.3"/>
    <connect from="s" to="d"/><log signal="s" name="s"/><log signal="d" name="d" every="0.3"/>)",
                                        R"(<simulation stop="2" step="0.05"/>)"));
  const std::string csv = dir.write("log.csv", logged.csv);
  const Table played =
      run_text(diagram(R"(<block type="FromFile" name="s" file=")" + csv + R"(" column="s"/>
         <block type="FromFile" name="d" file=")" +
                           csv + R"(" column="d" interpolation="zoh"/>
         <log signal="s" name="s"/><log signal="d" name="d"/>)",
                       R"(<simulation stop="2" step="0.05"/>)"));
  REQUIRE(played.times() == logged.times());
  CHECK(played.column("s") == logged.column("s"));  // the shortest round trip: exact
  // d held from the rows that have it (every 0.3 s): the ZeroOrderHold's value at each
  // step, which the Sine's log gives at those rows.
  const std::vector<double> d = logged.column("d"), back = played.column("d");
  REQUIRE(std::isnan(d[1]));  // the log has the empty cells this is about
  double held = 0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (!std::isnan(d[i])) held = d[i];
    INFO("t = " << logged.times()[i]);
    CHECK(back[i] == held);
  }
  CHECK(error_of(from_file(csv, "s, d"))
            .find(csv + ":3: error: column 'd' is empty but column 's' is "
                        "not") != std::string::npos);
}
