#include "from_file.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string_view>
#include <system_error>

#include "blockflow/error.h"
#include "blockflow/text.h"
#include "choice.h"

namespace blockflow::blocks {
namespace {

namespace fs = std::filesystem;

std::string megabytes(std::uintmax_t bytes) {
  return std::to_string(bytes >> 20) + " MiB";
}

// The whole file, under the diagrams' cap: a path mistyped onto a huge file, a device or a
// pipe gets an error, not the memory or a hang.
std::string read_file(const std::string& path) {
  const std::string what = "cannot read the CSV file '" + path + "': ";
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (!fs::exists(status)) throw BlockError(what + "no such file");
  if (fs::is_directory(status)) throw BlockError(what + "it is a directory");
  if (!fs::is_regular_file(status)) throw BlockError(what + "it is not a regular file");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (!ec && size > kMaxDiagramBytes) {
    throw BlockError(what + "it is larger than " + megabytes(kMaxDiagramBytes) +
                     " (the cap on a diagram and the files it reads)");
  }
  const std::unique_ptr<std::FILE, int (*)(std::FILE*)> in(std::fopen(path.c_str(), "rb"),
                                                           std::fclose);
  if (!in) throw BlockError(what + std::strerror(errno));
  std::string text;
  char piece[1 << 16];
  for (std::size_t n; (n = std::fread(piece, 1, sizeof piece, in.get())) > 0;) {
    text.append(piece, n);
    if (text.size() > kMaxDiagramBytes) {  // grown since its size was read
      throw BlockError(what + "it is larger than " + megabytes(kMaxDiagramBytes));
    }
  }
  if (std::ferror(in.get())) throw BlockError(what + std::strerror(errno));
  return text;
}

std::string_view trimmed(std::string_view s) {
  const std::size_t first = s.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  return s.substr(first, s.find_last_not_of(" \t") - first + 1);
}

// A header's name, without the quotes a spreadsheet may put around it.
std::string_view unquoted(std::string_view s) {
  s = trimmed(s);
  if (s.size() >= 2 && s.front() == '"' && s.back() == '"') s = s.substr(1, s.size() - 2);
  return s;
}

// The cells of one line, split at commas (no quoting: blockflow writes none in its rows).
void split_cells(std::string_view line, std::vector<std::string_view>& cells) {
  cells.clear();
  std::size_t begin = 0;
  while (true) {
    const std::size_t comma = line.find(',', begin);
    cells.push_back(trimmed(line.substr(begin, comma - begin)));
    if (comma == std::string_view::npos) return;
    begin = comma + 1;
  }
}

// A whole cell as a double (a leading '+' allowed); false if it is not one.
// Whether `cell` is a number; `out_of_range` when it is one a double cannot hold (1e400).
bool parse_number(std::string_view cell, double& value, bool* out_of_range = nullptr) {
  if (cell.size() > 1 && cell[0] == '+' && cell[1] != '-') cell.remove_prefix(1);
  const char* last = cell.data() + cell.size();
  const auto [end, ec] = std::from_chars(cell.data(), last, value);
  if (out_of_range != nullptr) *out_of_range = ec == std::errc::result_out_of_range && end == last;
  return !cell.empty() && ec == std::errc() && end == last;
}

// The lines of `text`, numbered from 1, without their end ('\n' or "\r\n").
class Lines {
 public:
  explicit Lines(std::string_view text) : text_(text) {}
  bool next(std::string_view& line) {
    if (at_ >= text_.size()) return false;
    std::size_t end = text_.find('\n', at_);
    if (end == std::string_view::npos) end = text_.size();
    line = text_.substr(at_, end - at_);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    at_ = end + 1;
    ++number_;
    return true;
  }
  int number() const { return number_; }

 private:
  std::string_view text_;
  std::size_t at_ = 0;
  int number_ = 0;
};

std::vector<std::string> column_names(const std::string& text) {
  std::vector<std::string> names = split_trimmed(text, ',');
  for (const std::string& name : names) {
    if (name.empty()) {
      throw BlockError("column names a column of the file, or several separated by commas; '" +
                       text + "' has an empty name");
    }
  }
  return names;
}

}  // namespace

// --- The file ------------------------------------------------------------------------------

std::string resolve_data_path(const std::string& file, const std::string& diagram) {
  const fs::path path(file);
  if (path.is_absolute() || diagram.empty()) return path.lexically_normal().string();
  return (fs::path(diagram).parent_path() / path).lexically_normal().string();
}

TimeSeries read_time_series(const std::string& path, const std::vector<std::string>& columns) {
  const std::string text = read_file(path);
  std::string_view rest = text;
  if (rest.substr(0, 3) == "\xEF\xBB\xBF") rest.remove_prefix(3);  // a spreadsheet's BOM
  Lines lines(rest);
  std::string_view line;
  const std::string needs = "; it needs a header 'time,NAME,...' (as blockflow writes its logs)";
  if (!lines.next(line) || trimmed(line).empty()) {
    throw BlockError("the CSV file '" + path + "' " +
                     (rest.empty() ? "is empty" : "has an empty first line") + needs);
  }
  std::vector<std::string_view> cells;
  split_cells(line, cells);
  double number = 0;
  if (parse_number(cells[0], number)) {
    throw BlockError("the CSV file '" + path + "' has no header: its first line is numbers" +
                     needs);
  }
  std::vector<std::string> header;
  for (std::string_view cell : cells) header.emplace_back(unquoted(cell));
  const std::vector<std::string> names(header.begin() + 1, header.end());  // besides the time
  std::vector<std::size_t> cell_of;  // per column asked for, its cell in a row
  for (const std::string& column : columns) {
    // The time is the first cell, not a column to read.
    if (column == header[0]) {
      throw BlockError("column '" + column + "' of the CSV file '" + path +
                       "' is its time, not a signal to play back" +
                       (names.empty() ? "" : " (columns: " + join(names, ", ") + ")"));
    }
    const auto it = std::find(header.begin() + 1, header.end(), column);
    if (it == header.end()) {
      throw BlockError(
          "the CSV file '" + path + "' has no column '" + column + "'" +
          did_you_mean(column, names) +
          (names.empty() ? " (it has only the time)" : " (columns: " + join(names, ", ") + ")"));
    }
    const auto again = std::find(it + 1, header.end(), column);
    if (again != header.end()) {
      throw BlockError("the CSV file '" + path + "' has two columns named '" + column +
                       "' (columns " + std::to_string(it - header.begin() + 1) + " and " +
                       std::to_string(again - header.begin() + 1) + ")");
    }
    cell_of.push_back(static_cast<std::size_t>(it - header.begin()));
  }

  TimeSeries series;
  bool any_row = false;        // a line besides the header and blank ones
  std::vector<double> values;  // row by row
  // A bad row is reported at its own place in the CSV file (the compiler adds whose it is).
  const auto row_error = [&](const std::string& message) {
    return DiagramError({path, lines.number()}, message);
  };
  while (lines.next(line)) {
    if (trimmed(line).empty()) continue;
    any_row = true;
    split_cells(line, cells);
    if (cells.size() != header.size()) {
      throw row_error("the row has " + std::to_string(cells.size()) +
                      (cells.size() == 1 ? " cell" : " cells") + ", but the header has " +
                      std::to_string(header.size()));
    }
    // A log's row of another rate's signal leaves the columns asked for empty: not a time of
    // theirs. Some empty and some not would need a hold per column: refused.
    const auto is_empty = [&](std::size_t c) { return cells[c].empty(); };
    const std::size_t empty =
        static_cast<std::size_t>(std::count_if(cell_of.begin(), cell_of.end(), is_empty));
    if (empty == cell_of.size()) continue;
    if (empty > 0) {
      const std::size_t blank = *std::find_if(cell_of.begin(), cell_of.end(), is_empty);
      const std::size_t full = *std::find_if_not(cell_of.begin(), cell_of.end(), is_empty);
      throw row_error("column '" + header[blank] + "' is empty but column '" + header[full] +
                      "' is not (signals logged at different rates): read " +
                      "them with a FromFile each");
    }
    const auto parsed = [&](std::size_t c) {
      double v = 0;
      bool out_of_range = false;
      const bool number = parse_number(cells[c], v, &out_of_range);
      if (number && std::isfinite(v)) return v;
      const std::string what = c == 0 ? "the time" : "column '" + header[c] + "'";
      if (cells[c].empty()) throw row_error(what + " is empty");
      throw row_error("'" + std::string(cells[c]) + "' in " + what + " is not " +
                      (out_of_range ? "within a double's range"
                       : number     ? "finite"
                                    : "a number"));
    };
    const double t = parsed(0);
    if (!series.times.empty() && t < series.times.back()) {
      throw row_error("the time " + number_text(t) + " is before the previous row's " +
                      number_text(series.times.back()) +
                      ": the times must not decrease (two rows at one time make a jump)");
    }
    series.times.push_back(t);
    for (std::size_t c : cell_of) values.push_back(parsed(c));
  }
  if (series.times.empty()) {
    throw BlockError("the CSV file '" + path + "' has no rows" +
                     (any_row ? " with values in the columns asked for" : "") +
                     ", only its header");
  }
  series.values =
      Eigen::Map<const Eigen::MatrixXd>(values.data(), static_cast<Eigen::Index>(columns.size()),
                                        static_cast<Eigen::Index>(series.times.size()));
  return series;
}

// --- FromFile ------------------------------------------------------------------------------

FromFile::FromFile(TimeSeries series, Interpolation interpolation, Extrapolation extrapolation)
    : times_(std::move(series.times)),
      values_(std::move(series.values)),
      interpolation_(interpolation),
      extrapolation_(extrapolation) {
  if (times_.empty() || values_.cols() != static_cast<Eigen::Index>(times_.size()) ||
      values_.rows() < 1) {
    throw BlockError("a FromFile needs at least one row and one column");
  }
  declare_output("y", static_cast<int>(values_.rows()));
  declare_sample_time(SampleTime::continuous());
}

void FromFile::configure(Configuration& config) {
  // The segment chosen at the last major step, and t minus the time that ends it. Left to
  // the step control, a kink would be smeared and a jump cost many rejected steps.
  config.set_mode_count(1);
  config.set_zero_crossing_count(1);
}

int FromFile::segment(double t, bool major) const {
  const auto after = major ? std::upper_bound(times_.begin(), times_.end(), t)
                           : std::lower_bound(times_.begin(), times_.end(), t);
  return static_cast<int>(after - times_.begin());
}

void FromFile::output(Context& c) const {
  const double t = c.time();
  const int n = static_cast<int>(times_.size());
  // The stages of an error-controlled step keep the segment of the major step before them
  // (past its end, a segment goes on along its line).
  const int k = c.hold_mode() ? static_cast<int>(c.modes()[0]) : segment(t, c.major_step());
  if (c.major_step()) c.modes()[0] = k;
  auto y = c.output(0);
  // Outside the times: before the first, or from the last on. A major step at the last
  // time sees what follows it, as at every time of the file (the step after it starts from
  // that value): with extrapolation zero, 0; with error, the last row (t is still in range).
  if (k == 0 || k == n) {
    if (extrapolation_ == Extrapolation::kError && c.major_step() &&
        (k == 0 || t > times_.back())) {
      throw BlockError(
          std::string(k == 0 ? "before the file's first time, " : "past the file's last time, ") +
          number_text(k == 0 ? times_.front() : times_.back()) +
          " (extrapolation=\"error\"; \"hold\" or \"zero\" would go on)");
    }
    if (extrapolation_ == Extrapolation::kZero) {
      y.setZero();
    } else {
      y = values_.col(k == 0 ? 0 : n - 1);
    }
    return;
  }
  if (interpolation_ == Interpolation::kZoh) {
    y = values_.col(k - 1);  // the last row at or before t
    return;
  }
  const double t0 = times_[k - 1], t1 = times_[k];  // t0 < t1: equal times are never a segment
  const double f = (t - t0) / (t1 - t0);
  for (int i = 0; i < y.size(); ++i) y[i] = std::lerp(values_(i, k - 1), values_(i, k), f);
}

void FromFile::zero_crossings(Context& c, std::span<double> g) const {
  const auto k = static_cast<std::size_t>(c.modes()[0]);
  g[0] = k < times_.size() ? c.time() - times_[k] : -1;  // after the last time: none ahead
}

// --- Registration --------------------------------------------------------------------------

void register_from_file_blocks(BlockRegistry& registry) {
  using K = ParameterKind;
  registry.add(
      {"FromFile",
       "columns of a CSV file (a header 'time,NAME,...' as blockflow's logs) played back: "
       "interpolated linearly between the file's times, or held from the last row at or "
       "before t (zoh); each time located exactly (as Simulink's From File)",
       {{"file", K::kText, std::nullopt,
         "the CSV file, relative to the diagram's directory; read once, when the diagram "
         "compiles; rows with equal times make a jump"},
        {"column", K::kText, std::nullopt,
         "the column to play, or several separated by commas: y's elements in that order"},
        {"interpolation", K::kText, "linear",
         "linear, or zoh (the value of the last row at or before t)"},
        {"extrapolation", K::kText, "hold",
         "before the first time and after the last: hold (the first or last row), zero (0 "
         "from the last time on, at it too, as the value after it), or error (the run stops, "
         "naming the time)"}},
       {},
       {{"y", "the columns at t, as wide as the columns named"}},
       [](const ParameterValues& p) {
         const auto interpolation = choice_of<FromFile::Interpolation>(
             "interpolation", p.text("interpolation"), {"linear", "zoh"});
         const auto extrapolation = choice_of<FromFile::Extrapolation>(
             "extrapolation", p.text("extrapolation"), {"hold", "zero", "error"});
         const std::vector<std::string> columns = column_names(p.text("column"));
         const std::string& file = p.text("file");
         if (trimmed(file).empty()) throw BlockError("file is empty: name a CSV file");
         return std::make_unique<FromFile>(
             read_time_series(resolve_data_path(file, p.where().file), columns), interpolation,
             extrapolation);
       },
       "t minus the file's next time"});
}

}  // namespace blockflow::blocks
