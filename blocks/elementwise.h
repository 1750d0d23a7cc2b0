// Element-wise blocks' shared arithmetic on parameters and inputs: a scalar stands for every
// element (Simulink's scalar expansion).
#pragma once

#include <initializer_list>

#include <Eigen/Core>

namespace blockflow::blocks {

// Element i of a parameter or an input, a scalar expanding.
template <typename Values>
double at(const Values& v, int i) {
  return v.size() == 1 ? v[0] : v[i];
}

// A parameter as n elements, a scalar repeated.
inline Eigen::VectorXd expanded(const Eigen::VectorXd& v, int n) {
  return v.size() == 1 ? Eigen::VectorXd::Constant(n, v[0]) : v;
}

// The width of a block whose parameters expand scalars against the longest vector; other
// lengths must agree (BlockError). `names`, one per value: an empty one is named before any
// length is compared.
int common_length(std::initializer_list<const Eigen::VectorXd*> values,
                  std::initializer_list<const char*> names);

// The parameters of a block whose output is as wide as its input u: each 1 or u wide
// (BlockError naming the first that is not).
void check_against_input(int u, std::initializer_list<const Eigen::VectorXd*> values,
                         std::initializer_list<const char*> names);

}  // namespace blockflow::blocks
