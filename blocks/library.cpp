#include "library.h"

#include "adaptive.h"
#include "algebraic.h"
#include "arithmetic.h"
#include "blockflow/plugin_loader.h"
#include "continuous.h"
#include "discontinuities.h"
#include "discrete.h"
#include "events.h"
#include "expression_blocks.h"
#include "fmi/fmu_block.h"
#include "from_file.h"
#include "linear.h"
#include "logic.h"
#include "lookup.h"
#include "mechanical.h"
#include "memory_discontinuities.h"
#include "noise.h"
#include "pid.h"
#include "routing.h"
#include "sources.h"
#include "transport_delay.h"
#include "waveforms.h"

namespace blockflow {

void register_builtin_blocks(BlockRegistry& registry) {
  blocks::register_source_blocks(registry);
  blocks::register_waveform_blocks(registry);
  blocks::register_from_file_blocks(registry);
  blocks::register_fmi_blocks(registry);
  blocks::register_noise_blocks(registry);
  blocks::register_arithmetic_blocks(registry);
  blocks::register_algebraic_blocks(registry);
  blocks::register_discontinuity_blocks(registry);
  blocks::register_memory_discontinuity_blocks(registry);
  blocks::register_discrete_blocks(registry);
  blocks::register_continuous_blocks(registry);
  blocks::register_event_blocks(registry);
  blocks::register_transport_delay_blocks(registry);
  blocks::register_pid_blocks(registry);
  blocks::register_linear_blocks(registry);
  blocks::register_routing_blocks(registry);
  blocks::register_mechanical_blocks(registry);
  blocks::register_adaptive_blocks(registry);
  blocks::register_logic_blocks(registry);
  blocks::register_lookup_blocks(registry);
  blocks::register_expression_blocks(registry);
}

BlockRegistry builtin_registry() {
  BlockRegistry registry;
  register_blocks(registry, {"built-in", ""}, register_builtin_blocks);
  return registry;
}

}  // namespace blockflow
