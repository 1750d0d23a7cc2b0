#include "jacobian_sparsity.h"

#include <algorithm>
#include <cstddef>
#include <iterator>
#include <stdexcept>

#include "dependence.h"

namespace blockflow::detail {
namespace {

using States = std::vector<int>;  // sorted, each once

void merge(States& into, const States& more) {
  if (more.empty()) return;
  States merged;
  merged.reserve(into.size() + more.size());
  std::set_union(into.begin(), into.end(), more.begin(), more.end(), std::back_inserter(merged));
  into.swap(merged);
}

States own_states(const CompiledBlock& b) {
  States states(static_cast<std::size_t>(b.continuous_size));
  for (int i = 0; i < b.continuous_size; ++i)
    states[static_cast<std::size_t>(i)] = b.continuous_offset + i;
  return states;
}

bool constant_inside_steps(const CompiledBlock& b) {
  return b.rate != kContinuousRate;
}

// What input `input` of the block reads: its driver's reads (none for an input not driven).
const States& driven(const OutputStates& reads, const CompiledBlock& block, int input) {
  static const States none;
  const PortRef driver = block.drivers[static_cast<std::size_t>(input)];
  return driver.block < 0
             ? none
             : reads[static_cast<std::size_t>(driver.block)][static_cast<std::size_t>(driver.port)];
}

// What computed output o of the block reads: its states and its feedthrough inputs' reads.
States computed_reads(const OutputStates& reads, const CompiledBlock& block, std::size_t o) {
  States states = own_states(block);
  for (int p : inputs_of_output(*block.block, o)) merge(states, driven(reads, block, p));
  return states;
}

// The cut outputs of the loops whose unknowns are algebraic variables, each with its first
// variable, as the loop solver orders them (its blocks in order, each one's cuts in the
// loop's order).
std::vector<std::pair<PortRef, int>> algebraic_outputs(const CompiledModel& model) {
  std::vector<std::pair<PortRef, int>> outputs;
  for (const AlgebraicLoop& loop : model.algebraic_loops) {
    if (loop.algebraic_offset < 0) continue;
    int variable = model.continuous_state_size + loop.algebraic_offset;
    for (int b : loop.blocks) {
      for (const PortRef& cut : loop.cuts) {
        if (cut.block != b) continue;
        outputs.emplace_back(cut, variable);
        variable += model.blocks[static_cast<std::size_t>(b)]
                        .outputs[static_cast<std::size_t>(cut.port)]
                        .width;
      }
    }
  }
  return outputs;
}

// Rows (each sorted) by column, `size` columns.
JacobianSparsity by_column(const std::vector<States>& rows, int size) {
  JacobianSparsity sparsity;
  sparsity.size = size;
  sparsity.column_starts.assign(static_cast<std::size_t>(size) + 1, 0);
  for (const States& row : rows) {
    for (int j : row) ++sparsity.column_starts[static_cast<std::size_t>(j) + 1];
  }
  for (int j = 0; j < size; ++j) {
    sparsity.column_starts[static_cast<std::size_t>(j) + 1] +=
        sparsity.column_starts[static_cast<std::size_t>(j)];
  }
  sparsity.rows.resize(static_cast<std::size_t>(sparsity.column_starts.back()));
  std::vector<int> next(sparsity.column_starts.begin(), sparsity.column_starts.end() - 1);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (int j : rows[i]) {
      sparsity.rows[static_cast<std::size_t>(next[static_cast<std::size_t>(j)]++)] =
          static_cast<int>(i);
    }
  }
  return sparsity;
}

// Each derivative's row: its block's states and what its inputs read.
std::vector<States> derivative_rows(const CompiledModel& model, const OutputStates& reads) {
  std::vector<States> rows(static_cast<std::size_t>(model.continuous_state_size));
  for (const CompiledBlock& block : model.blocks) {
    if (block.continuous_size == 0) continue;
    States columns = own_states(block);
    for (std::size_t p = 0; p < block.drivers.size(); ++p) {
      merge(columns, driven(reads, block, static_cast<int>(p)));
    }
    for (int i = 0; i < block.continuous_size; ++i) {
      rows[static_cast<std::size_t>(block.continuous_offset + i)] = columns;
    }
  }
  return rows;
}

}  // namespace

OutputStates output_state_dependence(const CompiledModel& model, bool algebraic_variables) {
  OutputStates reads(model.blocks.size());
  std::vector<std::vector<char>> variable(model.blocks.size());  // outputs that are variables
  for (std::size_t b = 0; b < model.blocks.size(); ++b) {
    const CompiledBlock& block = model.blocks[b];
    reads[b].resize(block.outputs.size());
    if (constant_inside_steps(block)) continue;
    for (std::size_t o = 0; o < block.outputs.size(); ++o) {
      const PortDeclaration& port = block.block->outputs()[o];
      if (port.state == kNotState) continue;
      for (int i = 0; i < block.outputs[o].width; ++i) {
        reads[b][o].push_back(block.continuous_offset + port.state + i);
      }
    }
  }
  if (algebraic_variables) {
    for (const auto& [output, first] : algebraic_outputs(model)) {
      const std::size_t b = static_cast<std::size_t>(output.block);
      const std::size_t o = static_cast<std::size_t>(output.port);
      variable[b].resize(model.blocks[b].outputs.size(), 0);
      variable[b][o] = 1;
      reads[b][o].clear();
      for (int i = 0; i < model.blocks[b].outputs[o].width; ++i) reads[b][o].push_back(first + i);
    }
  }
  // Computed outputs, in execution order (a driver before its readers) until nothing
  // changes: a second pass for a model without algebraic loops, more around a loop.
  for (bool changed = true; changed;) {
    changed = false;
    for (int b : model.execution_order) {
      const CompiledBlock& block = model.blocks[static_cast<std::size_t>(b)];
      if (constant_inside_steps(block)) continue;
      for (std::size_t o = 0; o < block.outputs.size(); ++o) {
        if (block.block->outputs()[o].state != kNotState) continue;
        if (o < variable[static_cast<std::size_t>(b)].size() &&
            variable[static_cast<std::size_t>(b)][o]) {
          continue;
        }
        States states = computed_reads(reads, block, o);
        States& known = reads[static_cast<std::size_t>(b)][o];
        if (states.size() != known.size()) {  // states only grow
          known.swap(states);
          changed = true;
        }
      }
    }
  }
  return reads;
}

JacobianSparsity derivative_sparsity(const CompiledModel& model, const OutputStates& reads) {
  return by_column(derivative_rows(model, reads), model.continuous_state_size);
}

JacobianSparsity residual_sparsity(const CompiledModel& model) {
  const OutputStates reads = output_state_dependence(model, true);
  std::vector<States> rows = derivative_rows(model, reads);
  for (std::size_t i = 0; i < rows.size(); ++i) merge(rows[i], {static_cast<int>(i)});  // x'
  for (const auto& [output, first] : algebraic_outputs(model)) {
    const CompiledBlock& block = model.blocks[static_cast<std::size_t>(output.block)];
    const std::size_t o = static_cast<std::size_t>(output.port);
    if (static_cast<int>(rows.size()) != first) {
      throw std::logic_error("the algebraic variables are not in their loops' order");
    }
    States g;
    const int residual = block.block->outputs()[o].algebraic_residual;
    if (residual != kNotAlgebraic) {  // the input the constraint drives to zero
      g = driven(reads, block, residual);
    } else {  // the output computed around the loop, less its guess
      g = computed_reads(reads, block, o);
      States guess;
      for (int i = 0; i < block.outputs[o].width; ++i) guess.push_back(first + i);
      merge(g, guess);
    }
    for (int i = 0; i < block.outputs[o].width; ++i) rows.push_back(g);
  }
  return by_column(rows, static_cast<int>(rows.size()));
}

JacobianSparsity dense_sparsity(int size) {
  JacobianSparsity sparsity;
  sparsity.size = size;
  for (int j = 0; j <= size; ++j) sparsity.column_starts.push_back(j * size);
  for (int j = 0; j < size; ++j) {
    for (int i = 0; i < size; ++i) sparsity.rows.push_back(i);
  }
  return sparsity;
}

std::vector<std::vector<int>> independent_columns(const JacobianSparsity& sparsity) {
  const int n = sparsity.size;
  // Each row's columns, to find a column's neighbours (columns sharing a row with it).
  std::vector<std::vector<int>> row_columns(static_cast<std::size_t>(n));
  for (int j = 0; j < n; ++j) {
    for (int k = sparsity.column_starts[static_cast<std::size_t>(j)];
         k < sparsity.column_starts[static_cast<std::size_t>(j) + 1]; ++k) {
      row_columns[static_cast<std::size_t>(sparsity.rows[static_cast<std::size_t>(k)])].push_back(
          j);
    }
  }
  std::vector<int> group_of(static_cast<std::size_t>(n), -1);
  std::vector<int> taken_by;  // per group: the last column it was found taken for
  std::vector<std::vector<int>> groups;
  for (int j = 0; j < n; ++j) {
    for (int k = sparsity.column_starts[static_cast<std::size_t>(j)];
         k < sparsity.column_starts[static_cast<std::size_t>(j) + 1]; ++k) {
      for (int other :
           row_columns[static_cast<std::size_t>(sparsity.rows[static_cast<std::size_t>(k)])]) {
        const int g = group_of[static_cast<std::size_t>(other)];
        if (g >= 0) taken_by[static_cast<std::size_t>(g)] = j;
      }
    }
    int g = 0;
    while (g < static_cast<int>(groups.size()) && taken_by[static_cast<std::size_t>(g)] == j) ++g;
    if (g == static_cast<int>(groups.size())) {
      groups.emplace_back();
      taken_by.push_back(-1);
    }
    groups[static_cast<std::size_t>(g)].push_back(j);
    group_of[static_cast<std::size_t>(j)] = g;
  }
  return groups;
}

}  // namespace blockflow::detail
