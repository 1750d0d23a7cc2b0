// blockflow plot RESULTS.csv... [--signals a,b]... [--out FILE.png|.svg|.pdf] [--title T]
#include <cstdio>

#include "blockflow/text.h"
#include "commands.h"
#include "plot.h"

namespace blockflow::runner {

void setup_plot(CLI::App& app, PlotOptions& options) {
  CLI::App* command = app.add_subcommand("plot", "draw logged signals against time with gnuplot");
  command->add_option("csv", options.csv_files, "CSV files written by 'blockflow run'")
      ->required()
      ->check(CLI::ExistingFile);
  command->add_option("--signals,-s", options.panels,
                      "columns to draw, comma-separated; repeat for stacked panels "
                      "(default: every column of the first file)");
  command->add_option("--out,-o", options.out,
                      "FILE.png, FILE.svg or FILE.pdf, or '-': standard output (default: the "
                      "first CSV's name, .png)");
  command->add_option("--format", options.format,
                      "png, svg or pdf (default: --out's extension; png for '-')");
  command->add_option("--title", options.title, "the picture's title");
  command->add_option("--ylabel", options.ylabel, "the y axis' label (of every panel)");
  command->add_option("--yrange", options.yranges,
                      "the y axis' range LO:HI; once for every panel, or once per --signals");
  command->add_option("--width", options.width, "in pixels")->check(CLI::Range(100, 20000));
  command->add_option("--height", options.height, "in pixels")->check(CLI::Range(100, 20000));
}

int run_plot(const PlotOptions& options) {
  PlotRequest request;
  request.csv_files = options.csv_files;
  request.title = options.title;
  request.width = options.width;
  request.height = options.height;
  request.out = options.out;
  request.format = options.format;
  if (request.out.empty()) {
    const std::string& first = options.csv_files.front();
    const std::size_t dot = first.rfind('.');
    const std::size_t slash = first.rfind('/');
    const bool has_extension =
        dot != std::string::npos && (slash == std::string::npos || dot > slash);
    request.out = (has_extension ? first.substr(0, dot) : first) + "." +
                  (options.format.empty() ? "png" : options.format);
  }
  if (options.panels.empty()) {
    Panel every_column;
    every_column.ylabel = options.ylabel;
    request.panels.push_back(every_column);
  }
  for (const std::string& panel : options.panels) {
    Panel p;
    p.ylabel = options.ylabel;
    for (std::string& name : split_trimmed(panel, ',')) {
      if (!name.empty()) p.signals.push_back(std::move(name));
    }
    if (p.signals.empty()) {
      std::fprintf(stderr, "blockflow: error: --signals '%s' names no column\n", panel.c_str());
      return kBadInput;
    }
    request.panels.push_back(std::move(p));
  }
  if (options.yranges.size() > 1 && options.yranges.size() != request.panels.size()) {
    std::fprintf(stderr,
                 "blockflow: error: %zu --yrange for %zu panels: give one, or one per panel\n",
                 options.yranges.size(), request.panels.size());
    return kBadInput;
  }
  for (std::size_t i = 0; i < options.yranges.size(); ++i) {
    const std::string& text = options.yranges[i];
    const auto range = number_range(text);
    if (!range) {
      std::fprintf(stderr, "blockflow: error: --yrange '%s' must be LO:HI with LO < HI\n",
                   text.c_str());
      return kBadInput;
    }
    if (options.yranges.size() == 1) {
      for (Panel& p : request.panels) p.yrange = range;
    } else {
      request.panels[i].yrange = range;
    }
  }
  try {
    draw(request);
  } catch (const PlotError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return kBadInput;
  }
  std::fprintf(stderr, "wrote %s\n", request.out == "-" ? "standard output" : request.out.c_str());
  return kSuccess;
}

}  // namespace blockflow::runner
