// Cutting a solver stage into parts that a fixed-step explicit method integrates one after
// the other (see OdeSystemParts), so that a large model's part stays in the cache over all
// the stages of a step.
#pragma once

#include "plan/run_plan.h"

namespace blockflow::detail {

// Cuts plan.stage (already planned) into parts of about `calls_per_part` calls, if it has
// more than twice that many and parts give the numbers of the whole; else leaves
// plan.parts empty. Splits plan.stage_runs at the cuts (the calls' order is unchanged).
void plan_stage_parts(const CompiledModel& model, int calls_per_part, RunPlan& plan);

}  // namespace blockflow::detail
