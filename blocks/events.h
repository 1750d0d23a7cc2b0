// Blocks about events (docs/events.md); each inherits its sample time from its input.
//   HitCrossing  y = 1 at the major step where u crosses `offset` in `direction`, else 0;
//                a zero crossing at u = offset makes the solver stop there
//   Stop         ends the run successfully at the first major step where u is non-zero
#pragma once

#include "blockflow/registry.h"

namespace blockflow::blocks {

// Which crossings of a level count (Simulink's edges: through zero counts, and so do a
// rise from below to exactly the level and one from exactly the level to above).
enum class CrossingDirection { kRising, kFalling, kEither };

// Whether the side of a level moved from `before` to `now` (each -1, 0, +1) in `direction`.
bool crossed(CrossingDirection direction, double before, double now);

// When an integrator's `reset` input resets its state (Simulink's external reset): on its
// rising, falling or either edges through 0, or while it is non-zero (level).
enum class ResetEdge { kNone, kRising, kFalling, kEither, kLevel };
// "none", "rising", ...; else BlockError naming parameter `reset`.
ResetEdge reset_edge(const std::string& text);

// initial_source: "internal" (false) or "external" (true: needs a reset); else BlockError.
bool external_initial_source(const std::string& text, ResetEdge edge);

// Checks that inputs `reset` and `x0` of `block` (ports, or -1 where it has none) are one
// value or one per element of a state `width` wide; BlockError naming the port.
void check_reset_widths(const Block& block, const Configuration& config, int reset_port,
                        int x0_port, int width);

// What a block remembers of its reset signal from one major step (or hit) to the next, in
// one double of its modes or discrete state: 0 before the first, else 2 + its sign.
struct ResetMemory {
  // Whether `now` resets, after `seen` (at the first, only a level reset does).
  static bool due(ResetEdge edge, double seen, double now);
  // Whether `now` starts a level reset: non-zero after zero (or at the first).
  static bool level_begins(double seen, double now) { return now != 0 && (seen == 0 || seen == 2); }
  static double remember(double now) { return 2 + (now > 0) - (now < 0); }
};

// Remembers, in its discrete state (updated after every major step), the side of `offset`
// u was on at the last major step: [taken, side per element].
class HitCrossing final : public Block {
 public:
  // <block type="HitCrossing" name="hit" offset="0" direction="either"/>
  HitCrossing(double offset, CrossingDirection direction);
  void configure(Configuration& config) override;
  void output(Context& c) const override;
  void update(Context& c) const override;
  void zero_crossings(Context& c, std::span<double> g) const override;
  static BlockType type();

 private:
  double offset_;
  CrossingDirection direction_;
};

class Stop final : public Block {
 public:
  // <block type="Stop" name="stop"/>
  Stop();
  void configure(Configuration& config) override;
  void output(Context& c) const override;
  // +1 where u is non-zero, -1 where it is zero: located like any crossing.
  void zero_crossings(Context& c, std::span<double> g) const override;
  static BlockType type();
};

void register_event_blocks(BlockRegistry& registry);

}  // namespace blockflow::blocks
