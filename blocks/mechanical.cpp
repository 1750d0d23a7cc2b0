#include "mechanical.h"

#include <cmath>

#include "blockflow/error.h"

namespace blockflow::blocks {

// --- Inertia -----------------------------------------------------------------------------

Inertia::Inertia(double J, double theta0, double omega0) : J_(J), theta0_(theta0), omega0_(omega0) {
  if (!(J > 0)) throw BlockError("J must be positive");
  declare_input("torque", 1, Feedthrough::kNone);
  declare_state_output("theta", 0, 1);
  declare_state_output("omega", 1, 1);
  declare_sample_time(SampleTime::continuous());
}

void Inertia::configure(Configuration& config) {
  config.set_continuous_state_size(2);
}

void Inertia::initialize(InitialContext& c) const {
  auto x = c.continuous_state();
  x[0] = theta0_;
  x[1] = omega0_;
}

void Inertia::derivatives(Context& c) const {
  const auto x = c.continuous_state();
  auto dx = c.derivatives();
  dx[0] = x[1];
  dx[1] = c.input_value(0) / J_;  // (1)
}

// --- LuGreFriction -----------------------------------------------------------------------

LuGreFriction::LuGreFriction(const LuGreParameters& p) : p_(p) {
  if (!(p.sigma0 > 0)) throw BlockError("sigma0 must be positive");
  if (p.sigma1 < 0 || p.sigma2 < 0) throw BlockError("sigma1 and sigma2 must not be negative");
  if (!(p.Fc > 0) || p.Fs < p.Fc) throw BlockError("need 0 < Fc <= Fs");
  if (!(p.vs > 0)) throw BlockError("vs must be positive");
  declare_input("velocity", 1, Feedthrough::kDirect);
  declare_output("F", 1);
  declare_sample_time(SampleTime::continuous());
}

void LuGreFriction::configure(Configuration& config) {
  config.set_continuous_state_size(1);
  config.set_mode_count(1);           // the direction of sliding, sign(v)
  config.set_scratch_size(1);         // dz/dt, from output() for derivatives()
  config.set_zero_crossing_count(1);  // |v| has a kink at v = 0
}

namespace {
// exp(-s), with the value libm gives but without its underflow path (the slowest part of a
// step once the servo slides): for s > 746 the result is below half the least subnormal,
// so exactly 0.
double decay(double s) {
  return s > 746 ? 0.0 : std::exp(-s);
}
}  // namespace

inline double LuGreFriction::bristle_rate(double v, double z, double speed) const {
  const double ratio = v / p_.vs;
  const double sigma0_g = p_.Fc + (p_.Fs - p_.Fc) * decay(ratio * ratio);  // (4)
  return v - p_.sigma0 * speed * z / sigma0_g;                             // (3)
}

// |v|, or while the engine locates a zero crossing, v times the direction held since the
// last major step: smooth through v = 0 until the step is ended there.
inline double LuGreFriction::speed(const Context& c, double v) const {
  double& direction = c.modes()[0];
  // Held only when known: from rest (v = 0) the direction is whatever v takes next.
  if (c.hold_mode() && direction != 0) return direction * v;
  if (c.major_step()) direction = v > 0 ? 1 : v < 0 ? -1 : 0;
  return std::abs(v);
}

void LuGreFriction::output(Context& c) const {
  const double v = c.input_value(0);
  const double z = c.continuous_state()[0];
  const double zdot = bristle_rate(v, z, speed(c, v));
  c.output_value(0) = p_.sigma0 * z + p_.sigma1 * zdot + p_.sigma2 * v;  // (2)
  c.scratch()[0] = zdot;
}

// derivatives() follows output() at the same time and state: dz/dt is already known.
void LuGreFriction::derivatives(Context& c) const {
  c.derivatives()[0] = c.scratch()[0];
}

void LuGreFriction::zero_crossings(Context& c, std::span<double> g) const {
  g[0] = c.input_value(0);
}

void register_mechanical_blocks(BlockRegistry& registry) {
  using K = ParameterKind;
  registry.add({"Inertia",
                "a rotating inertia: J·θ̈ = τ (paper eq. 1)",
                {{"J", K::kScalar, std::nullopt, "moment of inertia [kg·m²], > 0"},
                 {"theta0", K::kScalar, "0", "θ(0) [rad]"},
                 {"omega0", K::kScalar, "0", "ω(0) [rad/s]"}},
                {{"torque", "τ [N·m] (no direct feedthrough)"}},
                {{"theta", "θ [rad]"}, {"omega", "ω [rad/s]"}},
                [](const ParameterValues& p) {
                  return std::make_unique<Inertia>(p.scalar("J"), p.scalar("theta0"),
                                                   p.scalar("omega0"));
                }});
  const LuGreParameters d;
  auto text = [](double v) {
    std::string s = std::to_string(v);
    s.erase(s.find_last_not_of('0') + 1);
    if (s.back() == '.') s.pop_back();
    return s;
  };
  registry.add({"LuGreFriction",
                "LuGre dynamic friction: F = σ0·z + σ1·ż + σ2·v (paper eqs. 2-4)",
                {{"sigma0", K::kScalar, text(d.sigma0), "bristle stiffness σ0 [N·m/rad]"},
                 {"sigma1", K::kScalar, text(d.sigma1), "micro damping σ1 [N·m·s/rad]"},
                 {"sigma2", K::kScalar, text(d.sigma2), "viscous friction σ2 [N·m·s/rad]"},
                 {"Fc", K::kScalar, text(d.Fc), "Coulomb friction [N·m]"},
                 {"Fs", K::kScalar, text(d.Fs), "static friction [N·m]"},
                 {"vs", K::kScalar, text(d.vs), "Stribeck velocity [rad/s]"},
                 {"z0", K::kScalar, "0", "initial bristle deflection z(0) [rad]"}},
                {{"velocity", "v [rad/s]"}},
                {{"F", "friction torque [N·m]"}},
                [](const ParameterValues& p) {
                  LuGreParameters lugre;
                  lugre.sigma0 = p.scalar("sigma0");
                  lugre.sigma1 = p.scalar("sigma1");
                  lugre.sigma2 = p.scalar("sigma2");
                  lugre.Fc = p.scalar("Fc");
                  lugre.Fs = p.scalar("Fs");
                  lugre.vs = p.scalar("vs");
                  lugre.z0 = p.scalar("z0");
                  return std::make_unique<LuGreFriction>(lugre);
                },
                "v (the kink of |v| in the bristle dynamics)"});
}

}  // namespace blockflow::blocks
