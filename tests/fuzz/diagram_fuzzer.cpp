// libFuzzer target: arbitrary bytes as a diagram, through the loader, the compiler and (when
// the run is short) a few steps of simulation. Only blockflow's own verdicts (DiagramError,
// SimulationError) are expected; anything else escaping, a crash, a leak or a sanitizer
// report is a bug. The run is made twice, whole and with rk4 taking the model in parts of
// one call (SimulationOptions): a different CSV or verdict is a bug too.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "blockflow/compiler.h"
#include "blockflow/csv_writer.h"
#include "blockflow/diagram.h"
#include "blockflow/simulator.h"
#include "library.h"

namespace {

// The run's CSV, then its verdict: "" or the SimulationError's text.
std::string run(const blockflow::CompiledModel& model, int calls_per_part) {
  char* buffer = nullptr;
  std::size_t size = 0;
  std::FILE* memory = open_memstream(&buffer, &size);
  std::string verdict;
  {
    blockflow::CsvWriter csv(memory);
    blockflow::Simulation simulation(model, blockflow::SimulationOptions{calls_per_part});
    try {
      simulation.run(&csv);
    } catch (const blockflow::SimulationError& e) {
      verdict = e.what();
    }
  }
  std::fclose(memory);
  std::string text(buffer, size);
  std::free(buffer);
  return text + "\n--\n" + verdict;
}

}  // namespace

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
    if (steps <= 2000 && model.signal_size <= 100000 && run(model, 0) != run(model, 1)) {
      std::fprintf(stderr, "integrating in parts changed the run\n");
      std::abort();
    }
  } catch (const blockflow::DiagramError&) {
  }
  return 0;
}
