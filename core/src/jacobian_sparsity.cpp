#include "jacobian_sparsity.h"

#include <algorithm>
#include <cstddef>
#include <iterator>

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

}  // namespace

OutputStates output_state_dependence(const CompiledModel& model) {
  OutputStates reads(model.blocks.size());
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
  // Computed outputs, in execution order (a driver before its readers) until nothing
  // changes: a second pass for a model without algebraic loops, more around a loop.
  for (bool changed = true; changed;) {
    changed = false;
    for (int b : model.execution_order) {
      const CompiledBlock& block = model.blocks[static_cast<std::size_t>(b)];
      if (constant_inside_steps(block)) continue;
      for (std::size_t o = 0; o < block.outputs.size(); ++o) {
        if (block.block->outputs()[o].state != kNotState) continue;
        States states = own_states(block);
        for (int p : inputs_of_output(*block.block, o)) {
          const PortRef driver = block.drivers[static_cast<std::size_t>(p)];
          if (driver.block < 0) continue;
          merge(
              states,
              reads[static_cast<std::size_t>(driver.block)][static_cast<std::size_t>(driver.port)]);
        }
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
  // Rows: each derivative reads its block's states and inputs.
  const int n = model.continuous_state_size;
  std::vector<States> rows(static_cast<std::size_t>(n));
  for (const CompiledBlock& block : model.blocks) {
    if (block.continuous_size == 0) continue;
    States columns = own_states(block);
    for (const PortRef& driver : block.drivers) {
      if (driver.block < 0) continue;
      merge(columns,
            reads[static_cast<std::size_t>(driver.block)][static_cast<std::size_t>(driver.port)]);
    }
    for (int i = 0; i < block.continuous_size; ++i) {
      rows[static_cast<std::size_t>(block.continuous_offset + i)] = columns;
    }
  }
  // By column.
  JacobianSparsity sparsity;
  sparsity.size = n;
  sparsity.column_starts.assign(static_cast<std::size_t>(n) + 1, 0);
  for (const States& row : rows) {
    for (int j : row) ++sparsity.column_starts[static_cast<std::size_t>(j) + 1];
  }
  for (int j = 0; j < n; ++j) {
    sparsity.column_starts[static_cast<std::size_t>(j) + 1] +=
        sparsity.column_starts[static_cast<std::size_t>(j)];
  }
  sparsity.rows.resize(static_cast<std::size_t>(sparsity.column_starts.back()));
  std::vector<int> next(sparsity.column_starts.begin(), sparsity.column_starts.end() - 1);
  for (int i = 0; i < n; ++i) {
    for (int j : rows[static_cast<std::size_t>(i)]) {
      sparsity.rows[static_cast<std::size_t>(next[static_cast<std::size_t>(j)]++)] = i;
    }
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
