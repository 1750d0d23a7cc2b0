#include "blockflow/log_sink.h"

#include <algorithm>

namespace blockflow {

void SignalTable::columns(const std::vector<std::string>& names) {
  names_ = names;
  times_.clear();
  values_.clear();
}

void SignalTable::row(double time, std::span<const double> values) {
  times_.push_back(time);
  values_.insert(values_.end(), values.begin(), values.end());
}

int SignalTable::find(std::string_view name) const {
  const auto it = std::find(names_.begin(), names_.end(), name);
  return it == names_.end() ? -1 : static_cast<int>(it - names_.begin());
}

}  // namespace blockflow
