#include "blockflow/text.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>

namespace blockflow {

std::string number_text(double value) {
  char text[48];
  return std::string(text, double_to_chars(text, value));
}

namespace {

// Optimal string alignment distance, case-insensitive: an insertion, a deletion, a
// substitution or a swap of neighbours ("Gian" for "Gain") costs one.
int edit_distance(std::string_view a, std::string_view b) {
  auto same = [](char x, char y) {
    return std::tolower(static_cast<unsigned char>(x)) ==
           std::tolower(static_cast<unsigned char>(y));
  };
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<int>> d(n + 1, std::vector<int>(m + 1));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = static_cast<int>(i);
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = static_cast<int>(j);
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      d[i][j] = std::min(
          {d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (same(a[i - 1], b[j - 1]) ? 0 : 1)});
      if (i > 1 && j > 1 && same(a[i - 1], b[j - 2]) && same(a[i - 2], b[j - 1])) {
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    }
  }
  return d[n][m];
}

}  // namespace

std::vector<std::string> close_matches(std::string_view name,
                                       const std::vector<std::string>& candidates) {
  const int limit = std::max<int>(1, static_cast<int>(name.size()) / 3);
  std::vector<std::pair<int, std::string>> scored;
  for (const std::string& c : candidates) {
    const int d = edit_distance(name, c);
    if (d <= limit) scored.emplace_back(d, c);
  }
  std::stable_sort(scored.begin(), scored.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  // Only the closest: "blok" suggests 'block', not also 'log'.
  std::vector<std::string> out;
  for (std::size_t i = 0; i < scored.size() && i < 3 && scored[i].first == scored[0].first; ++i) {
    out.push_back(scored[i].second);
  }
  if (!out.empty() || name.size() < 3) return out;
  // Else an abbreviation: "freq" for 'frequency', "amp" for 'amplitude'.
  for (const std::string& c : candidates) {
    if (out.size() < 3 && c.size() > name.size() && c.starts_with(name)) out.push_back(c);
  }
  return out;
}

std::string did_you_mean(std::string_view name, const std::vector<std::string>& candidates) {
  const std::vector<std::string> matches = close_matches(name, candidates);
  if (matches.empty()) return "";
  std::string text = "; did you mean ";
  for (std::size_t i = 0; i < matches.size(); ++i) {
    if (i > 0) text += i + 1 == matches.size() ? " or " : ", ";
    text += "'" + matches[i] + "'";
  }
  return text + "?";
}

std::vector<std::string> split_trimmed(std::string_view text, char separator) {
  std::vector<std::string> pieces;
  std::size_t begin = 0;
  while (begin <= text.size()) {
    std::size_t end = text.find(separator, begin);
    if (end == std::string_view::npos) end = text.size();
    std::string_view piece = text.substr(begin, end - begin);
    const std::size_t first = piece.find_first_not_of(" \t");
    piece = first == std::string_view::npos
                ? std::string_view()
                : piece.substr(first, piece.find_last_not_of(" \t") - first + 1);
    pieces.emplace_back(piece);
    begin = end + 1;
  }
  return pieces;
}

std::optional<std::pair<double, double>> number_range(std::string_view text) {
  const std::vector<std::string> ends = split_trimmed(text, ':');
  if (ends.size() != 2) return std::nullopt;
  double bounds[2];
  for (int i = 0; i < 2; ++i) {
    const char* first = ends[i].data();
    const char* last = first + ends[i].size();
    const auto [end, error] = std::from_chars(first, last, bounds[i]);
    if (ends[i].empty() || error != std::errc() || end != last || !std::isfinite(bounds[i])) {
      return std::nullopt;
    }
  }
  if (!(bounds[0] < bounds[1])) return std::nullopt;
  return std::pair{bounds[0], bounds[1]};
}

std::string join(const std::vector<std::string>& parts, std::string_view separator) {
  std::string text;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (i > 0) text += separator;
    text += parts[i];
  }
  return text;
}

}  // namespace blockflow
