// libFuzzer target: arbitrary bytes as a diagram, through the loader, the compiler and (when
// the run is short) a few steps of simulation. Only blockflow's own verdicts (DiagramError,
// SimulationError) are expected; anything else escaping, a crash, a leak or a sanitizer
// report is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "blockflow/compiler.h"
#include "blockflow/diagram.h"
#include "blockflow/simulator.h"
#include "library.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const blockflow::BlockRegistry registry = blockflow::builtin_registry();
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const blockflow::DiagramDefinition diagram =
        blockflow::load_diagram_text(text, BLOCKFLOW_FUZZ_FILE);
    blockflow::CompileOptions options;
    options.solver = "rk4";  // a known number of steps
    const blockflow::CompiledModel model = blockflow::compile(diagram, registry, options);
    // Simulate only what takes a few thousand steps: the fuzzer's budget is 1 s an input.
    const double span = model.stop_time - model.start_time;
    double steps = span / model.step;
    for (const blockflow::SampleTime& r : model.rates) steps += span / r.period();
    if (steps <= 2000 && model.signal_size <= 100000) {
      blockflow::Simulation simulation(model);
      simulation.run(nullptr);
    }
  } catch (const blockflow::DiagramError&) {
  } catch (const blockflow::SimulationError&) {
  }
  return 0;
}
