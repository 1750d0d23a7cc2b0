#include "elementwise.h"

#include <algorithm>
#include <string>

#include "blockflow/error.h"

namespace blockflow::blocks {

int common_length(std::initializer_list<const Eigen::VectorXd*> values,
                  std::initializer_list<const char*> names) {
  const char* const* name = names.begin();
  for (const Eigen::VectorXd* v : values) {
    if (v->size() == 0) {
      throw BlockError(std::string(*name) + " is empty; give one value, or one per element");
    }
    ++name;
  }
  int n = 1;
  for (const Eigen::VectorXd* v : values) n = std::max(n, static_cast<int>(v->size()));
  for (const Eigen::VectorXd* v : values) {
    if (v->size() != 1 && v->size() != n) {
      std::string all;  // "amplitude, frequency, phase and bias"
      for (const char* const* each = names.begin(); each != names.end(); ++each) {
        if (each != names.begin()) all += each + 1 == names.end() ? " and " : ", ";
        all += *each;
      }
      throw BlockError(all + ": parameters have lengths " + std::to_string(v->size()) + " and " +
                       std::to_string(n) + "; use one length, or scalars");
    }
  }
  return n;
}

void check_against_input(int u, std::initializer_list<const Eigen::VectorXd*> values,
                         std::initializer_list<const char*> names) {
  const char* const* name = names.begin();
  for (const Eigen::VectorXd* v : values) {
    if (v->size() != 1 && v->size() != u) {
      throw BlockError("input 'u' has width " + std::to_string(u) + ", but " + *name + " has " +
                       std::to_string(v->size()) + " elements");
    }
    ++name;
  }
}

}  // namespace blockflow::blocks
