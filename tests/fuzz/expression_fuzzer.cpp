// libFuzzer target: arbitrary bytes as a parameter expression, evaluated as a scalar, a
// vector, a matrix and a parameter's value in a scope with a few names, one a matrix. Only std::invalid_argument (the
// evaluator's verdict on a bad expression) is expected.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "blockflow/expression.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const blockflow::ExpressionScope* scope = [] {
    auto* s = new blockflow::ExpressionScope;  // lives for the process: the fuzzer never exits
    s->define("J", 0.01);
    s->define("Ts", 1e-3);
    s->define("kp", 2);
    s->define("A", s->value("[0 1; -4 -0.4]"));
    return s;
  }();
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    scope->scalar(text);
  } catch (const std::invalid_argument&) {
  }
  try {
    scope->vector(text);
  } catch (const std::invalid_argument&) {
  }
  try {
    scope->matrix(text);
  } catch (const std::invalid_argument&) {
  }
  try {
    scope->value(text);
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
