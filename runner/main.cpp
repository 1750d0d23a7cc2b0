// blockflow: validate, run, plot, draw, sweep, list and export block diagrams.
#include <algorithm>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>
#if __has_include(<malloc.h>)
#include <malloc.h>
#endif

#include "blockflow/text.h"

#include "commands.h"

int main(int argc, char** argv) {
  using namespace blockflow::runner;
  // Large arrays from the heap, not each its own mapping: compiling a 10^5-block diagram
  // builds arrays of tens of MB stage after stage, and a mapping is faulted in page by page
  // and returned when freed, where the heap reuses the pages the stage before freed
  // (validate of 300 001 blocks: 2.3 s -> 1.85 s; scripts/bench). glibc's default is 128 KiB,
  // growing to 32 MiB. Without glibc, allocation is as it is.
#ifdef M_MMAP_THRESHOLD
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
#endif
  CLI::App app{"blockflow: simulate block diagrams written in XML"};
  app.require_subcommand(1);
  RunOptions run;
  ValidateOptions validate;
  BlocksOptions blocks;
  PlotOptions plot;
  GraphOptions graph;
  SweepOptions sweep;
  ExportFmuOptions export_fmu;
  setup_run(app, run);
  setup_validate(app, validate);
  setup_blocks(app, blocks);
  setup_plot(app, plot);
  setup_graph(app, graph);
  setup_sweep(app, sweep);
  setup_export_fmu(app, export_fmu);

  std::vector<std::string> commands;
  for (const CLI::App* command : app.get_subcommands({})) commands.push_back(command->get_name());
  if (argc > 1 && argv[1][0] != '-' &&
      std::find(commands.begin(), commands.end(), argv[1]) == commands.end()) {
    std::fprintf(stderr, "blockflow: error: unknown command '%s'%s (commands: %s)\n", argv[1],
                 blockflow::did_you_mean(argv[1], commands).c_str(),
                 blockflow::join(commands, ", ").c_str());
    return kBadInput;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help: the help, on standard output
    // One line, with the prefix of blockflow's other errors (CLI11's own text is two).
    const CLI::App* command = app.get_subcommands().empty() ? nullptr : app.get_subcommands()[0];
    const std::string help =
        " (see blockflow " + (command ? command->get_name() + " " : std::string()) + "--help)";
    if (command != nullptr && dynamic_cast<const CLI::ExtrasError*>(&e) != nullptr) {
      // An option the command does not have: a close one, as for a diagram's names.
      for (const std::string& extra : command->remaining()) {
        if (extra.rfind("--", 0) != 0) continue;
        std::vector<std::string> options;
        for (const CLI::Option* option : command->get_options()) {
          for (const std::string& name : option->get_lnames()) options.push_back("--" + name);
        }
        const std::string name = extra.substr(0, extra.find('='));
        std::fprintf(stderr, "blockflow: error: %s has no option '%s'%s%s\n",
                     command->get_name().c_str(), name.c_str(),
                     blockflow::did_you_mean(name, options).c_str(), help.c_str());
        return kBadInput;
      }
    }
    std::fprintf(stderr, "blockflow: error: %s%s\n", e.what(), help.c_str());
    return kBadInput;
  }

  try {
    if (app.got_subcommand("run")) return run_run(run);
    if (app.got_subcommand("validate")) return run_validate(validate);
    if (app.got_subcommand("blocks")) return run_blocks(blocks);
    if (app.got_subcommand("plot")) return run_plot(plot);
    if (app.got_subcommand("graph")) return run_graph(graph);
    if (app.got_subcommand("sweep")) return run_sweep(sweep);
    if (app.got_subcommand("export-fmu")) return run_export_fmu(export_fmu);
  } catch (const std::exception& e) {
    // A fault of blockflow itself, not of the diagram: say so plainly.
    std::fprintf(stderr, "blockflow: internal error: %s\n", e.what());
    return kSimulationFailed;
  }
  return kBadInput;
}
