// A blockflow plugin with one block: the classic static friction model (Coulomb, viscous
// and Stribeck friction as a function of velocity alone), a fair comparison for the LuGre
// model, whose steady state it is:
//
//   slipping:  F = (Fc + (Fs - Fc) exp(-(v/vs)^2)) sgn(v) + sigma2 v
//   sticking:  F = u, while |v| < dv and the applied torque |u| <= Fs   (Karnopp)
//
// Without the stick band a velocity-only model chatters about v = 0 whenever |u| < Fs: the
// sign flips at every step, and a solver that locates each flip stalls. The block keeps its
// mode (stick, or the direction of slip) as a mode (Context::modes), holds it inside a step,
// and declares where it changes (|v| = dv, |u| = Fs) as zero crossings.
#include <blockflow/plugin.h>

#include <cmath>
#include <memory>

namespace {

using blockflow::Context;

struct FrictionCurve {
  double Fc, Fs, vs, sigma2, dv;

  double slipping(double v, double direction) const {
    const double r = v / vs;
    return (Fc + (Fs - Fc) * std::exp(-r * r)) * direction + sigma2 * v;
  }
  // 0: sticking; +1, -1: slipping (or breaking away) in that direction.
  double mode(double v, double u) const {
    if (std::abs(v) >= dv) return v > 0 ? 1 : -1;
    if (std::abs(u) > Fs) return u > 0 ? 1 : -1;
    return 0;
  }
};

class StribeckFriction final : public blockflow::Block {
 public:
  // <block type="StribeckFriction" name="f" Fc="0.28" Fs="0.34" vs="0.01"
  //        sigma2="0.02" dv="1e-4"/>
  explicit StribeckFriction(FrictionCurve curve) : curve_(curve) {
    if (!(curve.Fc >= 0) || !(curve.Fs >= curve.Fc)) {
      throw blockflow::BlockError("needs 0 <= Fc <= Fs");
    }
    if (!(curve.vs > 0)) throw blockflow::BlockError("vs must be positive");
    if (!(curve.sigma2 >= 0)) throw blockflow::BlockError("sigma2 must not be negative");
    if (!(curve.dv > 0)) throw blockflow::BlockError("dv must be positive");
    declare_input("velocity", 1);  // F depends on v and u at once: direct feedthrough
    declare_input("applied", 1);
    declare_output("F", 1);
    declare_sample_time(blockflow::SampleTime::inherited());
  }

  void configure(blockflow::Configuration& config) override {
    config.set_mode_count(1);           // the mode of the last major step
    config.set_zero_crossing_count(4);  // v = -dv, v = dv, u = -Fs, u = Fs
  }

  void output(Context& c) const override {
    const double v = c.input_value(0);
    const double u = c.input_value(1);
    double& held = c.modes()[0];
    double mode = held;
    if (!c.hold_mode()) mode = curve_.mode(v, u);  // inside a step the mode is held
    if (c.major_step()) held = mode;
    c.output_value(0) = mode == 0 ? u : curve_.slipping(v, mode);
  }

  void zero_crossings(Context& c, std::span<double> g) const override {
    const double v = c.input_value(0);
    const double u = c.input_value(1);
    g[0] = v + curve_.dv;
    g[1] = v - curve_.dv;
    g[2] = u + curve_.Fs;
    g[3] = u - curve_.Fs;
  }

 private:
  FrictionCurve curve_;
};

void register_friction_blocks(blockflow::BlockRegistry& registry) {
  using K = blockflow::ParameterKind;
  registry.add({"StribeckFriction",
                "static friction: (Fc + (Fs-Fc)·exp(-(v/vs)²))·sgn(v) + σ2·v, sticking at rest",
                {{"Fc", K::kScalar, "0.28", "Coulomb friction [N·m]"},
                 {"Fs", K::kScalar, "0.34", "static (breakaway) friction [N·m]"},
                 {"vs", K::kScalar, "0.01", "Stribeck velocity [rad/s]"},
                 {"sigma2", K::kScalar, "0.02", "viscous friction [N·m·s/rad]"},
                 {"dv", K::kScalar, "1e-4", "stick band: |v| < dv counts as at rest [rad/s]"}},
                {{"velocity", "v [rad/s]"}, {"applied", "the other torques on the body [N·m]"}},
                {{"F", "friction torque [N·m]"}},
                [](const blockflow::ParameterValues& p) {
                  return std::make_unique<StribeckFriction>(
                      FrictionCurve{p.scalar("Fc"), p.scalar("Fs"), p.scalar("vs"),
                                    p.scalar("sigma2"), p.scalar("dv")});
                },
                "v + dv, v - dv (the stick band's edges), u + Fs, u - Fs (breakaway)"});
}

}  // namespace

BLOCKFLOW_PLUGIN("friction_models", register_friction_blocks)
