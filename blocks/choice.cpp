#include "choice.h"

#include <cctype>

#include "blockflow/error.h"
#include "blockflow/text.h"

namespace blockflow::blocks {
namespace {

// Lower case, without blanks: how a written choice is compared.
std::string squeezed(const std::string& text) {
  std::string out;
  for (char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (!std::isspace(c)) out.push_back(static_cast<char>(std::tolower(c)));
  }
  return out;
}

}  // namespace

int choice(const std::string& parameter, const std::string& written,
           const std::vector<std::string>& names, const std::vector<ChoiceAlias>& aliases) {
  const std::string wanted = squeezed(written);
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (squeezed(names[i]) == wanted) return static_cast<int>(i);
  }
  for (const auto& [alias, index] : aliases) {
    if (squeezed(alias) == wanted) return index;
  }
  std::string listed;  // "'a', 'b' or 'c'"
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) listed += i + 1 == names.size() ? " or " : ", ";
    listed += "'" + names[i] + "'";
  }
  for (std::size_t i = 0; i < aliases.size(); ++i) {
    listed +=
        (i == 0 ? " (or '" : ", '") + aliases[i].first + "'" + (i + 1 == aliases.size() ? ")" : "");
  }
  const std::size_t first = written.find_first_not_of(" \t\r\n");
  const std::string shown =
      first == std::string::npos
          ? ""
          : written.substr(first, written.find_last_not_of(" \t\r\n") - first + 1);
  throw BlockError(
      parameter + " must be " + listed + ", not '" + shown + "'" + did_you_mean(wanted, names),
      parameter);
}

}  // namespace blockflow::blocks
