// Block parameters: what a block type declares, and the values a block is built from.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "blockflow/error.h"
#include "blockflow/export.h"

BLOCKFLOW_API_BEGIN

namespace blockflow {

class ExpressionScope;

// The largest file blockflow reads: a diagram, or a data file a block's parameter names
// (FromFile's CSV), so that a mistyped path to a huge file gets an error, not all memory.
// A diagram of 100 000 blocks is about 8 MiB.
inline constexpr std::uintmax_t kMaxDiagramBytes = std::uintmax_t{64} << 20;

enum class ParameterKind {
  kScalar,  // one expression: gain="1/tau"
  kVector,  // comma-separated expressions: initial="0, 0, 1"
  kMatrix,  // rows separated by ';': gain="1, 2; 3, 4"
  kText,    // taken as written: signs="+-"
};

struct ParameterSpec {
  std::string name;
  ParameterKind kind = ParameterKind::kScalar;
  std::optional<std::string> default_value;  // absent: the parameter is required
  std::string doc;                           // one line, with units
};

// The evaluated parameters handed to a block type's factory. Asking for a name the type did
// not declare, or with the wrong kind, is a programming error (std::logic_error).
class ParameterValues {
 public:
  struct Value {
    ParameterKind kind = ParameterKind::kScalar;
    Eigen::MatrixXd numbers;  // scalar: 1x1; vector: n x 1; matrix: rows x cols
    bool has_rows = false;    // a matrix written with ';'
    std::string text;         // the expression as written
  };

  void reserve(std::size_t count) { values_.reserve(count); }
  void set(const std::string& name, Value value);

  double scalar(std::string_view name) const;
  Eigen::VectorXd vector(std::string_view name) const;
  const Eigen::MatrixXd& matrix(std::string_view name) const;
  // True when a matrix parameter was written with rows ("1, 2; 3, 4").
  bool has_rows(std::string_view name) const;
  // The text of a kText parameter, or the expression of any other.
  const std::string& text(std::string_view name) const;

  // The numbers the diagram's parameters hold where the block stands (its subsystem's
  // scope), by name: for a block that compiles expressions of its own from a kText
  // parameter (Fcn, ODE). Only during the factory's call; empty when built outside a
  // diagram.
  std::vector<std::pair<std::string, double>> numbers_in_scope() const;
  void set_scope(const ExpressionScope* scope) { scope_ = scope; }

  // A block type that takes_settings: its <set> children (and --set), each value a list.
  struct Setting {
    std::string name;
    Eigen::VectorXd values;
    SourceLocation where;  // the <set>'s, or the command line
  };
  const std::vector<Setting>& settings() const { return settings_; }
  void add_setting(Setting setting) { settings_.push_back(std::move(setting)); }

  // Where the block was written: the diagram file (a subsystem's own file for a block in
  // one) and line, for a block that reads a file its parameters name relative to the
  // diagram's directory. Empty when built outside a diagram.
  const SourceLocation& where() const { return where_; }
  void set_where(SourceLocation where) { where_ = std::move(where); }

 private:
  const Value& find(std::string_view name) const;
  // A block has a handful of parameters: a vector searched in order costs one allocation,
  // where a map costs one per parameter (a generated diagram builds 10^5 of these).
  std::vector<std::pair<std::string, Value>> values_;
  const ExpressionScope* scope_ = nullptr;
  SourceLocation where_;
  std::vector<Setting> settings_;
};

}  // namespace blockflow

BLOCKFLOW_API_END
