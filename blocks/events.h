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
