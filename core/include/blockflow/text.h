// Small text helpers: for messages, for lists and ranges on command lines and in diagrams,
// and for writing numbers.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "blockflow/export.h"

BLOCKFLOW_API_BEGIN

namespace blockflow {

// The names in `candidates` closest to `name` (edit distance, case-insensitive), for "did
// you mean"; empty when none is close.
std::vector<std::string> close_matches(std::string_view name,
                                       const std::vector<std::string>& candidates);
// "; did you mean 'a' or 'b'?" or "" when nothing is close.
std::string did_you_mean(std::string_view name, const std::vector<std::string>& candidates);

// The shortest text that reads back as the same double ("0.1", "1e-05").
std::string number_text(double value);

// What std::to_chars(first, last, v) writes, for any double: the shortest text that reads
// back as v (Schubfach, in a fraction of libstdc++'s instructions); returns its end.
// `first` must have room for 48 characters (those past the end returned are scratch).
char* double_to_chars(char* first, double v);

// The pieces of `text` between `separator`s, spaces and tabs trimmed, empty pieces kept:
// "yd, y" -> {"yd", "y"}; "a,,b" -> {"a", "", "b"}.
std::vector<std::string> split_trimmed(std::string_view text, char separator);

// "LO:HI" with LO < HI, both finite numbers: an axis' range. Empty when `text` is not one.
std::optional<std::pair<double, double>> number_range(std::string_view text);

// "a, b, c" for separator ", ".
std::string join(const std::vector<std::string>& parts, std::string_view separator);

}  // namespace blockflow

BLOCKFLOW_API_END
