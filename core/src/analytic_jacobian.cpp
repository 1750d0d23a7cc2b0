#include "analytic_jacobian.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>

#include "dependence.h"

namespace blockflow::detail {
namespace {

using Entry = BlockJacobian::Entry;
constexpr int kState = BlockJacobian::kState;

std::size_t at(int i) {
  return static_cast<std::size_t>(i);
}

}  // namespace

AnalyticJacobian::AnalyticJacobian(const CompiledModel& model, const JacobianSparsity& sparsity,
                                   const OutputStates& reads)
    : model_(model),
      sparsity_(sparsity),
      given_(at(sparsity.size), 0),
      depends_on_(model.blocks.size()),
      rows_(at(std::max(0, model.signal_size - model.continuous_state_size))),
      accumulated_(at(sparsity.size), 0.0),
      touched_(at(sparsity.size), 0) {
  if (!model.conditional_subsystems.empty()) return;
  const int n = sparsity.size;
  std::vector<char> differenced(at(n), 0);  // columns left to difference quotients
  auto difference = [&](const std::vector<int>& states) {
    for (int j : states) differenced[at(j)] = 1;
  };
  // The blocks a derivative reads through direct feedthrough (a superset, block by block):
  // the others are not computed at a solver's stages, and change no derivative.
  std::vector<char> reaches(model.blocks.size(), 0);
  std::vector<int> pending;
  for (std::size_t b = 0; b < model.blocks.size(); ++b) {
    if (model.blocks[b].continuous_size > 0) {
      reaches[b] = 1;
      pending.push_back(static_cast<int>(b));
    }
  }
  while (!pending.empty()) {
    const CompiledBlock& block = model.blocks[at(pending.back())];
    pending.pop_back();
    const std::vector<char> read = inputs_read_by_outputs(*block.block);
    for (std::size_t p = 0; p < block.drivers.size(); ++p) {
      const int driver = block.drivers[p].block;
      if ((read[p] || block.continuous_size > 0) && driver >= 0 && !reaches[at(driver)]) {
        reaches[at(driver)] = 1;
        pending.push_back(driver);
      }
    }
  }
  std::vector<char> outputs_move(model.blocks.size(), 0);
  for (std::size_t b = 0; b < model.blocks.size(); ++b) {
    const CompiledBlock& block = model.blocks[b];
    depends_on_[b].resize(block.outputs.size());
    if (block.rate != kContinuousRate || !reaches[b]) continue;
    const bool gives = block.supplies_jacobian && model.loop_of_block[b] < 0;
    for (std::size_t o = 0; o < block.outputs.size(); ++o) {
      depends_on_[b][o] = inputs_of_output(*block.block, o);
      if (block.block->outputs()[o].state != kNotState || reads[b][o].empty()) continue;
      outputs_move[b] = 1;
      if (!gives) difference(reads[b][o]);
    }
    if (block.continuous_size == 0) continue;
    if (gives) {
      derivative_blocks_.push_back(static_cast<int>(b));
      continue;
    }
    for (int i = 0; i < block.continuous_size; ++i)
      differenced[at(block.continuous_offset + i)] = 1;
    for (const PortRef& driver : block.drivers) {
      if (driver.block >= 0) difference(reads[at(driver.block)][at(driver.port)]);
    }
  }
  for (int j = 0; j < n; ++j) {
    if (differenced[at(j)]) continue;
    columns_.push_back(j);
    given_[at(j)] = 1;
  }
  if (columns_.empty()) return;
  for (int b : model.execution_order) {
    const CompiledBlock& block = model.blocks[at(b)];
    if (outputs_move[at(b)] && block.supplies_jacobian && model.loop_of_block[at(b)] < 0) {
      output_blocks_.push_back(b);
    }
  }
}

bool AnalyticJacobian::evaluate(const BlockPartials& partials, double* values) {
  for (int j : columns_) {
    std::fill(values + sparsity_.column_starts[at(j)], values + sparsity_.column_starts[at(j) + 1],
              0.0);
  }
  std::fill(rows_.begin(), rows_.end(), Row{});
  terms_.clear();
  // The rows of the outputs, in execution order (a block called apart once per call: its
  // last call's rows are those of its inputs computed).
  for (int b : output_blocks_) {
    const CompiledBlock& block = model_.blocks[at(b)];
    if (!gather(partials, b, false)) return false;
    for (std::size_t o = 0; o < block.outputs.size(); ++o) {
      if (block.block->outputs()[o].state != kNotState) continue;
      for (int r = 0; r < block.outputs[o].width; ++r) {
        rows_[at(block.outputs[o].offset + r - model_.continuous_state_size)] = Row{};
      }
    }
    for (std::size_t k = 0; k < entries_.size();) {
      const Entry& first = entries_[k];
      k = accumulate_row(block, k);
      const int offset = block.outputs[at(first.of_port)].offset + first.of_element;
      rows_[at(offset - model_.continuous_state_size)] = take_accumulated();
    }
  }
  // The derivatives' rows, into the values.
  for (int b : derivative_blocks_) {
    const CompiledBlock& block = model_.blocks[at(b)];
    if (!gather(partials, b, true)) return false;
    for (std::size_t k = 0; k < entries_.size();) {
      const int row = block.continuous_offset + entries_[k].of_element;
      k = accumulate_row(block, k);
      const Row terms = take_accumulated();
      for (int t = terms.begin; t < terms.end; ++t) {
        const Term& term = terms_[at(t)];
        if (given_[at(term.column)]) values[position(row, term.column)] += term.value;
      }
    }
  }
  return true;
}

bool AnalyticJacobian::gather(const BlockPartials& partials, int b, bool derivatives) {
  partials_.clear();
  if (!partials(b, partials_)) return false;
  entries_.clear();
  for (const Entry& e : partials_.entries()) {
    check(b, e);
    if ((e.of_port == kState) == derivatives) entries_.push_back(e);
  }
  const auto before = [](const Entry& a, const Entry& c) {
    return a.of_port != c.of_port ? a.of_port < c.of_port : a.of_element < c.of_element;
  };
  // Blocks mostly give their entries row by row: sorted already, no buffer to allocate.
  if (!std::is_sorted(entries_.begin(), entries_.end(), before)) {
    std::stable_sort(entries_.begin(), entries_.end(), before);
  }
  return true;
}

std::size_t AnalyticJacobian::accumulate_row(const CompiledBlock& block, std::size_t k) {
  const Entry& first = entries_[k];
  for (; k < entries_.size() && entries_[k].of_port == first.of_port &&
         entries_[k].of_element == first.of_element;
       ++k) {
    const Entry& e = entries_[k];
    add_signal(e.by_port == kState ? block.continuous_offset + e.by_element  // the state's copy
                                   : block.inputs[at(e.by_port)].offset + e.by_element,
               e.value);
  }
  return k;
}

void AnalyticJacobian::add_signal(int offset, double value) {
  auto add = [&](int column, double v) {
    if (!touched_[at(column)]) {
      touched_[at(column)] = 1;
      touched_columns_.push_back(column);
    }
    accumulated_[at(column)] += v;
  };
  if (offset < model_.continuous_state_size) {  // a state output: the state itself
    add(offset, value);
    return;
  }
  const Row row = rows_[at(offset - model_.continuous_state_size)];
  for (int t = row.begin; t < row.end; ++t) {
    add(terms_[at(t)].column, value * terms_[at(t)].value);
  }
}

AnalyticJacobian::Row AnalyticJacobian::take_accumulated() {
  Row row{static_cast<int>(terms_.size()), 0};
  for (int column : touched_columns_) {
    if (accumulated_[at(column)] != 0) terms_.push_back({column, accumulated_[at(column)]});
    accumulated_[at(column)] = 0;
    touched_[at(column)] = 0;
  }
  touched_columns_.clear();
  row.end = static_cast<int>(terms_.size());
  return row;
}

void AnalyticJacobian::check(int b, const Entry& e) const {
  const CompiledBlock& block = model_.blocks[at(b)];
  auto in_range = [](int i, std::size_t size) { return i >= 0 && at(i) < size; };
  const std::size_t states = at(block.continuous_size);
  const auto& outputs = block.block->outputs();
  // Checked without a string built (this runs for every entry of every Jacobian); the
  // message only where an entry is wrong.
  const bool of_state = e.of_port == kState, by_state = e.by_port == kState;
  const bool of_ok = of_state ? in_range(e.of_element, states)
                              : in_range(e.of_port, outputs.size()) &&
                                    in_range(e.of_element, block.outputs[at(e.of_port)].width) &&
                                    outputs[at(e.of_port)].state == kNotState;
  const bool by_ok = by_state ? in_range(e.by_element, states)
                              : in_range(e.by_port, block.inputs.size()) &&
                                    in_range(e.by_element, block.inputs[at(e.by_port)].width);
  bool depends = true;
  if (of_ok && by_ok && !of_state && !by_state) {
    const std::vector<int>& on = depends_on_[at(b)][at(e.of_port)];
    depends = std::binary_search(on.begin(), on.end(), e.by_port);
  }
  if (of_ok && by_ok && depends && std::isfinite(e.value)) return;
  fault(b, e);
}

void AnalyticJacobian::fault(int b, const Entry& e) const {
  const CompiledBlock& block = model_.blocks[at(b)];
  auto fail = [&](const std::string& what) { throw BadEntry(b, "its jacobian() gave " + what); };
  auto in_range = [](int i, std::size_t size) { return i >= 0 && at(i) < size; };
  auto count = [](std::size_t n, const std::string& what) {
    return std::to_string(n) + " " + what + (n == 1 ? "" : "s");
  };
  // What the entry is of (`side` "of") or by ("by"), as the message names it; the fault
  // where the block has no such state, port or element.
  auto state = [&](const char* side, int element) {
    const std::size_t states = at(block.continuous_size);
    if (!in_range(element, states)) {
      fail(std::string("an entry ") + side + " state " + std::to_string(element) +
           ", but the block has " + count(states, "state"));
    }
    return "state " + std::to_string(element);
  };
  auto port = [&](const char* side, const std::string& kind, int index, int element,
                  const std::vector<PortDeclaration>& declared,
                  std::span<const SignalSlice> slices) {
    if (!in_range(index, declared.size())) {
      fail(std::string("an entry ") + side + " " + kind + " " + std::to_string(index) +
           ", but the block has " + count(declared.size(), kind));
    }
    const std::size_t width = at(slices[at(index)].width);
    const std::string& name = declared[at(index)].name;
    if (!in_range(element, width)) {
      fail(std::string("an entry ") + side + " element " + std::to_string(element) + " of " + kind +
           " '" + name + "', which has " + count(width, "element"));
    }
    return kind + " '" + name + "'";
  };
  const auto& outputs = block.block->outputs();
  const std::string of =
      e.of_port == kState ? "the derivative of " + state("of", e.of_element)
                          : port("of", "output", e.of_port, e.of_element, outputs, block.outputs);
  if (e.of_port != kState && outputs[at(e.of_port)].state != kNotState) {
    fail("an entry of state " + of + ", which is its state");
  }
  const std::string by = e.by_port == kState ? state("by", e.by_element)
                                             : port("by", "input", e.by_port, e.by_element,
                                                    block.block->inputs(), block.inputs);
  if (e.of_port != kState && e.by_port != kState) {
    const std::vector<int>& on = depends_on_[at(b)][at(e.of_port)];
    if (!std::binary_search(on.begin(), on.end(), e.by_port)) {
      fail("an entry of " + of + " by " + by + ", which it does not depend on");
    }
  }
  throw BadEntry(b, "its jacobian() gave a partial derivative of " + of + " by " + by +
                        " that is not finite (" +
                        (std::isnan(e.value) ? std::string("NaN")
                         : e.value > 0       ? "+Inf"
                                             : "-Inf") +
                        ")");
}

int AnalyticJacobian::position(int row, int column) const {
  const auto begin = sparsity_.rows.begin() + sparsity_.column_starts[at(column)];
  const auto end = sparsity_.rows.begin() + sparsity_.column_starts[at(column) + 1];
  const auto found = std::lower_bound(begin, end, row);
  if (found == end || *found != row) {
    throw std::logic_error("the Jacobian's sparsity misses a nonzero the blocks give");
  }
  return static_cast<int>(found - sparsity_.rows.begin());
}

}  // namespace blockflow::detail
