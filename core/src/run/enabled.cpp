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
  outports_zeroed_.assign(count, 0);
  held_outports_.resize(count);
  for (std::size_t b = 0; b < model_.blocks.size(); ++b) {
    const int g = model_.blocks[b].enabled_subsystem;
    if (g < 0) continue;
    gates_.push_back(std::make_unique<EnabledMember>(
        *calls_[b].block, enabled_[static_cast<std::size_t>(g)], calling_block_));
    calls_[b].block = gates_.back().get();
  }
}

void Executor::start_enables(double t) {
  // All disabled first: no block of a subsystem that starts disabled runs, and its outports
  // read 0 (the signal buffer's start), as Simulink's initial outputs.
  std::fill(enabled_.begin(), enabled_.end(), 0);
  std::fill(outports_zeroed_.begin(), outports_zeroed_.end(), 0);
  compute_outputs(t);
  // Each pass may enable what an enabled one computes the signal of: at most one per level.
  for (std::size_t pass = 0; pass <= enabled_.size(); ++pass) {
    begin_evaluation(t, continuous_state_.data(), nullptr, true);
    if (!decide_enables(true)) break;
    compute_outputs(t);
  }
}

bool Executor::decide_enables(bool at_start) {
  bool changed = false;
  for (std::size_t g = 0; g < model_.enabled_subsystems.size(); ++g) {
    const EnabledSubsystem& e = model_.enabled_subsystems[g];
    const bool parent = e.parent < 0 || enabled_[static_cast<std::size_t>(e.parent)];
    const char now = parent && signals_[static_cast<std::size_t>(e.signal_offset)] > 0;
    if (now == enabled_[g]) continue;
    enabled_[g] = now;
    changed = true;
    if (!at_start) {
      note_event(evaluation_.time, -1 - static_cast<int>(g));
      if (now && e.reset_states) initialize_members(e);
    }
    if (!now && (e.reset_outputs || at_start)) zero_outports(g);
    if (now && outports_zeroed_[g]) restore_outports(g);
  }
  return changed;
}

void Executor::zero_outports(std::size_t g) {
  std::vector<double>& held = held_outports_[g];
  held.clear();
  for (const SignalSlice& s : model_.enabled_subsystems[g].outport_slices) {
    const auto first = signals_.begin() + s.offset;
    held.insert(held.end(), first, first + s.width);
    std::fill_n(first, s.width, 0.0);
  }
  outports_zeroed_[g] = 1;
}

// What its blocks held: a discrete block computes its output again only at its next hit.
void Executor::restore_outports(std::size_t g) {
  const double* held = held_outports_[g].data();
  for (const SignalSlice& s : model_.enabled_subsystems[g].outport_slices) {
    std::copy_n(held, s.width, signals_.begin() + s.offset);
    held += s.width;
  }
  outports_zeroed_[g] = 0;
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
