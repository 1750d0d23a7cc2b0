// How the engine lays out a run's Contexts (internal: the simulator's, and the tests'
// harness of a single block; a block's author never uses it).
//
// A Context is built once per block for a run and read at every call, so it is small: a
// run of 100 000 blocks reads its Contexts from memory at every pass. It points at the
// block's outputs in the run's array of slices, with its inputs just before them, last
// first (input i at ports[-1 - i]: no count to read); ports[states] to ports[states + 4]
// are its continuous state, discrete state, modes, scratch and resource, as slices of the
// run's vectors of each (a resource's: its index, width 1; for a block with none of them,
// five empty slices the blocks share). The
// continuous state's offset is also kept in the Context, in what would be padding: an
// element of the state (x[0], dx[1]) is then found without reading its slice.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "blockflow/block.h"

namespace blockflow::detail {

// A block's slices of the run's per-block vectors, in the order they follow its outputs.
struct BlockStates {
  SignalSlice continuous, discrete, modes, scratch, resource;
};
// The shared empty BlockStates that `ports` begins with.
inline constexpr std::size_t kSharedStateSlices = 5;

struct Placement {
  std::size_t outputs;  // index of its first output in `ports`
  int states;           // its states, relative to that
};

// Appends one block's slices to `ports` in that order; `ports` must begin with the
// kSharedStateSlices empty ones. Build the Context with ContextAccess::context once `ports`
// no longer moves.
Placement place(std::vector<SignalSlice>& ports, std::span<const SignalSlice> inputs,
                std::span<const SignalSlice> outputs, const BlockStates& states);

struct ContextAccess {
  static Context context(const SignalSlice* ports, const Placement& placed,
                         const Evaluation* evaluation) {
    return Context(ports + placed.outputs, placed.states, evaluation);
  }
  // What initialize() gets: the same view, with the continuous state writable.
  static InitialContext initial(const Context& context) { return InitialContext(context); }
  // What reset() gets: the same again.
  static ResetContext reset(const Context& context) { return ResetContext(context); }
  // What identifies a block's Context (Context::stop_run leaves it).
  static const void* ports(const Context& context) { return context.ports_; }
};

}  // namespace blockflow::detail
