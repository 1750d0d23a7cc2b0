// The servo plant of the paper (equations (1)-(4)).
//
//   Inertia        J·θ̈ = τ                                                      (1)
//                  input torque τ; outputs theta, omega (no direct feedthrough);
//                  states θ, ω
//   LuGreFriction  F = σ0·z + σ1·dz/dt + σ2·v                                   (2)
//                  dz/dt = v − |v|·z / g(v)                                     (3)
//                  σ0·g(v) = Fc + (Fs − Fc)·exp(−(v/vs)²)                       (4)
//                  input velocity v; output F (direct feedthrough, through σ1·dz/dt
//                  and σ2·v); state z, the mean bristle deflection; a zero crossing at
//                  v = 0, where |v| has its kink
#pragma once

#include "blockflow/registry.h"

namespace blockflow::blocks {

class Inertia final : public Block {
 public:
  // <block type="Inertia" name="load" J="0.01" theta0="0" omega0="0"/>
  Inertia(double J, double theta0, double omega0);
  void configure(Configuration& config) override;
  void initialize(InitialContext& c) const override;
  // theta and omega are the state itself (state outputs): the engine never calls this.
  void output(Context&) const override {}
  void derivatives(Context& c) const override;

 private:
  double J_, theta0_, omega0_;
};

struct LuGreParameters {
  double sigma0 = 260;   // bristle stiffness [N·m/rad]
  double sigma1 = 2.5;   // micro damping [N·m·s/rad]
  double sigma2 = 0.02;  // viscous friction [N·m·s/rad]
  double Fc = 0.28;      // Coulomb friction [N·m]
  double Fs = 0.34;      // static friction [N·m]
  double vs = 0.01;      // Stribeck velocity [rad/s]
  double z0 = 0;         // initial bristle deflection [rad]
};

class LuGreFriction final : public Block {
 public:
  // <block type="LuGreFriction" name="friction" sigma0="260" Fc="0.28" Fs="0.34" vs="0.01"/>
  explicit LuGreFriction(const LuGreParameters& p);
  void configure(Configuration& config) override;
  void initialize(InitialContext& c) const override { c.continuous_state()[0] = p_.z0; }
  void output(Context& c) const override;
  void derivatives(Context& c) const override;
  void zero_crossings(Context& c, std::span<double> g) const override;

 private:
  // dz/dt at (v, z), eq (3) with (4), with |v| given as `speed` (see speed()).
  double bristle_rate(double v, double z, double speed) const;
  double speed(const Context& c, double v) const;

  LuGreParameters p_;
};

void register_mechanical_blocks(BlockRegistry& registry);

}  // namespace blockflow::blocks
