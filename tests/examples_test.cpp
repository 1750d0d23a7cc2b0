// The worked examples of examples/models/: each diagram, run as shipped, must give its numbers,
// which are computed here independently of blockflow (closed forms, hand sums), each within a
// tolerance that says where it comes from. Each example broken on purpose (one parameter
// overridden with a plausible mistake) must fail at least one of its checks: a check that
// cannot fail checks nothing.
//
// Adding an example: its diagram in examples/models/ and one entry in examples() below. A
// diagram there without an entry fails "every worked example has an entry".
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>

#include "support.h"

using namespace blockflow;
using namespace blockflow::testing;

namespace {

using Measure = std::function<double(const Table&)>;

struct Check {
  std::string what;
  Measure measured;
  double reference = 0;
  double tolerance = 0;  // the largest |measured - reference| allowed
  std::string why;       // where the tolerance comes from
};

struct Example {
  std::string file;  // under examples/models/
  std::vector<Check> checks;
  ParameterOverride broken;  // a plausible mistake in the diagram: some check must fail
};

// The run's metric `name`.
Measure metric(const std::string& name) {
  return [name](const Table& t) {
    for (const MetricValue& m : t.summary.metrics) {
      if (m.name == name) return m.value;
    }
    throw std::invalid_argument("no metric " + name);
  };
}

// The square of the run's metric `name` (an rms, to compare as a variance).
Measure squared(const std::string& name) {
  return [m = metric(name)](const Table& t) { return m(t) * m(t); };
}

// --- dc_motor_pid -------------------------------------------------------------------------
// The closed loop from the motor's physical equations (not the diagram's polynomial), states
// x = [i, w, z, f]: L i' = v - R i - Kt w, J w' = Kt i - b w, the PID's integrator z' = e and
// derivative filter f' = e - N f, its output v = P e + I z + D N (e - N f), e = r - w.
struct Loop {
  Eigen::Matrix4d A;
  Eigen::Vector4d B;     // of the reference r
  Eigen::RowVector4d C;  // w = C x
  double r = 1;          // the reference after its step
  double t_step = 0.5;
  double t_stop = 5.5;
};

Loop motor_loop() {
  const double J = 0.01, b = 0.1, Kt = 0.01, R = 1, L = 0.5;
  const double P = 100, I = 200, D = 10, N = 100;
  Loop loop;
  loop.A << -R / L, (-Kt - (P + D * N)) / L, I / L, -D * N * N / L,  //
      Kt / J, -b / J, 0, 0,                                          //
      0, -1, 0, 0,                                                   //
      0, -1, 0, -N;
  loop.B << (P + D * N) / L, 0, 1, 1;
  loop.C << 0, 1, 0, 0;
  return loop;
}

// The steady state, and x(t_step + s) - x_inf = e^(A s) (x(t_step) - x_inf), x(t_step) = 0.
Eigen::Vector4d steady_state(const Loop& loop) {
  return -loop.A.partialPivLu().solve(loop.B * loop.r);
}

double motor_speed_after(double s) {
  const Loop loop = motor_loop();
  const Eigen::Vector4d x_inf = steady_state(loop);
  const Eigen::Matrix4d transition = (loop.A * s).exp();
  return loop.C * (x_inf - transition * x_inf);
}

// The integral of e^2 = (C (x - x_inf))^2 from the step to the end: with A'P + PA = -C'C,
// the integral over [0, T] of e^(A's) C'C e^(As) is P - e^(A'T) P e^(AT).
double motor_ise() {
  const Loop loop = motor_loop();
  const Eigen::Vector4d x0 = -steady_state(loop);
  const Eigen::Matrix4d A = loop.A;
  const Eigen::Matrix4d Q = loop.C.transpose() * loop.C;
  // A'P + PA = -Q, column-major vec(P): P(i, j) is unknown i + 4 j.
  Eigen::Matrix<double, 16, 16> M = Eigen::Matrix<double, 16, 16>::Zero();
  Eigen::Matrix<double, 16, 1> rhs;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      for (int k = 0; k < 4; ++k) {
        M(i + 4 * j, k + 4 * j) += A(k, i);  // (A'P)(i, j) = sum_k A(k, i) P(k, j)
        M(i + 4 * j, i + 4 * k) += A(k, j);  // (PA)(i, j) = sum_k P(i, k) A(k, j)
      }
      rhs(i + 4 * j) = -Q(i, j);
    }
  }
  const Eigen::Matrix<double, 16, 1> p = M.fullPivLu().solve(rhs);
  const Eigen::Matrix4d Pm = Eigen::Map<const Eigen::Matrix4d>(p.data());
  const Eigen::Matrix4d E = (A * (loop.t_stop - loop.t_step)).exp();
  return x0.dot((Pm - E.transpose() * Pm * E) * x0);
}

Example dc_motor_pid() {
  const Loop loop = motor_loop();
  const double solver = 1e-9;
  const std::string why =
      "dopri5 at rtol 1e-10 and atol 1e-12 controls each step's error; the global error of "
      "this stable, smooth loop (signals of order 1) stays a small multiple of it: 1e-9";
  return {
      "dc_motor_pid.xml",
      {{"w 0.2 s after the step [rad/s]", metric("w_probe"), motor_speed_after(0.2), solver, why},
       {"w at the end [rad/s]", metric("w_final"), motor_speed_after(loop.t_stop - loop.t_step),
        solver, why},
       {"ise [(rad/s)^2 s]", metric("ise"), motor_ise(), solver,
        why + " (the metric integrates the dense output by Boole's rule, order 6)"}},
      {"Kt", "0.011"}};  // the torque constant 10 % off
}

// --- thermostat ---------------------------------------------------------------------------
// C T' = P_h u - (T - T_a)/R_th: each phase is an exponential of time constant tau = R_th C,
// taking tau ln((T_inf - T1)/(T_inf - T2)) from T1 to T2 toward T_inf.
struct Room {
  double tau = 5e-3 * 2e5;
  double T_a = 5, T_on = 5 + 4000 * 5e-3;  // where the room tends to with the heater off, on
  double T_low = 20 - 0.5, T_high = 20 + 0.5;
  double stop = 3000;

  static double phase(double tau, double T_inf, double T1, double T2) {
    return tau * std::log((T_inf - T1) / (T_inf - T2));
  }
  double first_off() const { return phase(tau, T_on, T_a, T_high); }
  double period() const { return phase(tau, T_a, T_high, T_low) + phase(tau, T_on, T_low, T_high); }
};

// The times at which the logged heater switches off: the first row at 0 after rows at 1.
// The Relay's switch is a zero crossing, and the step ends just past it.
std::vector<double> switch_offs(const Table& t) {
  const std::vector<double> time = t.times(), heater = t.column("heater");
  std::vector<double> offs;
  for (std::size_t k = 1; k < heater.size(); ++k) {
    if (heater[k - 1] == 1 && heater[k] == 0) offs.push_back(time[k]);
  }
  return offs;
}

Example thermostat() {
  const Room room;
  const std::string timing =
      "the switch times are located zero crossings (to a few ulps), as accurate as the "
      "temperature: its error, at most about 1e-8 K at rtol 1e-10 (20 degC times rtol, a few "
      "times over), over the slowest slope at a switch (4.5e-3 K/s) is 2e-6 s: 1e-5 s";
  // The cycle whose period is farthest from the closed form's.
  const double period = room.period();
  const Measure worst_period = [period](const Table& t) {
    const std::vector<double> offs = switch_offs(t);
    if (offs.size() < 2) return 0.0;
    double worst = offs[1] - offs[0];
    for (std::size_t k = 1; k + 1 < offs.size(); ++k) {
      const double p = offs[k + 1] - offs[k];
      if (std::abs(p - period) > std::abs(worst - period)) worst = p;
    }
    return worst;
  };
  // As many switch-offs as fit before the stop: the limit cycle is kept, none lost or added.
  const double cycles = std::floor((room.stop - room.first_off()) / period) + 1;
  return {"thermostat.xml",
          {{"first switch-off [s]", metric("first_off"), room.first_off(), 1e-5, timing},
           {"first switch-off from the CSV [s]",
            [](const Table& t) {
              const std::vector<double> offs = switch_offs(t);
              return offs.empty() ? 0.0 : offs[0];
            },
            room.first_off(), 1e-5, timing},
           {"limit-cycle period, the worst cycle [s]", worst_period, period, 1e-5, timing},
           {"switch-offs in the run",
            [](const Table& t) { return static_cast<double>(switch_offs(t).size()); }, cycles, 0,
            "a count"},
           {"highest temperature [degC]", metric("T_high"), room.T_high, 1e-8,
            "the relay's threshold, where the crossing is located: the temperature's error at "
            "rtol 1e-10, at most about 1e-8 K"},
           {"lowest temperature in the cycle [degC]", metric("T_low"), room.T_low, 1e-8,
            "as the highest"}},
          {"P_h", "3800"}};  // the heater 5 % weaker
}

// --- lookup_actuator ----------------------------------------------------------------------
// The valve's table, copied by hand from the diagram: flow per unit against opening.
const std::vector<double> kOpening = {0, 0.1, 0.2, 0.4, 0.6, 0.8, 1};
const std::vector<double> kFlow = {0, 0.03, 0.044, 0.096, 0.21, 0.46, 1};

double valve(double x) {
  if (x <= kOpening.front()) return kFlow.front();
  for (std::size_t k = 1; k < kOpening.size(); ++k) {
    if (x <= kOpening[k]) {
      const double f = (x - kOpening[k - 1]) / (kOpening[k] - kOpening[k - 1]);
      return kFlow[k - 1] + f * (kFlow[k] - kFlow[k - 1]);
    }
  }
  return kFlow.back();
}

// The area under the table over [0, 1]: the trapezoid rule, exact for a piecewise-linear curve.
double valve_area() {
  double area = 0;
  for (std::size_t k = 1; k < kOpening.size(); ++k) {
    area += (kOpening[k] - kOpening[k - 1]) * (kFlow[k] + kFlow[k - 1]) / 2;
  }
  return area;
}

Example lookup_actuator() {
  const double q_max = 0.02, T_stroke = 10, T_full = 2;
  const std::string exact =
      "the flow is piecewise linear in t and its kinks are located zero crossings: dopri5 "
      "integrates each piece exactly, to rounding (1e-15 relative); 1e-12 leaves a margin";
  return {
      "lookup_actuator.xml",
      {{"flow at x = 0.65 [m^3/s]", metric("q_probe"), q_max * valve(0.65), 1e-12 * q_max, exact},
       {"mean flow over the stroke [m^3/s]", metric("q_mean"), q_max * valve_area(), 1e-12 * q_max,
        exact + " (the mean: Boole's rule on each step, exact for it)"},
       {"volume at the end [m^3]", metric("volume"), q_max * (T_stroke * valve_area() + T_full),
        1e-12 * q_max * (T_stroke + T_full), exact}},
      {"flow_pu", "[0 0.03 0.044 0.096 0.21 0.48 1]"}};  // one entry of the table mistyped
}

// --- noisy_measurement --------------------------------------------------------------------
Example noisy_measurement() {
  const double c = 2, sigma2 = 0.01, Ts = 1e-3, tau = 0.01, T_avg = 1000;
  const double a = std::exp(-Ts / tau);
  const double N = T_avg / Ts;  // samples averaged
  const double var_y = sigma2 * (1 - a) / (1 + a);
  // Standard deviations of the estimates (y - c an AR(1) of coefficient a, autocorrelation
  // a^|j|): the mean of N samples, sqrt(var_y sum_j a^|j| / N) = sqrt(sigma2 / N); the mean
  // of N squares, var_y sqrt(2 sum_j a^2|j| / N); of N independent squares, sigma2 sqrt(2/N).
  const double sd_mean = std::sqrt(var_y * (1 + a) / (1 - a) / N);
  const double sd_var = var_y * std::sqrt(2 * (1 + a * a) / (1 - a * a) / N);
  const double sd_noise = sigma2 * std::sqrt(2 / N);
  const std::string bound =
      "4 standard deviations of the estimate (a seed's chance of failing a correct model: "
      "6e-5); the metric is the exact sum over the held samples, so the bound is the whole "
      "error";
  return {
      "noisy_measurement.xml",
      {{"mean of the filtered signal [V]", metric("mean_y"), c, 4 * sd_mean, bound},
       {"variance of the filtered signal [V^2]", squared("rms_error"), var_y, 4 * sd_var, bound},
       {"variance of the noise [V^2]", squared("rms_noise"), sigma2, 4 * sd_noise, bound}},
      {"tau", "0.012"}};  // the filter's time constant 20 % off: 17 % less noise through
}

// --- fopdt_p_control ---------------------------------------------------------------------
// y' = (K u(t - theta) - y) / tau, u = Kp (1 - y), u(t < 0) = 0, by the method of steps
// (the diagram's comment derives it), to t = 3 theta.
double fopdt_output(double t) {
  const double K = 2, tau = 5, theta = 2, Kp = 0.4, g = K * Kp;
  if (t <= theta) return 0;
  if (t <= 2 * theta) return g * (1 - std::exp(-(t - theta) / tau));
  const double s = t - 2 * theta, a = g * (1 - g), b = g * g;
  const double y2 = g * (1 - std::exp(-theta / tau));
  return a + (b / tau) * s * std::exp(-s / tau) + (y2 - a) * std::exp(-s / tau);
}

Example fopdt_p_control() {
  const std::string why =
      "dopri5 at rtol 1e-10 on a loop of order 1, plus the delay's cubic through the history "
      "between steps (its error ~ h^4 |y''''|, about 1e-10 at these steps): 1e-8";
  return {"fopdt_p_control.xml",
          {{"y at 1.5 theta", metric("y_probe"), fopdt_output(3), 1e-8, why},
           {"y at 3 theta", metric("y_end"), fopdt_output(6), 1e-8, why}},
          {"theta", "2.2"}};  // the dead time 10 % off
}

// --- measured_voltage --------------------------------------------------------------------
// The speed and the angle of w' = (K u - w) / tau, u the CSV's samples joined by straight
// lines, piece by piece in closed form (the diagram's comment); the CSV read here by hand.
std::pair<double, double> motor_on_recorded_voltage() {
  const double K = 10, tau = 0.8;
  std::ifstream in(source_path("examples/models/data/bench_voltage.csv"));
  std::string line;
  std::getline(in, line);  // the header
  std::vector<double> t, u;
  while (std::getline(in, line)) {
    const std::size_t comma = line.find(',');
    t.push_back(std::stod(line.substr(0, comma)));
    u.push_back(std::stod(line.substr(comma + 1)));
  }
  double w = 0, angle = 0;
  for (std::size_t i = 0; i + 1 < t.size(); ++i) {
    const double s = t[i + 1] - t[i], m = (u[i + 1] - u[i]) / s;
    const double c = w - K * (u[i] - m * tau);  // the transient's coefficient
    angle += K * (u[i] * s + m * (s * s / 2 - tau * s)) + c * tau * (1 - std::exp(-s / tau));
    w = K * (u[i] + m * (s - tau)) + c * std::exp(-s / tau);
  }
  return {w, angle};
}

Example measured_voltage() {
  const auto [w, angle] = motor_on_recorded_voltage();
  const std::string why =
      "dopri5 at rtol and atol 1e-10, stepping on every sample (each a located breakpoint), "
      "on a lag of signals up to 120 rad/s: 1e-8 relative";
  return {"measured_voltage.xml",
          {{"speed at 10 s [rad/s]", metric("w_end"), w, 1e-8 * std::abs(w), why},
           {"angle at 10 s [rad]", metric("angle_end"), angle, 1e-8 * std::abs(angle), why}},
          {"tau", "0.88"}};  // the time constant 10 % off
}

// --- bouncing_ball ------------------------------------------------------------------------
// Impacts at t1 = sqrt(2 h0/g), then t_(n+1) = t_n + 2 e^n v1/g (v1 = g t1); the energy
// v^2/2 + g h is g h0 e^(2n) after the n-th, so below E_stop after the first n with
// g h0 e^(2n) < E_stop, where the Stop ends the run.
Example bouncing_ball() {
  const double g = 9.81, e = 0.8, h0 = 10, E_stop = 1;
  const double t1 = std::sqrt(2 * h0 / g), v1 = g * t1;
  double t_end = t1;
  int impacts = 1;
  for (; g * h0 * std::pow(e, 2 * impacts) >= E_stop; ++impacts) {
    t_end += 2 * std::pow(e, impacts) * v1 / g;
  }
  const std::string timing =
      "each impact is a located crossing (a few ulps of time) of a parabola dopri5 integrates "
      "exactly: what is left is rounding, summed over 11 flights and 1 200 steps: 1e-11 s";
  return {
      "bouncing_ball.xml",
      {{"end of the run, at the last impact [s]", metric("t_end"), t_end, 1e-11, timing},
       {"impacts (two rows at one time each)",
        [](const Table& t) {
          int pairs = 0;
          for (std::size_t i = 1; i < t.rows.size(); ++i) pairs += t.rows[i][0] == t.rows[i - 1][0];
          return static_cast<double>(pairs);
        },
        static_cast<double>(impacts), 0, "a count"},
       {"highest point after the first impact [m]", metric("h_max_after_first"), e * e * h0, 1e-9,
        "the apex of an exact parabola, sampled at 10 ms: v = 0 there, so "
        "h is off by g (5 ms)^2 / 2 at most, but a step end falls within rounding of it"}},
      {"e", "0.75"}};  // a ball that keeps less of its speed
}

// --- sample_and_hold ----------------------------------------------------------------------
// The sine at the rising edges t_k = delay + k period in [0, 2], each held until the next.
Example sample_and_hold() {
  const double kPi = std::acos(-1.0), f = 1, period = 0.3, delay = 0.1, stop = 2;
  std::vector<double> edges;
  for (double t = delay; t <= stop + 1e-12;
       t = delay + period * static_cast<double>(edges.size())) {
    edges.push_back(t);
  }
  auto sample = [&](std::size_t k) { return std::sin(2 * kPi * f * edges[k]); };
  double area = 0;
  for (std::size_t k = 0; k < edges.size(); ++k) {
    area += sample(k) * ((k + 1 < edges.size() ? edges[k + 1] : stop) - edges[k]);
  }
  const std::string exact = "the sine's own value at an edge the pulse puts on the grid";
  return {"sample_and_hold.xml",
          {{"samples taken", metric("samples"), static_cast<double>(edges.size()), 0, "a count"},
           {"last sample", metric("last_sample"), sample(edges.size() - 1), 1e-15, exact},
           {"sample before it", metric("previous_sample"), sample(edges.size() - 2), 1e-15, exact},
           {"mean of the held signal", metric("held_mean"), area / stop, 1e-14,
            "piecewise constant: each step's trapezoid is exact, summed over 200 steps"}},
          {"delay", "0.2"}};  // the first edge late
}

// --- two_tanks ---------------------------------------------------------------------------
// d = h1 - h2 with d' = -(2/A) q and q = sqrt(d/r): sqrt(d) = sqrt(d0) - t/(A sqrt(r)); the
// total h1 + h2 is constant.
Example two_tanks() {
  const double A = 1, r = 100, h10 = 2, h20 = 1, stop = 8;
  const double root = std::sqrt(h10 - h20) - stop / (A * std::sqrt(r)), d = root * root;
  const std::string why =
      "ida at rtol 1e-10, atol 1e-12 on a smooth DAE whose levels are of order 1: 1e-9";
  return {"two_tanks.xml",
          {{"level of tank 1 at 8 s [m]", metric("h1_end"), (h10 + h20 + d) / 2, 1e-9, why},
           {"flow at 8 s [m^3/s]", metric("q_end"), std::sqrt(d / r), 1e-9, why},
           {"least total level [m]", metric("total_min"), h10 + h20, 1e-12,
            "q leaves one tank as it enters the other: rounding only"},
           {"largest total level [m]", metric("total_max"), h10 + h20, 1e-12,
            "q leaves one tank as it enters the other: rounding only"}},
          {"r", "120"}};  // a pipe of 20 % more loss
}

const std::vector<Example>& examples() {
  static const std::vector<Example> all = {
      dc_motor_pid(),      thermostat(),      lookup_actuator(),
      noisy_measurement(), fopdt_p_control(), measured_voltage(),
      bouncing_ball(),     sample_and_hold(), two_tanks(),
  };
  return all;
}

Table run_example(const Example& example, const CompileOptions& options = {}) {
  return run(compile_file(source_path("examples/models/" + example.file), options));
}

}  // namespace

TEST_CASE("every worked example has an entry", "[examples]") {
  std::set<std::string> listed;
  for (const Example& e : examples()) listed.insert(e.file);
  for (const auto& entry : std::filesystem::directory_iterator(source_path("examples/models"))) {
    if (entry.path().extension() != ".xml") continue;
    INFO(entry.path().filename().string() << " needs an entry in tests/examples_test.cpp");
    CHECK(listed.count(entry.path().filename().string()) == 1);
  }
}

TEST_CASE("each worked example gives its number", "[examples]") {
  for (const Example& example : examples()) {
    DYNAMIC_SECTION(example.file) {
      const Table t = run_example(example);
      for (const Check& check : example.checks) {
        const double measured = check.measured(t);
        const double error = std::abs(measured - check.reference);
        INFO(std::setprecision(12)
             << example.file << ": " << check.what << " = " << measured << ", reference "
             << check.reference << ", error " << std::setprecision(3) << error << ", tolerance "
             << check.tolerance << " (" << check.why << ")");
        CHECK(error <= check.tolerance);
      }
    }
  }
}

TEST_CASE("each worked example broken on purpose fails a check", "[examples]") {
  for (const Example& example : examples()) {
    DYNAMIC_SECTION(example.file << " with " << example.broken.name << " = "
                                 << example.broken.expression) {
      CompileOptions broken;
      broken.parameter_overrides.push_back(example.broken);
      const Table t = run_example(example, broken);
      int failed = 0;
      std::string errors;
      for (const Check& check : example.checks) {
        const double error = std::abs(check.measured(t) - check.reference);
        if (!(error <= check.tolerance)) ++failed;
        errors += check.what + ": error " + std::to_string(error) + "; ";
      }
      INFO(errors);
      CHECK(failed > 0);
    }
  }
}
