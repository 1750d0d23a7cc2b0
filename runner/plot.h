// Curves of logged signals against time, from CSV files, drawn by gnuplot through a
// generated script. gnuplot is found at run time: plotting is optional, simulating never
// needs it.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "blockflow/diagram.h"

namespace blockflow::runner {

// One line, ready to print ("FILE:1: error: ..." or "blockflow: error: ...").
class PlotError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Panel {
  // CSV columns, drawn from every file, or "STEM:column" from the file STEM.csv only;
  // empty: every column of the first file.
  std::vector<std::string> signals;
  std::string ylabel;
  std::string title;
  std::optional<std::pair<double, double>> yrange;  // none: fitted to the curves
};

struct PlotRequest {
  std::vector<std::string> csv_files;  // several: each signal drawn from each file
  std::vector<Panel> panels;           // stacked, sharing the time axis
  std::string out;                     // FILE.png, FILE.svg or FILE.pdf
  std::string title;
  int width = 1000, height = 0;  // pixels (for PDF, 1/100 inch); height 0: from the panels
};

// Writes request.out, complete or not at all; throws PlotError.
void draw(const PlotRequest& request);

// The request that draws a diagram's <figure> from the run's CSV, into `directory`.
PlotRequest figure_request(const FigureDefinition& figure, const std::string& csv,
                           const std::string& directory);

// The default height: 600 pixels for one panel, 260 more for each further one.
int default_height(std::size_t panels);

}  // namespace blockflow::runner
