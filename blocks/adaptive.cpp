#include "adaptive.h"

#include <algorithm>
#include <cmath>

#include "blockflow/error.h"

namespace blockflow::blocks {

// --- RBFIdentifier -----------------------------------------------------------------------

RBFIdentifier::RBFIdentifier(SampleTime sample_time, RBFParameters p) : p_(std::move(p)) {
  const int m = p_.neurons;
  if (m < 1) throw BlockError("neurons must be at least 1 (got " + std::to_string(m) + ")");
  // The rest of center0's check needs the input's width (configure()).
  if (p_.center0.size() == 0) throw BlockError("center0 is empty; give 1, m or m*n values");
  if (p_.width0.size() != 1 && p_.width0.size() != m) {
    throw BlockError("width0 needs 1 or " + std::to_string(m) + " values");
  }
  if ((p_.width0.array() <= 0).any()) throw BlockError("width0 must be positive");
  if (p_.weight0.size() != 1 && p_.weight0.size() != m) {
    throw BlockError("weight0 needs 1 or " + std::to_string(m) + " values");
  }
  declare_input("x");
  declare_input("y", 1);
  declare_output("ym", 1);
  declare_output("jacobian", 1);
  declare_sample_time(sample_time);
}

void RBFIdentifier::configure(Configuration& config) {
  n_ = config.input_width(0);
  const Eigen::Index m = p_.neurons;
  if (p_.center0.size() != 1 && p_.center0.size() != m && p_.center0.size() != m * n_) {
    throw BlockError("center0 needs 1, " + std::to_string(m) + " (one per neuron) or " +
                     std::to_string(m * n_) + " (neurons x inputs) values");
  }
  // The parameters at k-1 and k-2; what output() computes of them at k for update() to
  // take, with its forward pass (h, |X - c|²), is scratch.
  config.set_discrete_state_size(static_cast<int>(2 * m * (2 + n_)));
  config.set_scratch_size(static_cast<int>(m * (2 + n_) + 2 * m));
}

void RBFIdentifier::initialize(InitialContext& c) const {
  // w(-1) = w(-2) = w(0), likewise b and c: the momentum terms start at zero.
  const int m = p_.neurons, n = n_;
  double* s = c.discrete_state().data();
  auto pick = [](const Eigen::VectorXd& v, int i) { return v.size() == 1 ? v[0] : v[i]; };
  for (int j = 0; j < m; ++j) {
    s[j] = s[m + j] = pick(p_.weight0, j);
    s[2 * m + j] = s[3 * m + j] = pick(p_.width0, j);
    for (int i = 0; i < n; ++i) {
      const double centre =
          p_.center0.size() == m * n ? p_.center0[j * n + i] : pick(p_.center0, j);
      s[4 * m + j * n + i] = s[4 * m + m * n + j * n + i] = centre;
    }
  }
}

// One learning step, in output(): its outputs, and the new parameters left in the scratch
// for update() to take (it follows output() at the same hit).
void RBFIdentifier::output(Context& c) const {
  const int m = p_.neurons, n = n_;
  const double eta = p_.eta, alpha = p_.alpha;
  const double* x = c.input(0).data();
  const double y = c.input_value(1);
  const State s = state(c);

  double ym = 0;
  for (int j = 0; j < m; ++j) {
    double d2 = 0;
    for (int i = 0; i < n; ++i) d2 += (x[i] - s.c1[j * n + i]) * (x[i] - s.c1[j * n + i]);
    s.distance2[j] = d2;
    s.h[j] = std::exp(-d2 / (2 * s.b1[j] * s.b1[j]));  // (15)
    ym += s.w1[j] * s.h[j];                            // (16)
  }
  const double err = y - ym;

  double jacobian = 0;
  for (int j = 0; j < m; ++j) {
    const double h = s.h[j], d2 = s.distance2[j];
    const double w = s.w1[j] + eta * err * h + alpha * (s.w1[j] - s.w2[j]);  // (18)
    const double b = s.b1[j] + eta * err * w * h * d2 / (s.b1[j] * s.b1[j] * s.b1[j]) +
                     alpha * (s.b1[j] - s.b2[j]);  // (19), (20)
    for (int i = 0; i < n; ++i) {
      const int ij = j * n + i;
      s.c_next[ij] = s.c1[ij] + eta * err * w * h * (x[i] - s.c1[ij]) / (b * b) +
                     alpha * (s.c1[ij] - s.c2[ij]);  // (21), (22)
    }
    jacobian += w * h * (s.c_next[j * n] - x[0]) / (b * b);  // (23)
    s.w_next[j] = w;
    s.b_next[j] = b;
  }
  c.output_value(0) = ym;
  c.output_value(1) = jacobian;
}

void RBFIdentifier::update(Context& c) const {
  const int m = p_.neurons, n = n_;
  const State s = state(c);
  for (int j = 0; j < m; ++j) {
    s.w2[j] = s.w1[j];
    s.w1[j] = s.w_next[j];
    s.b2[j] = s.b1[j];
    s.b1[j] = s.b_next[j];
  }
  for (int ij = 0; ij < m * n; ++ij) {
    s.c2[ij] = s.c1[ij];
    s.c1[ij] = s.c_next[ij];
  }
}

RBFIdentifier::State RBFIdentifier::state(const Context& c) const {
  const int m = p_.neurons, n = n_;
  State s;
  s.w1 = c.discrete_state().data();
  s.w2 = s.w1 + m;
  s.b1 = s.w2 + m;
  s.b2 = s.b1 + m;
  s.c1 = s.b2 + m;
  s.c2 = s.c1 + m * n;
  s.w_next = c.scratch().data();
  s.b_next = s.w_next + m;
  s.c_next = s.b_next + m;
  s.h = s.c_next + m * n;
  s.distance2 = s.h + m;
  return s;
}

// --- PIDTuner ----------------------------------------------------------------------------

PIDTuner::PIDTuner(SampleTime sample_time, const PIDTunerParameters& p) : p_(p) {
  if (p.umin > p.umax) throw BlockError("umin is above umax");
  declare_input("e", 1);
  declare_input("jacobian", 1);
  declare_output("u", 1);
  declare_output("du", 1);
  declare_output("kp", 1);
  declare_output("ki", 1);
  declare_output("kd", 1);
  declare_sample_time(sample_time);
}

void PIDTuner::initialize(InitialContext& c) const {
  auto s = c.discrete_state();
  s.setZero();  // e(-1) = e(-2) = 0, u(-1) = 0, x(-1) = 0
  s[6] = p_.kp0;
  s[7] = p_.ki0;
  s[8] = p_.kd0;
}

PIDTuner::Step PIDTuner::step(const Context& c) const {
  const double* s = c.discrete_state().data();
  const double e = c.input_value(0), jacobian = c.input_value(1);
  const double e1 = s[0], e2 = s[1], u1 = s[2];
  const double* previous_x = s + 3;
  Step out;
  out.x[0] = e - e1;           // (6)
  out.x[1] = e;                // (7)
  out.x[2] = e - 2 * e1 + e2;  // (8)
  // (12)-(14): y(k) depends on du(k-1), so the gradient uses the regressor x(k-1).
  const double g = e * jacobian;
  out.kp = s[6] + p_.eta_p * g * previous_x[0];
  out.ki = s[7] + p_.eta_i * g * previous_x[1];
  out.kd = s[8] + p_.eta_d * g * previous_x[2];
  if (p_.clamp) {
    out.kp = std::max(out.kp, 0.0);
    out.ki = std::max(out.ki, 0.0);
    out.kd = std::max(out.kd, 0.0);
  }
  out.du = out.kp * out.x[0] + out.ki * out.x[1] + out.kd * out.x[2];  // (10)
  out.u = u1 + out.du;                                                 // (9)
  if (out.u < p_.umin || out.u > p_.umax) {
    out.u = std::clamp(out.u, p_.umin, p_.umax);
    out.du = out.u - u1;  // the increment actually applied
  }
  return out;
}

void PIDTuner::output(Context& c) const {
  const Step s = step(c);
  c.output_value(0) = s.u;
  c.output_value(1) = s.du;
  c.output_value(2) = s.kp;
  c.output_value(3) = s.ki;
  c.output_value(4) = s.kd;
}

void PIDTuner::update(Context& c) const {
  const Step next = step(c);
  auto s = c.discrete_state();
  s[1] = s[0];
  s[0] = c.input_value(0);
  s[2] = next.u;
  s[3] = next.x[0];
  s[4] = next.x[1];
  s[5] = next.x[2];
  s[6] = next.kp;
  s[7] = next.ki;
  s[8] = next.kd;
}

namespace {

// An optional limit: "" is none.
double limit(const ParameterValues& p, const char* name, double none) {
  const Eigen::VectorXd v = p.vector(name);
  if (v.size() > 1) throw BlockError(std::string(name) + " takes one value");
  return v.size() == 1 ? v[0] : none;
}

}  // namespace

void register_adaptive_blocks(BlockRegistry& registry) {
  using K = ParameterKind;
  registry.add(
      {"RBFIdentifier",
       "an RBF network identifying the plant online; outputs ym and dym/dx1 (eqs. 15-23)",
       {{"sample_time", K::kVector, std::nullopt, "period [s], or PERIOD, OFFSET"},
        {"neurons", K::kScalar, "6", "hidden units m, >= 1"},
        {"center0", K::kVector, "0", "initial centres: 1, m or m*n values (neuron-major)"},
        {"width0", K::kVector, "1", "initial widths b_j: 1 or m values, > 0"},
        {"weight0", K::kVector, "0", "initial weights w_j: 1 or m values"},
        {"eta", K::kScalar, "0.25", "learning rate η"},
        {"alpha", K::kScalar, "0.5", "momentum factor α"}},
       {{"x", "the network input X(k), any width"}, {"y", "the measured plant output y(k)"}},
       {{"ym", "the network output, before this step's learning"},
        {"jacobian", "∂ym/∂x1 with the updated network (eq. 23)"}},
       [](const ParameterValues& p) {
         const double neurons = p.scalar("neurons");
         if (neurons != std::floor(neurons) || neurons < 1 || neurons > 1e6) {
           throw BlockError("neurons must be a whole number >= 1");
         }
         RBFParameters rbf;
         rbf.neurons = static_cast<int>(neurons);
         rbf.center0 = p.vector("center0");
         rbf.width0 = p.vector("width0");
         rbf.weight0 = p.vector("weight0");
         rbf.eta = p.scalar("eta");
         rbf.alpha = p.scalar("alpha");
         return std::make_unique<RBFIdentifier>(SampleTime::periodic(p.vector("sample_time")),
                                                std::move(rbf));
       }});
  registry.add({"PIDTuner",
                "an incremental PID whose gains follow the plant's Jacobian (eqs. 5-14)",
                {{"sample_time", K::kVector, std::nullopt, "period [s], or PERIOD, OFFSET"},
                 {"kp0", K::kScalar, "0", "initial proportional gain"},
                 {"ki0", K::kScalar, "0", "initial integral gain (per sample)"},
                 {"kd0", K::kScalar, "0", "initial derivative gain (per sample)"},
                 {"eta_p", K::kScalar, "0", "learning rate of kp"},
                 {"eta_i", K::kScalar, "0", "learning rate of ki"},
                 {"eta_d", K::kScalar, "0", "learning rate of kd"},
                 {"clamp", K::kScalar, "1", "1: keep the gains >= 0; 0: let them go negative"},
                 {"umin", K::kVector, "", "lower limit of u (empty: none)"},
                 {"umax", K::kVector, "", "upper limit of u (empty: none)"}},
                {{"e", "the tracking error e(k)"}, {"jacobian", "∂y/∂Δu, from an identifier"}},
                {{"u", "the control u(k)"},
                 {"du", "the increment applied, u(k) - u(k-1)"},
                 {"kp", "kp after this step's update"},
                 {"ki", "ki after this step's update"},
                 {"kd", "kd after this step's update"}},
                [](const ParameterValues& p) {
                  PIDTunerParameters pid;
                  pid.kp0 = p.scalar("kp0");
                  pid.ki0 = p.scalar("ki0");
                  pid.kd0 = p.scalar("kd0");
                  pid.eta_p = p.scalar("eta_p");
                  pid.eta_i = p.scalar("eta_i");
                  pid.eta_d = p.scalar("eta_d");
                  pid.clamp = p.scalar("clamp") != 0;
                  pid.umin = limit(p, "umin", -1e300);
                  pid.umax = limit(p, "umax", 1e300);
                  return std::make_unique<PIDTuner>(SampleTime::periodic(p.vector("sample_time")),
                                                    pid);
                }});
}

}  // namespace blockflow::blocks
