// The engine's side of block.h, which that header needs complete (Context's accessors are
// inline, and Block inherits its allocation functions) but a block's author never names.
// Internal: it may change with any version; a block uses block.h only.
#pragma once

#include <cstddef>
#include <new>

#include "blockflow/export.h"

BLOCKFLOW_API_BEGIN

namespace blockflow {
class RunResource;
}

namespace blockflow::detail {

// What the Contexts of every block share. The first fields change from one evaluation to
// the next: `state` and `derivatives` are the whole continuous state (and its derivative)
// the call sees (a solver stage's, or the run's); `derivatives` may be null outside
// derivative calls. The others are fixed for a run: the signal buffer (which the ports are
// slices of) and the run's discrete states, modes, scratch and resources.
struct Evaluation {
  double time = 0;
  double* state = nullptr;
  double* derivatives = nullptr;
  bool major_step = true;
  bool hold_mode = false;
  bool after_crossing = false;
  double* signals = nullptr;
  double* discrete_state = nullptr;
  double* modes = nullptr;
  double* scratch = nullptr;
  // Per block that holds one, its RunResource (Context::resource).
  RunResource* const* resources = nullptr;
  // Where Context::stop_run() leaves the ports of the block that asked (null: no run).
  const void** stop = nullptr;
};

// Builds the Contexts, whose constructors are the engine's (see detail/context_layout.h).
struct ContextAccess;

// A compiled model's blocks are placed side by side (see block_arena.h): Block's
// allocation functions, inherited so that an author's std::make_unique goes through them.
class ArenaAllocated {
 public:
  static void* operator new(std::size_t size);
  static void* operator new(std::size_t size, std::align_val_t alignment);
  static void operator delete(void* object) noexcept;
  static void operator delete(void* object, std::align_val_t alignment) noexcept;
};

}  // namespace blockflow::detail

BLOCKFLOW_API_END
