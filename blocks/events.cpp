#include "events.h"

#include "blockflow/error.h"

namespace blockflow::blocks {
namespace {

double side(double v) {
  return (v > 0) - (v < 0);
}

CrossingDirection crossing_direction(const std::string& text) {
  if (text == "rising") return CrossingDirection::kRising;
  if (text == "falling") return CrossingDirection::kFalling;
  if (text == "either") return CrossingDirection::kEither;
  throw BlockError("direction is rising, falling or either, not '" + text + "'");
}

}  // namespace

bool crossed(CrossingDirection direction, double before, double now) {
  const bool rising = (before < 0 && now >= 0) || (before == 0 && now > 0);
  const bool falling = (before > 0 && now <= 0) || (before == 0 && now < 0);
  switch (direction) {
    case CrossingDirection::kRising:
      return rising;
    case CrossingDirection::kFalling:
      return falling;
    case CrossingDirection::kEither:
      return rising || falling;
  }
  return false;
}

ResetEdge reset_edge(const std::string& text) {
  if (text == "none") return ResetEdge::kNone;
  if (text == "rising") return ResetEdge::kRising;
  if (text == "falling") return ResetEdge::kFalling;
  if (text == "either") return ResetEdge::kEither;
  if (text == "level") return ResetEdge::kLevel;
  throw BlockError("reset is none, rising, falling, either or level, not '" + text + "'");
}

bool external_initial_source(const std::string& text, ResetEdge edge) {
  if (text != "internal" && text != "external") {
    throw BlockError("initial_source is internal or external, not '" + text + "'");
  }
  if (text == "external" && edge == ResetEdge::kNone) {
    throw BlockError(
        "initial_source=\"external\" needs a reset (rising, falling, either or "
        "level): x0 is read when the state is reset");
  }
  return text == "external";
}

void check_reset_widths(const Block& block, const Configuration& config, int reset_port,
                        int x0_port, int width) {
  for (int port : {reset_port, x0_port}) {
    if (port < 0) continue;
    const int w = config.input_width(port);
    if (w != 1 && w != width) {
      throw BlockError("input '" + block.inputs()[static_cast<std::size_t>(port)].name +
                       "' has width " + std::to_string(w) +
                       "; give one value, or one per element of the state (" +
                       std::to_string(width) + ")");
    }
  }
}

bool ResetMemory::due(ResetEdge edge, double seen, double now) {
  if (edge == ResetEdge::kLevel) return now != 0;
  if (seen == 0) return false;
  const double before = seen - 2;
  switch (edge) {
    case ResetEdge::kRising:
      return crossed(CrossingDirection::kRising, before, now);
    case ResetEdge::kFalling:
      return crossed(CrossingDirection::kFalling, before, now);
    case ResetEdge::kEither:
      return crossed(CrossingDirection::kEither, before, now);
    default:
      return false;
  }
}

// --- HitCrossing -------------------------------------------------------------------------

HitCrossing::HitCrossing(double offset, CrossingDirection direction)
    : offset_(offset), direction_(direction) {
  declare_input("u");
  declare_output("y");
}

void HitCrossing::configure(Configuration& config) {
  Block::configure(config);
  const int n = config.input_width(0);
  config.set_discrete_state_size(1 + n);
  config.set_zero_crossing_count(n);
  config.set_updated_at_major_steps();
}

// From the side at the last major step: the same at every call of the step (the second
// evaluation after a reset included), and 0 at the solver's stages (but the first, which
// reuses the major step's outputs).
void HitCrossing::output(Context& c) const {
  const auto u = c.input(0);
  const auto last = c.discrete_state();
  auto y = c.output(0);
  for (int i = 0; i < y.size(); ++i) {
    y[i] = c.major_step() && last[0] != 0 && crossed(direction_, last[1 + i], side(u[i] - offset_));
  }
}

void HitCrossing::update(Context& c) const {
  const auto u = c.input(0);
  auto last = c.discrete_state();
  last[0] = 1;
  for (int i = 0; i < u.size(); ++i) last[1 + i] = side(u[i] - offset_);
}

// Both ways, whatever the direction: a dip below the level and back inside one step shows
// only at a stage, as a sign change against the step's start.
void HitCrossing::zero_crossings(Context& c, std::span<double> g) const {
  const auto u = c.input(0);
  for (std::size_t i = 0; i < g.size(); ++i) g[i] = u[static_cast<Eigen::Index>(i)] - offset_;
}

BlockType HitCrossing::type() {
  using K = ParameterKind;
  return {"HitCrossing",
          "1 at the instant its input crosses `offset`, else 0 (Simulink's Hit Crossing): "
          "the crossing is located, so a major step falls on it",
          {{"offset", K::kScalar, "0", "the level"},
           {"direction", K::kText, "either",
            "rising, falling or either (through the level, or to it from one side)"}},
          {{"u", "any width"}},
          {{"y",
            "1 or 0 per element: 1 in the row(s) at the crossing, 0 elsewhere; the solver's "
            "first stage after the crossing sees the 1 too: feed it to logic, not to an "
            "Integrator (docs/events.md)"}},
          [](const ParameterValues& p) {
            return std::make_unique<HitCrossing>(p.scalar("offset"),
                                                 crossing_direction(p.text("direction")));
          },
          "u - offset, per element"};
}

// --- Stop --------------------------------------------------------------------------------

Stop::Stop() {
  declare_input("u");
}

void Stop::configure(Configuration& config) {
  config.set_zero_crossing_count(config.input_width(0));
}

void Stop::output(Context& c) const {
  if ((c.input(0).array() != 0).any()) c.stop_run();
}

void Stop::zero_crossings(Context& c, std::span<double> g) const {
  const auto u = c.input(0);
  for (std::size_t i = 0; i < g.size(); ++i) g[i] = u[static_cast<Eigen::Index>(i)] != 0 ? 1 : -1;
}

BlockType Stop::type() {
  return {"Stop",
          "ends the run, successfully, at the first major step where its input is non-zero "
          "(Simulink's Stop Simulation): that row is the CSV's last, and the summary names "
          "the block",
          {},
          {{"u", "any width: any element non-zero stops"}},
          {},
          [](const ParameterValues&) { return std::make_unique<Stop>(); },
          "+1 where u is non-zero, -1 where it is zero, per element"};
}

void register_event_blocks(BlockRegistry& registry) {
  registry.add(HitCrossing::type());
  registry.add(Stop::type());
}

}  // namespace blockflow::blocks
