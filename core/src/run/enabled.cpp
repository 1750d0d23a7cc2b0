// Enabled subsystems (docs/events.md): their blocks' calls go through a gate, which passes
// them while the subsystem is enabled; each enable is decided at major steps, from its
// signal, and a change is an event.
#include <algorithm>

#include "blockflow/detail/context_layout.h"
#include "run/enabled_member.h"

namespace blockflow::detail {

void Executor::gate_enabled_subsystems() {
  const std::size_t count = model_.enabled_subsystems.size();
  enabled_.assign(count, 1);
  for (std::size_t b = 0; b < model_.blocks.size(); ++b) {
    const int g = model_.blocks[b].enabled_subsystem;
    if (g < 0) continue;
    gates_.push_back(std::make_unique<EnabledMember>(
        *calls_[b].block, enabled_[static_cast<std::size_t>(g)], calling_block_));
    calls_[b].block = gates_.back().get();
  }
}

bool Executor::decide_enables(bool at_start) {
  bool changed = false;
  for (std::size_t g = 0; g < model_.enabled_subsystems.size(); ++g) {
    const EnabledSubsystem& e = model_.enabled_subsystems[g];
    const bool parent = e.parent < 0 || enabled_[static_cast<std::size_t>(e.parent)];
    const char now = parent && signals_[static_cast<std::size_t>(e.signal_offset)] > 0;
    if (now == enabled_[g] && !at_start) continue;
    const bool was = enabled_[g];
    enabled_[g] = now;
    if (at_start) {
      // Outputs start at 0 where it starts disabled (nothing computed them yet).
      if (!now) zero_leaving(e);
      continue;
    }
    changed = true;
    note_event(evaluation_.time, -1 - static_cast<int>(g));
    if (now && !was && e.reset_states) initialize_members(e);
    if (!now && was && e.reset_outputs) zero_leaving(e);
  }
  return changed;
}

void Executor::zero_leaving(const EnabledSubsystem& e) {
  for (const SignalSlice& s : e.outport_slices) {
    std::fill_n(signals_.begin() + s.offset, s.width, 0.0);
  }
}

void Executor::initialize_members(const EnabledSubsystem& e) {
  for (int b : e.blocks) {
    BlockCall& c = calls_[static_cast<std::size_t>(b)];
    c.context.modes().setZero();
    c.context.scratch().setZero();
    InitialContext initial = ContextAccess::initial(c.context);
    const Block& block = static_cast<const EnabledMember*>(c.block)->block();
    try {
      block.initialize(initial);
    } catch (...) {
      if (calling_block_ == nullptr) calling_block_ = &block;
      throw;
    }
  }
}

}  // namespace blockflow::detail
