#include "plot.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "blockflow/text.h"
#include "external_tools.h"

namespace blockflow::runner {
namespace {

// A gnuplot string literal.
std::string gnuplot_string(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string extension_of(const std::string& path) {
  const std::size_t dot = path.rfind('.');
  const std::size_t slash = path.rfind('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot + 1);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

std::string stem_of(const std::string& path) {
  const std::size_t slash = path.rfind('/');
  std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  const std::size_t dot = name.rfind('.');
  return dot == std::string::npos ? name : name.substr(0, dot);
}

// The columns after `time` of a CSV written by blockflow.
std::vector<std::string> columns_of(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw PlotError(file + ": error: cannot read: " + std::strerror(errno));
  std::string header;
  std::getline(in, header);
  std::vector<std::string> columns;
  std::stringstream fields(header);
  std::string field;
  while (std::getline(fields, field, ',')) columns.push_back(field);
  if (columns.empty() || columns[0] != "time") {
    throw PlotError(file + ":1: error: not a blockflow CSV: the first column is not 'time'");
  }
  columns.erase(columns.begin());
  if (columns.empty()) throw PlotError(file + ":1: error: the CSV has no signal to plot");
  return columns;
}

struct Curve {
  std::size_t file;
  std::string column, title;
};

// A panel's curves: an unqualified signal from every file, "STEM:signal" from the file
// named STEM only (pid_lugre:y from results/pid_lugre.csv).
std::vector<Curve> curves_of(const PlotRequest& r, const Panel& panel,
                             const std::vector<std::vector<std::string>>& columns) {
  std::vector<Curve> curves;
  const std::vector<std::string> signals = panel.signals.empty() ? columns[0] : panel.signals;
  const bool several = r.csv_files.size() > 1;
  for (const std::string& signal : signals) {
    const std::size_t colon = signal.find(':');
    const std::string stem = colon == std::string::npos ? "" : signal.substr(0, colon);
    const std::string column = colon == std::string::npos ? signal : signal.substr(colon + 1);
    bool any_file = false;
    for (std::size_t f = 0; f < r.csv_files.size(); ++f) {
      if (!stem.empty() && stem_of(r.csv_files[f]) != stem) continue;
      any_file = true;
      if (panel.signals.empty() && f > 0) continue;  // "every column" means the first file's
      bool found = false;
      for (const std::string& c : columns[f]) found = found || c == column;
      if (!found) {
        throw PlotError(r.csv_files[f] + ":1: error: no column '" + column + "'" +
                        did_you_mean(column, columns[f]) + " (columns: " + join(columns[f], ", ") +
                        ")");
      }
      curves.push_back({f, column, several ? stem_of(r.csv_files[f]) + ": " + column : column});
    }
    if (!any_file) {
      std::vector<std::string> stems;
      for (const std::string& file : r.csv_files) stems.push_back(stem_of(file));
      throw PlotError("blockflow: error: '" + signal + "' names no CSV given: " + stem +
                      " is not one of " + join(stems, ", "));
    }
  }
  return curves;
}

std::string terminal_for(const std::string& out, int width, int height) {
  const std::string ext = extension_of(out);
  const std::string size = std::to_string(width) + "," + std::to_string(height);
  if (ext == "png") return "pngcairo size " + size + " font \",10\" noenhanced";
  if (ext == "svg") return "svg size " + size + " font \"sans,10\" noenhanced background \"white\"";
  if (ext == "pdf") {
    return "pdfcairo size " + std::to_string(width / 100.0) + "in," +
           std::to_string(height / 100.0) + "in font \",9\" noenhanced";
  }
  throw PlotError("blockflow: error: cannot plot to '" + out +
                  "': write FILE.png, FILE.svg or FILE.pdf");
}

std::string script_for(const PlotRequest& r, const std::vector<std::vector<std::string>>& columns,
                       const std::string& partial) {
  const int height = r.height > 0 ? r.height : default_height(r.panels.size());
  std::ostringstream s;
  s << "set terminal " << terminal_for(r.out, r.width, height) << "\n"
    << "set output " << gnuplot_string(partial) << "\n"
    << "set datafile separator \",\"\n"
    << "set datafile columnheaders\n"
    << "set grid\nset key top right\n";
  const bool stacked = r.panels.size() > 1;
  if (stacked) {
    s << "set multiplot layout " << r.panels.size() << ",1";
    if (!r.title.empty()) s << " title " << gnuplot_string(r.title);
    s << "\n";
  } else if (!r.title.empty()) {
    s << "set title " << gnuplot_string(r.title) << "\n";
  }
  for (std::size_t p = 0; p < r.panels.size(); ++p) {
    const Panel& panel = r.panels[p];
    if (stacked) s << "set title " << gnuplot_string(panel.title) << "\n";
    s << "set ylabel " << gnuplot_string(panel.ylabel) << "\n";
    if (panel.yrange) {
      s << "set yrange [" << number_text(panel.yrange->first) << ":"
        << number_text(panel.yrange->second) << "]\n";
    } else {
      s << "set autoscale y\n";
    }
    s << "set xlabel " << gnuplot_string(p + 1 == r.panels.size() ? "t [s]" : "") << "\n";
    std::string curves;
    for (const Curve& curve : curves_of(r, panel, columns)) {
      if (!curves.empty()) curves += ", \\\n     ";
      // A column by name: rows where it is empty (not due) are skipped, not zero.
      curves += gnuplot_string(r.csv_files[curve.file]) +
                " using 1:" + gnuplot_string(curve.column) + " with lines lw 1.5 title " +
                gnuplot_string(curve.title);
    }
    s << "plot " << curves << "\n";
  }
  if (stacked) s << "unset multiplot\n";
  s << "set output\n";
  return s.str();
}

}  // namespace

int default_height(std::size_t panels) {
  return panels <= 1 ? 600 : 600 + 260 * static_cast<int>(panels - 1);
}

void draw(const PlotRequest& r) {
  if (r.csv_files.empty()) throw PlotError("blockflow: error: no CSV file to plot");
  if (r.panels.empty()) throw PlotError("blockflow: error: nothing to plot");
  if (!(r.width > 0 && r.width <= 20000 && r.height >= 0 && r.height <= 20000)) {
    throw PlotError("blockflow: error: the picture's size must be 1 to 20000 pixels a side");
  }
  std::vector<std::vector<std::string>> columns;
  for (const std::string& file : r.csv_files) columns.push_back(columns_of(file));
  const std::string partial = r.out + ".partial";
  const std::string script = script_for(r, columns, partial);  // checks the extension first

  const std::string gnuplot = find_program("gnuplot", "BLOCKFLOW_GNUPLOT");
  if (gnuplot.empty()) {
    throw PlotError(
        "blockflow: error: plotting needs gnuplot, which is not installed (not on PATH); "
        "install it, e.g. apt-get install gnuplot-nox");
  }
  std::string message;
  if (run_program(gnuplot, {"-"}, script, message) != 0) {
    std::remove(partial.c_str());
    throw PlotError("blockflow: error: gnuplot failed drawing " + r.out +
                    (message.empty() ? "" : ": " + message));
  }
  struct stat info {};
  if (stat(partial.c_str(), &info) != 0 || info.st_size == 0) {
    std::remove(partial.c_str());
    throw PlotError("blockflow: error: gnuplot wrote nothing to " + r.out);
  }
  if (std::rename(partial.c_str(), r.out.c_str()) != 0) {
    std::remove(partial.c_str());
    throw PlotError(r.out + ": error: cannot write: " + std::strerror(errno));
  }
}

PlotRequest figure_request(const FigureDefinition& figure, const std::string& csv,
                           const std::string& directory) {
  PlotRequest r;
  r.csv_files = {csv};
  r.out =
      figure.file.front() == '/' || directory.empty() ? figure.file : directory + "/" + figure.file;
  r.title = figure.title;
  for (const PlotDefinition& plot : figure.plots) {
    r.panels.push_back({plot.signals, plot.ylabel, plot.title, plot.yrange});
  }
  return r;
}

}  // namespace blockflow::runner
