// A text parameter that names one of a few choices: a waveform, an operator, a method.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace blockflow::blocks {

// Another spelling of a choice (C's "!=" for MATLAB's "~="): the index it stands for.
using ChoiceAlias = std::pair<std::string, int>;

// The index in `names` of the choice `written` names, in any case and with blanks anywhere
// ("Backward", "u2 >= threshold"), or through one of `aliases`. Else a BlockError of one
// line: "method must be 'forward', 'backward' or 'trapezoidal', not 'backwards'; did you
// mean 'backward'?".
int choice(const std::string& parameter, const std::string& written,
           const std::vector<std::string>& names, const std::vector<ChoiceAlias>& aliases = {});

// The same, as the enumeration whose values are the names' indices.
template <typename Enum>
Enum choice_of(const std::string& parameter, const std::string& written,
               const std::vector<std::string>& names,
               const std::vector<ChoiceAlias>& aliases = {}) {
  return static_cast<Enum>(choice(parameter, written, names, aliases));
}

}  // namespace blockflow::blocks
