// df/dx of a model from its blocks' own partial derivatives (Block::jacobian), by the chain
// rule over the diagram. In execution order, each computed output's row of dy/dx is
// C + D·du/dx, from the rows of the signals it reads (a state output's row: its state's unit
// row); then each derivative's row of df/dx is A + B·du/dx. As exact as the blocks' partials.
//
// A column j is given only where every block on a path from state j to a derivative gives
// its partials. A block on such a path that does not (a saturation, a lookup table, or one
// of a loop's blocks, solved by Newton's method at each evaluation) leaves the columns of
// the states it reads to the solver's difference quotients; in every other column its rows
// are zero, which is what they are taken to be. A block no derivative reads is not asked.
#pragma once

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "block_failed.h"
#include "blockflow/block.h"
#include "blockflow/model.h"
#include "blockflow/solver.h"
#include "jacobian_sparsity.h"

namespace blockflow::detail {

class AnalyticJacobian {
 public:
  // Block b's partials at the current evaluation: Block::jacobian, called by the executor
  // (which names a block whose code throws).
  using BlockPartials = std::function<bool(int block, BlockJacobian& partials)>;

  // An entry a block gave outside its ports, its state, or what its output depends on.
  class BadEntry : public BlockFailed {
   public:
    BadEntry(int block, const std::string& message) : BlockFailed(message), block(block) {}
    int block;
  };

  AnalyticJacobian(const CompiledModel& model, const JacobianSparsity& sparsity,
                   const OutputStates& reads);

  // The columns it gives, sorted; none for a model with conditional subsystems (whose
  // blocks' outputs hold while they are disabled).
  const std::vector<int>& columns() const { return columns_; }

  // With every output computed at the current evaluation: columns() of df/dx into `values`,
  // in the sparsity's order (other entries untouched). False where a block could not give
  // its partials there (its Block::jacobian returned false). Throws BadEntry.
  bool evaluate(const BlockPartials& partials, double* values);

 private:
  struct Term {
    int column;
    double value;
  };
  // The rows so far of the signal at this offset in the signal buffer: of its elements'
  // derivatives by the states.
  struct Row {
    int begin = 0;
    int end = 0;
  };

  // Block b's partials into entries_: those of its derivatives, or of its outputs; sorted by
  // what they are of. False where the block gave none.
  bool gather(const BlockPartials& partials, int b, bool derivatives);
  // The entries from k on of one row (what entries_[k] is of) added to the accumulator;
  // returns where the next row's start.
  std::size_t accumulate_row(const CompiledBlock& block, std::size_t k);
  // Adds value·(row of the signal at `offset`) to the accumulator.
  void add_signal(int offset, double value);
  // The accumulator's terms appended to terms_ (and the accumulator cleared).
  Row take_accumulated();
  // Checks entry e of block b (BadEntry otherwise).
  void check(int b, const BlockJacobian::Entry& e) const;
  // Throws BadEntry saying what is wrong with entry e of block b.
  [[noreturn, gnu::cold]] void fault(int b, const BlockJacobian::Entry& e) const;
  // Where derivative `row` of column `column` is in the sparsity's values.
  int position(int row, int column) const;

  const CompiledModel& model_;
  const JacobianSparsity& sparsity_;
  std::vector<int> columns_;
  std::vector<char> given_;             // per state: columns_ holds it
  std::vector<int> output_blocks_;      // execution order: giving blocks whose outputs move
  std::vector<int> derivative_blocks_;  // giving blocks with continuous states
  std::vector<std::vector<std::vector<int>>> depends_on_;  // per block, per output: inputs
  BlockJacobian partials_;
  std::vector<BlockJacobian::Entry> entries_;  // gather()'s
  std::vector<Row> rows_;                      // per signal offset past the state's copy
  std::vector<Term> terms_;
  std::vector<double> accumulated_;  // per state
  std::vector<char> touched_;        // per state
  std::vector<int> touched_columns_;
};

}  // namespace blockflow::detail
