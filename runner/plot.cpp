#include "plot.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string_view>
#include <thread>

#include "blockflow/text.h"
#include "external_tools.h"
#include "output_file.h"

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
  if (!in) throw PlotError("blockflow: error: cannot read " + file + ": " + std::strerror(errno));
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

// png, svg or pdf: the request's format, or its file's extension ("-": png).
std::string format_of(const PlotRequest& r) {
  std::string format = r.format;
  if (format.empty()) format = r.out == "-" ? "png" : extension_of(r.out);
  if (format != "png" && format != "svg" && format != "pdf") {
    if (!r.format.empty()) {
      throw PlotError("blockflow: error: cannot plot as '" + r.format + "': png, svg or pdf");
    }
    throw PlotError("blockflow: error: cannot plot to '" + r.out +
                    "': write FILE.png, FILE.svg or FILE.pdf");
  }
  return format;
}

std::string terminal_for(const std::string& format, int width, int height) {
  const std::string size = std::to_string(width) + "," + std::to_string(height);
  if (format == "png") return "pngcairo size " + size + " font \",10\" noenhanced";
  if (format == "svg") {
    return "svg size " + size + " font \"sans,10\" noenhanced background \"white\"";
  }
  return "pdfcairo size " + std::to_string(width / 100.0) + "in," + std::to_string(height / 100.0) +
         "in font \",9\" noenhanced";
}

// A CSV cell's number; `ok` false for an empty or unreadable one.
double parsed(const char* begin, const char* end, bool& ok) {
  double value = 0;
  const auto [at, error] = std::from_chars(begin, end, value);
  ok = error == std::errc() && at == end && std::isfinite(value);
  return value;
}

// The rows from `at` (the start of a line) to `end`: the series of the `wanted` columns (by
// index after time). A row whose cell is empty (a log not due) is left out of that
// column's series, as gnuplot leaves it out of a line.
std::map<std::size_t, Series> parse_rows(const char* at, const char* const end,
                                         const std::set<std::size_t>& wanted) {
  std::map<std::size_t, Series> series;
  const auto rows = static_cast<std::size_t>(std::count(at, end, '\n')) + 1;
  const std::size_t last = wanted.empty() ? 0 : *wanted.rbegin();
  std::vector<Series*> by_column(last + 1, nullptr);  // by index after time; null: not drawn
  for (std::size_t w : wanted) {
    Series& s = series[w];
    s.t.reserve(rows);
    s.y.reserve(rows);
    by_column[w] = &s;
  }
  while (at < end) {
    const char* row = at;
    const void* newline = std::memchr(row, '\n', static_cast<std::size_t>(end - row));
    const char* row_end = newline == nullptr ? end : static_cast<const char*>(newline);
    at = row_end + 1;
    if (row_end > row && row_end[-1] == '\r') --row_end;
    if (row == row_end || *row == '#') continue;  // "# blockflow: incomplete: ..."
    const char* comma = std::find(row, row_end, ',');
    bool ok = false;
    const double t = parsed(row, comma, ok);
    if (!ok) continue;
    for (std::size_t column = 0; comma != row_end && column <= last; ++column) {
      const char* cell = comma + 1;
      comma = std::find(cell, row_end, ',');
      Series* s = by_column[column];
      if (s == nullptr || cell == comma) continue;
      const double y = parsed(cell, comma, ok);
      if (!ok) continue;
      s->t.push_back(t);
      s->y.push_back(y);
    }
  }
  return series;
}

// The series of `wanted` columns (by index after time) of a blockflow CSV, read once,
// mapped, its rows parsed in parallel parts (`plot` of a long CSV waits for this; a run's
// figures do not read their CSV back: PictureData).
std::map<std::size_t, Series> read_series(const std::string& file,
                                          const std::set<std::size_t>& wanted) {
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  struct stat info {};
  if (fd < 0 || fstat(fd, &info) != 0) {
    const int saved = errno;
    if (fd >= 0) ::close(fd);
    throw PlotError("blockflow: error: cannot read " + file + ": " + std::strerror(saved));
  }
  const std::size_t size = static_cast<std::size_t>(info.st_size);
  void* mapped =
      size == 0 ? nullptr : mmap(nullptr, size, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
  ::close(fd);
  if (mapped == MAP_FAILED) {
    throw PlotError("blockflow: error: cannot read " + file + ": " + std::strerror(errno));
  }
  struct Unmap {
    void* at;
    std::size_t size;
    ~Unmap() {
      if (at != nullptr) munmap(at, size);
    }
  } unmap{mapped, size};
  const char* const begin = static_cast<const char*>(mapped);
  const char* const end = begin + size;
  const char* at = size == 0 ? end : std::find(begin, end, '\n');  // past the header
  if (at != end) ++at;
  // Parts of at least 4 MB, at line boundaries, one thread each.
  const std::size_t most = std::clamp<std::size_t>(std::thread::hardware_concurrency(), 1, 8);
  const std::size_t parts =
      std::clamp<std::size_t>(static_cast<std::size_t>(end - at) / (4u << 20), 1, most);
  std::vector<const char*> bounds{at};
  for (std::size_t p = 1; p < parts; ++p) {
    const char* cut = at + static_cast<std::size_t>(end - at) * p / parts;
    cut = std::find(std::max(cut, bounds.back()), end, '\n');
    bounds.push_back(cut == end ? end : cut + 1);
  }
  bounds.push_back(end);
  std::vector<std::map<std::size_t, Series>> parsed_parts(parts);
  {
    std::vector<std::thread> threads;
    for (std::size_t p = 1; p < parts; ++p) {
      threads.emplace_back(
          [&, p] { parsed_parts[p] = parse_rows(bounds[p], bounds[p + 1], wanted); });
    }
    parsed_parts[0] = parse_rows(bounds[0], bounds[1], wanted);
    for (std::thread& t : threads) t.join();
  }
  std::map<std::size_t, Series> series = std::move(parsed_parts[0]);
  for (std::size_t p = 1; p < parts; ++p) {
    for (auto& [column, part] : parsed_parts[p]) {
      Series& whole = series[column];
      whole.t.insert(whole.t.end(), part.t.begin(), part.t.end());
      whole.y.insert(whole.y.end(), part.y.begin(), part.y.end());
    }
  }
  return series;
}

void append_number(std::string& out, double value) {
  char text[32];
  const auto result = std::to_chars(text, text + sizeof text, value);  // exact, shortest
  out.append(text, result.ptr);
}

bool every_sample() {
  const char* hook = std::getenv("BLOCKFLOW_PLOT_EVERY_SAMPLE");
  return hook != nullptr && std::string(hook) == "1";
}

// A request checked, before any data is read: its files' columns, its curves, its format.
struct Prepared {
  std::vector<std::vector<std::string>> columns;  // per file
  std::vector<std::vector<Curve>> curves;         // per panel
  std::string format;
};

// Every column a request's curves draw: what read_series reads, per file.
using Wanted = std::map<std::string, std::set<std::size_t>>;
using Data = SeriesByFile;

std::size_t index_of(const std::vector<std::string>& names, const std::string& column) {
  return static_cast<std::size_t>(std::find(names.begin(), names.end(), column) - names.begin());
}

Prepared prepare(const PlotRequest& r, Wanted& wanted) {
  if (r.csv_files.empty()) throw PlotError("blockflow: error: no CSV file to plot");
  if (r.panels.empty()) throw PlotError("blockflow: error: nothing to plot");
  if (!(r.width > 0 && r.width <= 20000 && r.height >= 0 && r.height <= 20000)) {
    throw PlotError("blockflow: error: the picture's size must be 1 to 20000 pixels a side");
  }
  Prepared p;
  for (const std::string& file : r.csv_files) p.columns.push_back(columns_of(file));
  for (const Panel& panel : r.panels) p.curves.push_back(curves_of(r, panel, p.columns));
  p.format = format_of(r);
  for (const auto& panel : p.curves) {
    for (const Curve& c : panel) {
      wanted[r.csv_files[c.file]].insert(index_of(p.columns[c.file], c.column));
    }
  }
  return p;
}

// The whole gnuplot script: each curve's points as an inline data block (decimated), then
// the panels. `output` is where gnuplot writes.
std::string script_for(const PlotRequest& r, const Prepared& prepared, const Data& data,
                       const std::string& output) {
  const int height = r.height > 0 ? r.height : default_height(r.panels.size());
  const std::vector<std::vector<Curve>>& curves = prepared.curves;
  auto series_of = [&](const Curve& c) -> const Series& {
    return data.at(r.csv_files[c.file]).at(index_of(prepared.columns[c.file], c.column));
  };

  std::string s;
  s += "set terminal " + terminal_for(prepared.format, r.width, height) + "\n";
  s += "set datafile separator \",\"\n";
  // The data blocks: the panel's time span split in columns, kColumnsPerPixel a pixel of
  // the picture's width (the plot area is narrower, so a column is at most half a pixel:
  // 4 a pixel measured no closer to the picture of every sample than 2).
  const long columns_wide = static_cast<long>(kColumnsPerPixel) * r.width;
  int block = 0;
  for (const std::vector<Curve>& panel : curves) {
    double x0 = INFINITY, x1 = -INFINITY;
    for (const Curve& c : panel) {
      const Series& d = series_of(c);
      if (!d.t.empty()) x0 = std::min(x0, d.t.front()), x1 = std::max(x1, d.t.back());
    }
    for (const Curve& c : panel) {
      const Series& d = series_of(c);
      s += "$d" + std::to_string(block++) + " << EOD\n";
      auto point = [&](std::size_t i) {
        append_number(s, d.t[i]);
        s += ',';
        append_number(s, d.y[i]);
        s += '\n';
      };
      if (every_sample()) {
        for (std::size_t i = 0; i < d.t.size(); ++i) point(i);
      } else {
        for (std::size_t i : decimated(d.t, d.y, x0, x1, columns_wide)) point(i);
      }
      s += "EOD\n";
    }
  }
  s += "set output " + gnuplot_string(output) + "\n";
  s += "set grid\nset key top right\n";
  const bool stacked = r.panels.size() > 1;
  if (stacked) {
    s += "set multiplot layout " + std::to_string(r.panels.size()) + ",1";
    if (!r.title.empty()) s += " title " + gnuplot_string(r.title);
    s += "\n";
  } else if (!r.title.empty()) {
    s += "set title " + gnuplot_string(r.title) + "\n";
  }
  block = 0;
  for (std::size_t p = 0; p < r.panels.size(); ++p) {
    const Panel& panel = r.panels[p];
    if (stacked) s += "set title " + gnuplot_string(panel.title) + "\n";
    s += "set ylabel " + gnuplot_string(panel.ylabel) + "\n";
    if (panel.yrange) {
      s += "set yrange [" + number_text(panel.yrange->first) + ":" +
           number_text(panel.yrange->second) + "]\n";
    } else {
      s += "set autoscale y\n";
    }
    s += "set xlabel " + gnuplot_string(p + 1 == r.panels.size() ? "t [s]" : "") + "\n";
    std::string plot;
    for (const Curve& curve : curves[p]) {
      if (!plot.empty()) plot += ", \\\n     ";
      plot += "$d" + std::to_string(block++) + " using 1:2 with lines lw 1.5 title " +
              gnuplot_string(curve.title);
    }
    s += "plot " + plot + "\n";
  }
  if (stacked) s += "unset multiplot\n";
  s += "set output\n";
  return s;
}

}  // namespace

int default_height(std::size_t panels) {
  return panels <= 1 ? 600 : 600 + 260 * static_cast<int>(panels - 1);
}

namespace {

// The samples [first, last] of one column: appends the indices decimation keeps.
void keep_of_column(const std::vector<double>& y, std::size_t first, std::size_t last,
                    std::vector<std::size_t>& kept) {
  std::size_t low = first, high = first;
  for (std::size_t i = first + 1; i <= last; ++i) {
    if (y[i] < y[low]) low = i;
    if (y[i] > y[high]) high = i;
  }
  // The extremes' neighbours too: a one-sample spike keeps its steep flanks (without
  // them its flanks would lean across the column, and anti-aliasing would show it).
  const std::size_t a = std::min(low, high), b = std::max(low, high);
  const std::size_t keep[8] = {
      first, a > first ? a - 1 : a, a,   std::min(a + 1, last), b > first ? b - 1 : b,
      b,     std::min(b + 1, last), last};
  for (std::size_t i : keep) {
    if (kept.empty() || kept.back() < i) kept.push_back(i);
  }
}

// The column of [x0, x1] split in `columns` that x falls in.
long column_of(double x, double x0, double x1, long columns) {
  const double scale = static_cast<double>(columns) / (x1 - x0);
  return std::clamp(static_cast<long>(std::floor((x - x0) * scale)), 0L, columns - 1);
}

}  // namespace

std::vector<std::size_t> decimated(const std::vector<double>& x, const std::vector<double>& y,
                                   double x0, double x1, long columns) {
  std::vector<std::size_t> kept;
  const std::size_t n = x.size();
  if (n <= 4 || !(x1 > x0) || columns < 1) {
    for (std::size_t i = 0; i < n; ++i) kept.push_back(i);
    return kept;
  }
  for (std::size_t first = 0; first < n;) {
    const long column = column_of(x[first], x0, x1, columns);
    std::size_t last = first;
    while (last + 1 < n && column_of(x[last + 1], x0, x1, columns) == column) ++last;
    keep_of_column(y, first, last, kept);
    first = last + 1;
  }
  return kept;
}

// One logged column's decimation as its samples come: those of the current column of
// the picture are held, and decimated as decimated() does once the next column begins
// (decimated() keeps the same samples of the result: the pictures draw it unchanged).
class PictureData::Column {
 public:
  Column(double x0, double x1, long columns) : x0_(x0), x1_(x1), columns_(columns) {}
  void add(double t, double y) {
    // A run of no length: nothing to split, every sample kept.
    const long column = x1_ > x0_ ? column_of(t, x0_, x1_, columns_) : -1;
    if (!held_.t.empty() && column != column_) flush();
    column_ = column;
    held_.t.push_back(t);
    held_.y.push_back(y);
  }
  Series finish() {
    flush();
    return std::move(kept_);
  }

 private:
  void flush() {
    if (held_.t.empty()) return;
    indices_.clear();
    if (column_ < 0) {
      for (std::size_t i = 0; i < held_.t.size(); ++i) indices_.push_back(i);
    } else {
      keep_of_column(held_.y, 0, held_.t.size() - 1, indices_);
    }
    for (std::size_t i : indices_) {
      kept_.t.push_back(held_.t[i]);
      kept_.y.push_back(held_.y[i]);
    }
    held_.t.clear();
    held_.y.clear();
  }

  double x0_, x1_;
  long columns_;
  long column_ = 0;
  Series held_, kept_;
  std::vector<std::size_t> indices_;
};

PictureData::PictureData(const std::vector<PlotRequest>& requests, std::string file, double start,
                         double stop)
    : file_(std::move(file)), start_(start), stop_(stop) {
  int width = 1;
  for (const PlotRequest& r : requests) {
    width = std::max(width, r.width);
    for (const Panel& panel : r.panels) {
      every_column_ |= panel.signals.empty();
      wanted_.insert(wanted_.end(), panel.signals.begin(), panel.signals.end());
    }
  }
  columns_wide_ = static_cast<long>(kColumnsPerPixel) * width;
}

PictureData::~PictureData() = default;

void PictureData::columns(const std::vector<std::string>& names) {
  columns_.clear();
  for (const std::string& name : names) {
    const bool drawn =
        every_column_ || std::find(wanted_.begin(), wanted_.end(), name) != wanted_.end();
    columns_.push_back(drawn ? std::make_unique<Column>(start_, stop_, columns_wide_) : nullptr);
  }
}

void PictureData::row(double time, std::span<const double> values) {
  for (std::size_t i = 0; i < columns_.size() && i < values.size(); ++i) {
    // A column not due is empty in the CSV: left out of its line, as gnuplot leaves it.
    if (columns_[i] != nullptr && !std::isnan(values[i])) columns_[i]->add(time, values[i]);
  }
}

SeriesByFile PictureData::series() {
  SeriesByFile by_file;
  std::map<std::size_t, Series>& series = by_file[file_];
  for (std::size_t i = 0; i < columns_.size(); ++i) {
    if (columns_[i] != nullptr) series[i] = columns_[i]->finish();
  }
  return by_file;
}

namespace {

// gnuplot draws one prepared request, its data read; throws PlotError.
void render(const PlotRequest& r, const Prepared& prepared, const Data& data,
            std::unique_ptr<StartedProgram> started) {
  const std::string gnuplot = find_program("gnuplot", "BLOCKFLOW_GNUPLOT");
  if (gnuplot.empty()) {
    throw PlotError(
        "blockflow: error: plotting needs gnuplot, which is not installed (not on PATH); "
        "install it, e.g. apt-get install gnuplot-nox");
  }
  const std::string shown = r.out == "-" ? "standard output" : r.out;
  OutputFile out(r.out);
  if (!out.error().empty()) {
    throw PlotError("blockflow: error: cannot write " + shown + ": " + out.error());
  }
  const std::string written = out.path_for_program();
  if (written.empty()) throw PlotError("blockflow: error: cannot make a temporary file");
  // Throws for an unknown column; `out` then removes what it made.
  const std::string script = script_for(r, prepared, data, written);
  // A file, not standard input: gnuplot reads its standard input a byte at a time.
  std::string script_file =
      (std::filesystem::temp_directory_path() / "blockflow-plot-XXXXXX").string();
  const int fd = mkstemp(script_file.data());
  bool written_script = fd >= 0;
  if (fd >= 0) {
    written_script = write(fd, script.data(), script.size()) == static_cast<ssize_t>(script.size());
    written_script = close(fd) == 0 && written_script;
  }
  if (!written_script) {
    if (fd >= 0) std::remove(script_file.c_str());
    throw PlotError("blockflow: error: cannot write gnuplot's script to " +
                    std::filesystem::temp_directory_path().string() + ": " + std::strerror(errno));
  }
  if (started == nullptr)
    started = std::make_unique<StartedProgram>(gnuplot, std::vector<std::string>{});
  std::string message;
  const int status = started->finish("load " + gnuplot_string(script_file) + "\n", message);
  std::remove(script_file.c_str());
  if (status != 0) {
    out.discard();
    throw PlotError("blockflow: error: gnuplot failed drawing " + shown +
                    (message.empty() ? "" : ": " + message));
  }
  struct stat info {};
  if (stat(written.c_str(), &info) != 0 || info.st_size == 0) {
    out.discard();
    throw PlotError("blockflow: error: gnuplot wrote nothing to " + shown);
  }
  if (!out.commit()) {
    throw PlotError("blockflow: error: cannot write " + shown + ": " + std::strerror(errno));
  }
}

}  // namespace

std::vector<std::string> draw_all(const std::vector<PlotRequest>& requests) {
  StartedGnuplots gnuplots(requests.size());  // starting up while the data is read
  return gnuplots.draw(requests);
}

StartedGnuplots::StartedGnuplots(std::size_t count) {
  const std::string gnuplot = find_program("gnuplot", "BLOCKFLOW_GNUPLOT");
  if (gnuplot.empty()) return;
  // A picture drawn to nowhere first: cairo, pango and the fonts load (about 0.04 s) while
  // the simulation runs, not once the picture's data is there.
  const std::string warm_up =
      "set terminal pngcairo size 64,64 font \",10\" noenhanced\nset output \"/dev/null\"\n"
      "plot 0 notitle\nset output\nreset\n";
  for (std::size_t i = 0; i < count; ++i) {
    started_.push_back(
        std::make_unique<StartedProgram>(gnuplot, std::vector<std::string>{}, warm_up, true));
  }
}

StartedGnuplots::~StartedGnuplots() = default;

std::vector<std::string> StartedGnuplots::draw(const std::vector<PlotRequest>& requests,
                                               const SeriesByFile& known) {
  std::vector<std::string> errors(requests.size());
  std::vector<Prepared> prepared(requests.size());
  Wanted wanted;
  for (std::size_t i = 0; i < requests.size(); ++i) {
    try {
      prepared[i] = prepare(requests[i], wanted);
    } catch (const PlotError& e) {
      errors[i] = e.what();
    }
  }
  // Each CSV read once, for every picture drawn from it (unless its rows are known).
  Data data = known;
  for (const auto& [file, columns] : wanted) {
    if (known.count(file) != 0) continue;
    try {
      data[file] = read_series(file, columns);
    } catch (const PlotError& e) {
      for (std::size_t i = 0; i < requests.size(); ++i) {
        const auto& files = requests[i].csv_files;
        if (errors[i].empty() && std::find(files.begin(), files.end(), file) != files.end()) {
          errors[i] = e.what();
        }
      }
    }
  }
  std::vector<std::unique_ptr<StartedProgram>> started(requests.size());
  for (std::size_t i = 0; i < requests.size() && !started_.empty(); ++i) {
    started[i] = std::move(started_.back());
    started_.pop_back();
  }
  std::vector<std::thread> drawing;
  for (std::size_t i = 0; i < requests.size(); ++i) {
    if (!errors[i].empty()) continue;
    drawing.emplace_back([&, i] {
      try {
        render(requests[i], prepared[i], data, std::move(started[i]));
      } catch (const std::exception& e) {
        errors[i] = e.what();
      }
    });
  }
  for (std::thread& t : drawing) t.join();
  return errors;
}

void draw(const PlotRequest& request) {
  const std::vector<std::string> errors = draw_all({request});
  if (!errors[0].empty()) throw PlotError(errors[0]);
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
