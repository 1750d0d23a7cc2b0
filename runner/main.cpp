// blockflow: validate, run, plot, draw, sweep and list block diagrams.
#include <cstdio>
#include <exception>

#include "commands.h"

int main(int argc, char** argv) {
  using namespace blockflow::runner;
  CLI::App app{"blockflow: simulate block diagrams written in XML"};
  app.require_subcommand(1);
  RunOptions run;
  ValidateOptions validate;
  BlocksOptions blocks;
  PlotOptions plot;
  GraphOptions graph;
  SweepOptions sweep;
  setup_run(app, run);
  setup_validate(app, validate);
  setup_blocks(app, blocks);
  setup_plot(app, plot);
  setup_graph(app, graph);
  setup_sweep(app, sweep);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help: the help, on standard output
    // One line, with the prefix of blockflow's other errors (CLI11's own text is two).
    std::fprintf(stderr, "blockflow: error: %s (see blockflow %s--help)\n", e.what(),
                 app.get_subcommands().empty()
                     ? ""
                     : (app.get_subcommands().front()->get_name() + " ").c_str());
    return kBadInput;
  }

  try {
    if (app.got_subcommand("run")) return run_run(run);
    if (app.got_subcommand("validate")) return run_validate(validate);
    if (app.got_subcommand("blocks")) return run_blocks(blocks);
    if (app.got_subcommand("plot")) return run_plot(plot);
    if (app.got_subcommand("graph")) return run_graph(graph);
    if (app.got_subcommand("sweep")) return run_sweep(sweep);
  } catch (const std::exception& e) {
    // A fault of blockflow itself, not of the diagram: say so plainly.
    std::fprintf(stderr, "blockflow: internal error: %s\n", e.what());
    return kSimulationFailed;
  }
  return kBadInput;
}
