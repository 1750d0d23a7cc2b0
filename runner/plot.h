// Curves of logged signals against time, from CSV files, drawn by gnuplot through a
// generated script. gnuplot is found at run time: plotting is optional, simulating never
// needs it.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "blockflow/diagram.h"
#include "blockflow/log_sink.h"
#include "external_tools.h"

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
  std::string out;                     // FILE.png, FILE.svg, FILE.pdf, or "-": standard output
  std::string format;                  // png, svg or pdf; "": out's extension (png for "-")
  std::string title;
  int width = 1000, height = 0;  // pixels (for PDF, 1/100 inch); height 0: from the panels
};

// Writes request.out, complete or not at all (output_file.h: through symlinks, directly
// into a FIFO or device); throws PlotError. gnuplot gets each curve decimated: per column
// (kColumnsPerPixel per pixel of the picture's width) the first, last, least and greatest
// sample and the extremes' neighbours, which draws the picture of every sample (up to
// anti-aliasing: tests/pictures_test.sh) at a fraction of the cost.
// BLOCKFLOW_PLOT_EVERY_SAMPLE=1 (a test hook) gives gnuplot every sample instead.
void draw(const PlotRequest& request);
// Several pictures at once: each CSV read once, one gnuplot process per picture, run
// concurrently (gnuplot's start-up and encoding are most of a small picture's time).
// Returns per request "" or its one error line.
std::vector<std::string> draw_all(const std::vector<PlotRequest>& requests);

// A curve's samples, in time order.
struct Series {
  std::vector<double> t, y;
};
// Per CSV file, per column (by its index after `time`): what the pictures draw.
using SeriesByFile = std::map<std::string, std::map<std::size_t, Series>>;

// The rows of a run as they are logged, kept decimated for the pictures of `requests`
// (drawn from the CSV `file` the run writes, over [start, stop]), so that the pictures
// need not read the CSV back: beside the CSV's writer, a LogSink of its own.
class PictureData final : public LogSink {
 public:
  PictureData(const std::vector<PlotRequest>& requests, std::string file, double start,
              double stop);
  ~PictureData() override;
  void columns(const std::vector<std::string>& names) override;
  void row(double time, std::span<const double> values) override;
  // The decimated series, once the run has ended.
  SeriesByFile series();

 private:
  class Column;
  std::vector<std::string> wanted_;  // column names; none: every column
  bool every_column_ = false;
  std::string file_;
  double start_, stop_;
  long columns_wide_;
  std::vector<std::unique_ptr<Column>> columns_;  // per logged column; null: not drawn
};

// Both of two sinks, row for row.
class BothSinks final : public LogSink {
 public:
  BothSinks(LogSink& a, LogSink& b) : a_(a), b_(b) {}
  void columns(const std::vector<std::string>& names) override {
    a_.columns(names);
    b_.columns(names);
  }
  void row(double time, std::span<const double> values) override {
    a_.row(time, values);
    b_.row(time, values);
  }

 private:
  LogSink &a_, &b_;
};

// gnuplot processes started ahead of the pictures they will draw: made before a run, they
// start up (fonts, terminals: some 0.1 s each) while the simulation runs.
class StartedGnuplots {
 public:
  explicit StartedGnuplots(std::size_t count);  // none when gnuplot is not installed
  ~StartedGnuplots();
  StartedGnuplots(const StartedGnuplots&) = delete;
  StartedGnuplots& operator=(const StartedGnuplots&) = delete;
  // draw_all, with these processes first, then new ones; a file in `known` is not read.
  std::vector<std::string> draw(const std::vector<PlotRequest>& requests,
                                const SeriesByFile& known = {});

 private:
  std::vector<std::unique_ptr<StartedProgram>> started_;
};

// Decimation's columns per pixel of the picture's width (1 drew further from the picture
// of every sample, 4 no closer: tests/pictures_test.sh).
inline constexpr int kColumnsPerPixel = 2;
// The indices of the samples min/max decimation keeps of (x[i], y[i]), x ascending: per
// column of [x0, x1] split in `columns`, its first, last, least and greatest and the
// samples beside those two, ascending.
std::vector<std::size_t> decimated(const std::vector<double>& x, const std::vector<double>& y,
                                   double x0, double x1, long columns);

// The request that draws a diagram's <figure> from the run's CSV, into `directory`.
PlotRequest figure_request(const FigureDefinition& figure, const std::string& csv,
                           const std::string& directory);

// The default height: 600 pixels for one panel, 260 more for each further one.
int default_height(std::size_t panels);

}  // namespace blockflow::runner
