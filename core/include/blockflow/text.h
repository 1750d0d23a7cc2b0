// Small text helpers: for messages, for lists and ranges on command lines and in diagrams,
// and for writing numbers.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace blockflow {

// The names in `candidates` closest to `name` (edit distance, case-insensitive), for "did
// you mean"; empty when none is close.
std::vector<std::string> close_matches(std::string_view name,
                                       const std::vector<std::string>& candidates);
// "; did you mean 'a' or 'b'?" or "" when nothing is close.
std::string did_you_mean(std::string_view name, const std::vector<std::string>& candidates);

// The shortest text that reads back as the same double ("0.1", "1e-05").
std::string number_text(double value);

// What std::to_chars(first, last, v) writes, when v is a decimal of at most 6 places
// written without exponent (a time on a grid: 12.3456), for fewer instructions (the time
// column of a 4-signal log was 15 % of its formatter's); else nullptr, and what was written
// is garbage. `first` must have room for 24 characters.
char* short_decimal_chars(char* first, double v);

// The pieces of `text` between `separator`s, spaces and tabs trimmed, empty pieces kept:
// "yd, y" -> {"yd", "y"}; "a,,b" -> {"a", "", "b"}.
std::vector<std::string> split_trimmed(std::string_view text, char separator);

// "LO:HI" with LO < HI, both finite numbers: an axis' range. Empty when `text` is not one.
std::optional<std::pair<double, double>> number_range(std::string_view text);

// "a, b, c" for separator ", ".
std::string join(const std::vector<std::string>& parts, std::string_view separator);

}  // namespace blockflow
