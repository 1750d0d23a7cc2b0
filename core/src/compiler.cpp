// compile(): the checklist, in order.
//   0. read the simulation settings (they need only the diagram's parameters;
//      simulation_settings.cpp)
//   1. evaluate the diagram's parameters and build every block from its attributes
//   2. resolve every connection; every input driven exactly once
//   3. sort the output calls by direct feedthrough (Boost.Graph); find the algebraic loops
//      (refused on request, naming every loop in cycle order)
//   4. propagate widths; lay out the signal buffer; let each block check its widths and
//      size its states
//   5. propagate sample times (inherited: the fastest driver) and collect the rates
//   6. resolve the logs, metrics and figures; cut each algebraic loop; number the rates
// What is called when is planned from the model afterwards (core/src/plan).
// Each step reports every fault it finds (Diagnostics) and goes on; the compile fails,
// listing them all, before a step that would need what a faulty one did not build.
#include "blockflow/compiler.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <deque>
#include <limits>
#include <optional>
#include <set>
#include <span>
#include <stdexcept>
#include <tuple>
#include <unordered_map>
#include <unordered_set>

#include "algebraic_loops.h"
#include "blockflow/expression.h"
#include "blockflow/solver.h"
#include "dependence.h"
#include "diagnostics.h"
#include "flatten.h"
#include "lists.h"
#include "parameter_evaluation.h"
#include "prefault.h"
#include "simulation_settings.h"

namespace blockflow {
namespace {

// A's rate is faster than B's: continuous > discrete (shorter period first) > constant.
bool faster(const SampleTime& a, const SampleTime& b) {
  using Kind = SampleTime::Kind;
  auto rank = [](const SampleTime& s) {
    switch (s.kind()) {
      case Kind::kContinuous:
        return 3;
      case Kind::kDiscrete:
        return 2;
      case Kind::kConstant:
        return 1;
      case Kind::kInherited:
        return 0;
    }
    return 0;
  };
  if (rank(a) != rank(b)) return rank(a) > rank(b);
  if (a.is_discrete()) {
    return a.period() < b.period() || (a.period() == b.period() && a.offset() < b.offset());
  }
  return false;
}

using detail::Lists;

class Compiler {
 public:
  // `consumed`: the diagram, when its blocks and connections may be taken.
  Compiler(const DiagramDefinition& diagram, const BlockRegistry& registry,
           const CompileOptions& options, DiagramDefinition* consumed = nullptr)
      : diagram_(diagram), registry_(registry), options_(options), consumed_(consumed) {}

  CompiledModel run() {
    try {
      check();
    } catch (const DiagramError& e) {
      diagnostics_.add(e);  // a fault after which nothing can be checked
    }
    diagnostics_.throw_if_any();
    number_rates();
    settings_.check_run_length(model_);
    return std::move(model_);
  }

 private:
  // Steps 0 to 6 but the rates' numbering. A fault stops it at the next sound(), unless it is a
  // setting's: no check of the model reads the settings (see SimulationSettings::read).
  void check() {
    model_.name = diagram_.name;
    model_.file = diagram_.where.file;
    flat_ = consumed_
                ? detail::flatten(std::move(*consumed_), options_.parameter_overrides, diagnostics_)
                : detail::flatten(diagram_, options_.parameter_overrides, diagnostics_);
    scope_ = flat_.root_scope;
    std::size_t found = diagnostics_.size();
    settings_.read(*scope_, model_);
    settings_faults_ = diagnostics_.size() - found;
    found = diagnostics_.size();
    check_requirements();
    if (diagnostics_.size() > found) return;  // a missing plugin explains unknown block types
    build_blocks();
    resolve_connections();
    resolve_condition_signals();
    if (!sound()) return;
    sort_blocks();
    if (!sound()) return;
    propagate_widths();
    if (!sound()) return;
    check_algebraic_outputs();
    if (!sound()) return;
    configure_blocks();
    if (!sound()) return;
    propagate_sample_times();
    lay_out_signals();
    if (!sound()) return;
    check_conditional_subsystems();
    if (!sound()) return;
    resolve_logs();
    settings_.read_model_dependent(model_);
    resolve_metrics();
    check_figures();
    plan_algebraic_loops();
  }
  // No fault so far but in the settings.
  bool sound() const { return diagnostics_.size() == settings_faults_; }

  // From the model: the flat blocks are freed once it is built.
  std::string describe(int block) const {
    return "block '" + model_.blocks[block].name + "' (" + model_.blocks[block].type + ")";
  }
  std::string input_name(int block, int port) const {
    return "input '" + model_.blocks[block].block->inputs()[port].name + "' of " + describe(block);
  }
  std::string output_name(int block, int port) const {
    return "output '" + model_.blocks[block].block->outputs()[port].name + "' of " +
           describe(block);
  }
  // A fault after which nothing can be checked.
  [[noreturn]] void fail_at_block(int block, const std::string& message) const {
    throw DiagramError(model_.blocks[block].where, message);
  }
  void report_at_block(int block, std::string message) {
    diagnostics_.add(model_.blocks[block].where, std::move(message));
  }
  // Runs one of a block's compile-time calls: whether it returned. A BlockError is the
  // block's verdict and goes on; anything else is a fault in the block's code, reported
  // naming whose code.
  template <typename Call>
  bool guarded(int block, const char* what, Call&& call) {
    try {
      call();
      return true;
    } catch (const BlockError&) {
      throw;
    } catch (...) {
      report_at_block(block, describe(block) + ": " + what + " of " + model_.blocks[block].origin +
                                 " failed: " + describe_exception());
      return false;
    }
  }

  // Before the blocks: a missing plugin explains the unknown block types that follow from it.
  void check_requirements() {
    for (const PluginRequirement& r : flat_.requirements) {
      if (registry_.find_origin(r.plugin) == nullptr) {
        diagnostics_.add(r.where, "diagram needs plugin " + r.plugin +
                                      "; load it with --plugin or BLOCKFLOW_PLUGIN_PATH");
      }
    }
  }

  // A block that cannot be built is kept without its Block (`block` null), so that the
  // connections naming it find it and are left out.
  void build_blocks() {
    std::vector<std::string> type_names;
    for (const BlockType* t : registry_.types()) type_names.push_back(t->name);
    detail::reserve_present(model_.blocks, flat_.blocks.size());
    for (; !flat_.blocks.empty(); flat_.blocks.pop_front()) {
      detail::FlatBlock& flat = flat_.blocks.front();
      BlockDefinition& def = flat.definition;           // its name unique: flatten() checks
      CompiledBlock& b = model_.blocks.emplace_back();  // in place: 10^5 of them
      b.block = make_block(flat, type_names, b.origin);
      b.name = std::move(def.name);
      b.type = std::move(def.type);
      b.parameters = std::move(def.parameters);
      b.where = std::move(def.where);
      b.conditional_subsystem = flat.group;
    }
    first_input_.reserve(model_.blocks.size() + 1);
    first_output_.reserve(model_.blocks.size() + 1);
    for (const CompiledBlock& b : model_.blocks) {
      const bool built = b.block != nullptr;
      first_input_.push_back(first_input_.back() + (built ? b.block->inputs().size() : 0));
      first_output_.push_back(first_output_.back() + (built ? b.block->outputs().size() : 0));
    }
    model_.input_slices.resize(first_input_.back());
    model_.output_slices.resize(first_output_.back());
    model_.input_drivers.resize(first_input_.back());
    for (std::size_t b = 0; b < model_.blocks.size(); ++b) {
      CompiledBlock& cb = model_.blocks[b];
      const std::size_t inputs = first_input_[b + 1] - first_input_[b];
      cb.inputs = {model_.input_slices.data() + first_input_[b], inputs};
      cb.outputs = {model_.output_slices.data() + first_output_[b], output_count(b)};
      cb.drivers = {model_.input_drivers.data() + first_input_[b], inputs};
    }
  }

  // A flat block's Block, or null and its fault reported. `origin`: its type's.
  std::unique_ptr<Block> make_block(const detail::FlatBlock& flat,
                                    const std::vector<std::string>& type_names,
                                    std::string& origin) {
    const BlockDefinition& def = flat.definition;
    const BlockType* type = registry_.find(def.type);
    if (type == nullptr) {
      diagnostics_.add(def.where, "unknown block type '" + def.type + "' for block '" + def.name +
                                      "'" + did_you_mean(def.type, type_names));
      return nullptr;
    }
    ParameterValues values;
    if (!diagnostics_.collect(
            [&] { values = detail::evaluate_block_parameters(def, *type, *flat.scope); })) {
      return nullptr;
    }
    origin = type->origin.to_string();
    std::unique_ptr<Block> block;
    try {
      const BlockArena::Scope in_arena(model_.arena.get());
      block = type->factory(values);
    } catch (const BlockError& e) {
      diagnostics_.add(def.where_of(e.parameter()), detail::describe(def) + ": " + e.what());
      return nullptr;
    } catch (const DiagramError& e) {
      // A fault in a file the block reads (a data file's row): that place first, so that an
      // editor jumps there, and whose file it is.
      diagnostics_.add(e.where(), e.message() + " (read by " + detail::describe(def) + " at " +
                                      def.where.to_string() + ")");
      return nullptr;
    } catch (...) {
      diagnostics_.add(def.where, detail::describe(def) + ": the factory of " + origin +
                                      " failed: " + describe_exception());
      return nullptr;
    }
    if (block == nullptr) {
      diagnostics_.add(def.where,
                       detail::describe(def) + ": the factory of " + origin + " made no block");
    }
    return block;
  }

  // "block", "block.NAME" or "block.N" (1-based) -> a port of that block; none if there is
  // no such port (reported).
  std::optional<PortRef> resolve_port(const std::string& text, bool output,
                                      const SourceLocation& where) {
    int block = find_block(text);
    std::string block_name = text;
    std::string port_name;
    if (block < 0) {
      const std::size_t dot = text.rfind('.');
      if (dot != std::string::npos) {
        block_name = text.substr(0, dot);
        port_name = text.substr(dot + 1);
        block = find_block(block_name);
      }
    }
    if (block < 0) {
      diagnostics_.add(where, [&] {
        std::vector<std::string> names;
        for (const CompiledBlock& b : model_.blocks) names.push_back(b.name);
        return "unknown block '" + block_name + "' in '" + text + "'" +
               did_you_mean(block_name, names);
      });
      return std::nullopt;
    }
    return resolve_port({block, port_name}, output, where);
  }

  // The block named `name`, or -1. Looked for by logs and metrics (connections come
  // resolved from flatten()): a diagram logs a few signals, and a few scans of 10^5 names
  // cost less than hashing them all, so the index is built only once lookups are many.
  int find_block(std::string_view name) {
    constexpr int kScansBeforeIndex = 8;
    if (index_.empty() && scans_ < kScansBeforeIndex) {
      ++scans_;
      for (std::size_t b = 0; b < model_.blocks.size(); ++b) {
        if (model_.blocks[b].name == name) return static_cast<int>(b);
      }
      return -1;
    }
    if (index_.empty()) {
      index_.reserve(model_.blocks.size());
      for (std::size_t b = 0; b < model_.blocks.size(); ++b) {
        index_.emplace(model_.blocks[b].name, static_cast<int>(b));
      }
    }
    const auto found = index_.find(name);
    return found == index_.end() ? -1 : found->second;
  }

  // A port of a block, by its name or number ("" when the block has one); none if there is
  // no such port (reported).
  std::optional<PortRef> resolve_port(const detail::FlatPort& named, bool output,
                                      const SourceLocation& where) {
    const int block = named.block;
    const std::string& port_name = named.port;
    const Block& b = *model_.blocks[block].block;
    const std::vector<PortDeclaration>& ports = output ? b.outputs() : b.inputs();
    // Found without building any list: a Sum may have thousands of inputs.
    if (ports.size() == 1 && port_name.empty()) return PortRef{block, 0};
    int number = 0;
    auto [end, ec] = std::from_chars(port_name.data(), port_name.data() + port_name.size(), number);
    const bool numeric =
        !port_name.empty() && ec == std::errc() && end == port_name.data() + port_name.size();
    if (numeric && number >= 1 && number <= static_cast<int>(ports.size()) &&
        ports[number - 1].name == port_name) {
      return PortRef{block, number - 1};  // ports named by their numbers (Sum, Mux)
    }
    for (std::size_t i = 0; i < ports.size(); ++i) {
      if (!port_name.empty() && ports[i].name == port_name) {
        return PortRef{block, static_cast<int>(i)};
      }
    }
    if (numeric && number >= 1 && number <= static_cast<int>(ports.size())) {
      return PortRef{block, number - 1};
    }
    diagnostics_.add(where, [&] { return no_such_port(block, port_name, numeric, output); });
    return std::nullopt;
  }

  std::string no_such_port(int block, const std::string& port_name, bool numeric,
                           bool output) const {
    const char* kind = output ? "output" : "input";
    const Block& b = *model_.blocks[block].block;
    const std::vector<PortDeclaration>& ports = output ? b.outputs() : b.inputs();
    std::vector<std::string> names;
    for (const PortDeclaration& p : ports) names.push_back(p.name);
    const std::string list = join(names, ", ");
    if (ports.empty()) return describe(block) + " has no " + kind + "s";
    if (port_name.empty()) {
      return describe(block) + " has " + std::to_string(ports.size()) + " " + kind + "s (" + list +
             "); name one, e.g. '" + model_.blocks[block].name + "." + names[0] + "'";
    }
    if (numeric) {
      return describe(block) + " has no " + kind + " " + port_name + "; its " + kind + "s are 1.." +
             std::to_string(ports.size()) + " (" + list + ")";
    }
    return describe(block) + " has no " + kind + " '" + port_name + "'; its " + kind +
           "s: " + list + declared_only_if(block, port_name, output);
  }

  // "; output 'NAME' exists only with CONDITION" where the type's spec sheet documents a port
  // of that name as "(CONDITION) …": one that some parameter values declare.
  std::string declared_only_if(int block, const std::string& port_name, bool output) const {
    const BlockType* type = registry_.find(model_.blocks[block].type);
    if (type == nullptr) return "";
    for (const PortDoc& p : output ? type->outputs : type->inputs) {
      const std::size_t close = p.doc.find(')');
      if (p.name != port_name || p.doc.rfind("(", 0) != 0 || close == std::string::npos) continue;
      return std::string("; ") + (output ? "output" : "input") + " '" + port_name +
             "' exists only with " + p.doc.substr(1, close - 1);
    }
    return "";
  }

  // A connection to a block that could not be built is left out: that block's fault is
  // reported already. One whose source is at fault (or could not be built) still drives its
  // input. One naming an input that is not there leaves both its blocks' inputs unreported
  // if undriven: it was probably meant for one of them (or written backwards).
  void resolve_connections() {
    const std::size_t n = model_.blocks.size();
    // Per input, block after block: the line of the connection that drives it, or -1.
    std::vector<int> driven_at(first_input_[n], -1);
    std::vector<std::pair<int, int>> drives;  // (driver, reader) blocks, as connected
    std::vector<char> misnamed(n, 0);         // named by a connection to a missing input
    auto built = [&](int block) { return block >= 0 && model_.blocks[block].block != nullptr; };
    for (const detail::FlatConnection& c : flat_.connections) {
      if (!built(c.to.block)) continue;
      const std::optional<PortRef> to = resolve_port(c.to, false, c.where);
      const std::optional<PortRef> from =
          built(c.from.block) ? resolve_port(c.from, true, c.where) : std::nullopt;
      if (!to) {
        misnamed[c.to.block] = 1;
        if (c.from.block >= 0) misnamed[c.from.block] = 1;  // if it was written backwards
        continue;
      }
      int& line = driven_at[first_input_[to->block] + to->port];
      if (line >= 0) {
        diagnostics_.add(c.where, input_name(to->block, to->port) +
                                      " is driven twice (already connected at line " +
                                      std::to_string(line) + ")");
        continue;
      }
      line = c.where.line;
      if (!from) continue;
      model_.input_drivers[first_input_[to->block] + to->port] = *from;
      drives.emplace_back(from->block, to->block);
    }
    flat_.connections = std::vector<detail::FlatConnection>();  // freed: resolved
    consumers_ = Lists::grouped(n, drives);  // each driver's readers, in the order connected
    for (std::size_t b = 0; b < n; ++b) {
      if (misnamed[b]) continue;
      for (std::size_t p = 0; p < model_.blocks[b].drivers.size(); ++p) {
        if (driven_at[first_input_[b] + p] < 0) {
          report_at_block(
              static_cast<int>(b),
              input_name(static_cast<int>(b), static_cast<int>(p)) + " is not connected");
        }
      }
    }
  }

  void resolve_condition_signals() {
    for (const detail::FlatGroup& g : flat_.groups) {
      ConditionalSubsystem e;
      e.path = g.path;
      e.where = g.where;
      e.parent = g.parent;
      e.trigger = g.trigger;
      e.reset_states = g.reset_states;
      e.reset_outputs = g.reset_outputs;
      const bool built = g.signal.block >= 0 && model_.blocks[g.signal.block].block != nullptr;
      if (const std::optional<PortRef> signal =
              built ? resolve_port(g.signal, true, g.where) : std::nullopt) {
        e.signal = *signal;
      }
      for (const detail::FlatPort& port : g.outports) {
        const bool there = port.block >= 0 && model_.blocks[port.block].block != nullptr;
        if (const std::optional<PortRef> p =
                there ? resolve_port(port, true, g.where) : std::nullopt) {
          e.outports.push_back(*p);
        }
      }
      model_.conditional_subsystems.push_back(std::move(e));
    }
  }

  // Whether block b is inside conditional subsystem g (or one inside it).
  bool inside(int b, int g) const {
    for (int s = model_.blocks[b].conditional_subsystem; s >= 0;
         s = model_.conditional_subsystems[s].parent) {
      if (s == g) return true;
    }
    return false;
  }

  // Each conditional subsystem's signal (a scalar from outside it), its blocks, and its
  // outports' slices; then one crossing function each, after the blocks'.
  void check_conditional_subsystems() {
    const int count = static_cast<int>(model_.conditional_subsystems.size());
    for (int g = 0; g < count; ++g) {
      ConditionalSubsystem& e = model_.conditional_subsystems[g];
      const std::string title = e.title();
      const std::string its_signal = e.trigger ? ": its trigger signal " : ": its enable signal ";
      const int parent = e.parent;
      if (parent >= 0 && model_.conditional_subsystems[parent].trigger) {
        diagnostics_.add(e.where, model_.conditional_subsystems[parent].title() +
                                      " runs its blocks at its trigger only: " + title +
                                      " inside it cannot switch on its own");
        continue;
      }
      const PortRef s = e.signal;
      if (s.block < 0) continue;  // its fault is reported
      if (inside(s.block, g)) {
        diagnostics_.add(e.where, title + its_signal + output_name(s.block, s.port) +
                                      " is computed inside it; compute it outside");
        continue;
      }
      if (widths(s.block)[s.port] != 1) {
        diagnostics_.add(e.where, title + its_signal + output_name(s.block, s.port) +
                                      " has width " + std::to_string(widths(s.block)[s.port]) +
                                      "; it must be a scalar");
        continue;
      }
      e.signal_offset = model_.blocks[s.block].outputs[s.port].offset;
      for (int b = 0; b < static_cast<int>(model_.blocks.size()); ++b) {
        if (inside(b, g)) e.blocks.push_back(b);
      }
      for (const PortRef& d : e.outports) {
        if (!inside(d.block, g)) {
          diagnostics_.add(e.where, title + ": an outport passes " + output_name(d.block, d.port) +
                                        " from outside straight through, and nothing inside "
                                        "holds it while it " +
                                        (e.trigger ? "waits for its trigger" : "is disabled") +
                                        "; put a Gain of 1 between, inside the subsystem");
          continue;
        }
        const bool state = model_.blocks[d.block].block->outputs()[d.port].state != kNotState;
        if (state && !e.reset_outputs) continue;  // the state itself, held as it is frozen
        if (state) {
          diagnostics_.add(e.where, title + ": outputs_when_disabled=\"reset\" cannot set " +
                                        output_name(d.block, d.port) +
                                        " to 0: it is the block's state itself; put a Gain "
                                        "of 1 after it, inside the subsystem");
          continue;
        }
        e.outport_slices.push_back(model_.blocks[d.block].outputs[d.port]);
      }
    }
    model_.condition_crossing_offset = model_.zero_crossing_size;
    model_.zero_crossing_size += count;
  }

  // What each output depends on at the same instant (its declaration resolved against the
  // block's inputs), and what each block's call of output() reads: the inputs its computed
  // outputs depend on (a block without outputs runs for its effect: its direct inputs).
  void resolve_dependences() {
    const std::size_t n = model_.blocks.size();
    reads_.reserve(first_input_[n]);
    for (std::size_t b = 0; b < n; ++b) {
      const Block& block = *model_.blocks[b].block;
      for (std::size_t o = 0; o < block.outputs().size(); ++o) {
        for (int p : block.outputs()[o].depends_on.indices()) {
          if (p >= static_cast<int>(block.inputs().size())) {  // a negative one: at declaration
            report_at_block(static_cast<int>(b),
                            output_name(static_cast<int>(b), static_cast<int>(o)) +
                                " depends on input " + std::to_string(p) + ", but the block has " +
                                std::to_string(block.inputs().size()) + " inputs");
          }
        }
        const std::vector<int> on = detail::inputs_of_output(block, o);
        depends_.items.insert(depends_.items.end(), on.begin(), on.end());
        depends_.end_list();
      }
      const std::vector<char> reads = detail::inputs_read_by_outputs(block);
      reads_.insert(reads_.end(), reads.begin(), reads.end());
    }
  }
  // Output o of block b: the inputs it depends on.
  std::span<const int> depends(std::size_t b, std::size_t o) const {
    return depends_[first_output_[b] + o];
  }
  std::size_t output_count(std::size_t b) const { return first_output_[b + 1] - first_output_[b]; }
  std::span<int> widths(std::size_t b) {
    return {widths_.data() + first_output_[b], output_count(b)};
  }
  std::span<const int> widths(std::size_t b) const {
    return {widths_.data() + first_output_[b], output_count(b)};
  }

  // A block whose computed outputs depend on different inputs may be called once per
  // output, each where it is due (see Block::output), when that breaks a cycle through it.
  bool may_split(int b) const {
    const CompiledBlock& cb = model_.blocks[b];
    std::optional<std::span<const int>> first;
    for (std::size_t o = 0; o < output_count(b); ++o) {
      if (cb.block->outputs()[o].state != kNotState) continue;
      const std::span<const int> on = depends(b, o);
      if (first && !std::ranges::equal(on, *first)) return true;
      first = on;
    }
    return false;
  }

  // The graph of output calls: block b's whole call is vertex b; a block split by output
  // has one vertex per computed output (b for its first). Edges from a driver's call to
  // each call that reads the output at the same instant; a state output is read where the
  // state is, and needs no call.
  struct CallGraph {
    std::vector<int> block_of;       // per vertex
    std::vector<int> output_vertex;  // per output of a split block: its vertex (by first_output_)
    std::vector<std::pair<int, int>> edges;
    std::vector<detail::FeedthroughEdge> labels;  // per edge: the ports it joins
  };
  CallGraph call_graph(const std::vector<char>& split) const {
    const std::size_t n = model_.blocks.size();
    CallGraph g;
    g.block_of.resize(n);
    for (std::size_t b = 0; b < n; ++b) g.block_of[b] = static_cast<int>(b);
    if (std::find(split.begin(), split.end(), 1) != split.end()) {
      g.output_vertex.assign(first_output_[n], -1);
    }
    for (std::size_t b = 0; b < n; ++b) {
      if (!split[b]) continue;
      bool first = true;
      for (std::size_t o = 0; o < output_count(b); ++o) {
        int vertex = -1;
        if (model_.blocks[b].block->outputs()[o].state == kNotState) {
          vertex = first ? static_cast<int>(b) : static_cast<int>(g.block_of.size());
          if (!first) g.block_of.push_back(static_cast<int>(b));
          first = false;
        }
        g.output_vertex[first_output_[b] + o] = vertex;
      }
    }
    auto vertex_of_output = [&](PortRef d) {
      return split[d.block] ? g.output_vertex[first_output_[d.block] + d.port] : d.block;
    };
    auto add = [&](PortRef driver, int reader_vertex, int reader, int input) {
      if (model_.blocks[driver.block].block->outputs()[driver.port].state != kNotState) return;
      g.edges.emplace_back(vertex_of_output(driver), reader_vertex);
      g.labels.push_back({driver.block, driver.port, reader, input});
    };
    for (std::size_t b = 0; b < n; ++b) {
      const int reader = static_cast<int>(b);
      if (!split[b]) {
        for (std::size_t p = 0; p < model_.blocks[b].drivers.size(); ++p) {
          if (reads_[first_input_[b] + p])
            add(model_.blocks[b].drivers[p], reader, reader, static_cast<int>(p));
        }
        continue;
      }
      for (std::size_t o = 0; o < output_count(b); ++o) {
        const int vertex = g.output_vertex[first_output_[b] + o];
        if (vertex < 0) continue;
        for (int p : depends(b, o))
          add(model_.blocks[b].drivers[static_cast<std::size_t>(p)], vertex, reader, p);
      }
    }
    return g;
  }

  // Sorts the output calls by direct feedthrough. A cycle through a block whose outputs
  // depend on different inputs may be none when its outputs are called apart: such blocks
  // in cycles are split, and split back (whole, inside the loop) if a cycle remains through
  // them. What cycles remain are algebraic loops: refused, or solved (plan_algebraic_loops).
  void sort_blocks() {
    resolve_dependences();
    const std::size_t n = model_.blocks.size();
    std::vector<char> split(n, 0);
    CallGraph graph = call_graph(split);
    ExecutionOrder sorted = sort_by_feedthrough(static_cast<int>(n), graph.edges);
    bool tried_splitting = false;
    while (!sorted.loops.empty()) {
      bool changed = false;
      if (!tried_splitting) {
        tried_splitting = true;
        for (const std::vector<int>& loop : sorted.loops) {
          for (int v : loop) {
            if (may_split(v)) split[static_cast<std::size_t>(v)] = changed = true;
          }
        }
      } else {
        for (const std::vector<int>& loop : sorted.loops) {
          for (int v : loop) {
            const int b = graph.block_of[static_cast<std::size_t>(v)];
            if (split[static_cast<std::size_t>(b)]) {
              split[static_cast<std::size_t>(b)] = 0;
              changed = true;
            }
          }
        }
      }
      if (!changed) break;
      graph = call_graph(split);
      sorted = sort_by_feedthrough(static_cast<int>(graph.block_of.size()), graph.edges);
    }
    for (int v : sorted.order)
      model_.execution_order.push_back(graph.block_of[static_cast<std::size_t>(v)]);
    // Each loop from the block written first (its messages' place and the start of its
    // cycle), the loops in the order they were written.
    auto written_before = [&](int a, int b) {
      const SourceLocation &wa = model_.blocks[a].where, &wb = model_.blocks[b].where;
      return std::tie(wa.file, wa.line, a) < std::tie(wb.file, wb.line, b);
    };
    loops_.clear();
    for (const std::vector<int>& loop : sorted.loops) {
      std::vector<int> blocks;
      for (int v : loop) blocks.push_back(graph.block_of[static_cast<std::size_t>(v)]);
      std::sort(blocks.begin(), blocks.end());
      std::iter_swap(blocks.begin(),
                     std::min_element(blocks.begin(), blocks.end(), written_before));
      std::sort(blocks.begin() + 1, blocks.end());
      loops_.push_back(std::move(blocks));
    }
    std::sort(loops_.begin(), loops_.end(),
              [&](const std::vector<int>& a, const std::vector<int>& b) {
                return written_before(a.front(), b.front());
              });
    edges_ = std::move(graph.labels);
    depends_ = Lists();  // freed: read by the sort only
    reads_ = std::vector<char>();
    if (!settings_.refuse_loops()) return;
    for (const std::vector<int>& loop : loops_) {
      // A loop that algebraic outputs break is the model's own constraint, meant to be solved.
      const std::vector<detail::OutputRef> algebraic = algebraic_outputs(loop);
      if (!algebraic.empty() && detail::breaks_loop(loop, edges_, algebraic)) continue;
      int at = loop.front();
      const std::string cycle = cycle_text(loop, algebraic, &at);  // one no constraint breaks
      report_at_block(at,
                      "algebraic loop " + cycle +
                          ": each output depends directly on the input before it; break it with "
                          "a block whose output depends on its state only (a delay, an "
                          "integrator), or let it be solved (algebraic_loops=\"solve\")");
    }
  }

  // The algebraic outputs of the blocks `members`, sorted.
  std::vector<detail::OutputRef> algebraic_outputs(const std::vector<int>& members) const {
    std::vector<detail::OutputRef> found;
    for (int b : members) {
      const auto& outputs = model_.blocks[b].block->outputs();
      for (std::size_t o = 0; o < outputs.size(); ++o) {
        if (outputs[o].algebraic_residual != kNotAlgebraic)
          found.emplace_back(b, static_cast<int>(o));
      }
    }
    std::sort(found.begin(), found.end());
    return found;
  }

  // Whether output `z` of block b reaches its input `f` through direct feedthrough: from
  // each input it reaches, on through the outputs of that block that depend on it.
  // `leaving`: per block, the edges from its outputs.
  bool reaches_own_input(
      int b, int z, int f,
      const std::vector<std::vector<const detail::FeedthroughEdge*>>& leaving) const {
    std::set<std::pair<int, int>> seen{{b, z}};
    std::vector<std::pair<int, int>> outputs{{b, z}};
    while (!outputs.empty()) {
      const auto [block, port] = outputs.back();
      outputs.pop_back();
      for (const detail::FeedthroughEdge* e : leaving[static_cast<std::size_t>(block)]) {
        if (e->from_port != port) continue;
        if (e->to == b && e->to_port == f) return true;
        const Block& reader = *model_.blocks[e->to].block;
        for (std::size_t o = 0; o < reader.outputs().size(); ++o) {
          const std::vector<int> on = detail::inputs_of_output(reader, o);
          if (std::find(on.begin(), on.end(), e->to_port) == on.end()) continue;
          if (seen.insert({e->to, static_cast<int>(o)}).second)
            outputs.emplace_back(e->to, static_cast<int>(o));
        }
      }
    }
    return false;
  }

  // Each algebraic output is as wide as the input it drives to zero, and reaches that input
  // through direct feedthrough (else no value of it moves the input).
  void check_algebraic_outputs() {
    std::vector<std::vector<const detail::FeedthroughEdge*>> leaving;  // per block: its edges out
    std::vector<int> in;
    for (std::size_t b = 0; b < model_.blocks.size(); ++b) {
      const Block& block = *model_.blocks[b].block;
      for (std::size_t o = 0; o < block.outputs().size(); ++o) {
        const int residual = block.outputs()[o].algebraic_residual;
        if (residual == kNotAlgebraic) continue;
        if (leaving.empty()) {  // at the first algebraic output: a model has few
          leaving.resize(model_.blocks.size());
          for (const detail::FeedthroughEdge& e : edges_)
            leaving[static_cast<std::size_t>(e.from)].push_back(&e);
        }
        const int index = static_cast<int>(b);
        const std::string z = "'" + block.outputs()[o].name + "'";
        const std::string f = "'" + block.inputs()[static_cast<std::size_t>(residual)].name + "'";
        input_widths(index, in);
        const int z_width = widths(b)[o], f_width = in[static_cast<std::size_t>(residual)];
        if (z_width != f_width) {
          report_at_block(index, describe(index) + ": its output " + z + " is " +
                                     std::to_string(z_width) + " wide and its input " + f +
                                     ", which it drives to zero, " + std::to_string(f_width) +
                                     ": they must be as wide");
        } else if (!reaches_own_input(index, static_cast<int>(o), residual, leaving)) {
          report_at_block(index, describe(index) + ": its input " + f +
                                     " does not depend on its output " + z +
                                     " through direct feedthrough, so no value of " + z +
                                     " can drive it to zero (through a state it would be a DAE "
                                     "of index 2 or more, which blockflow does not solve)");
        }
      }
    }
  }

  // "a.y → b.u → b.y → a.u": a cycle of the loop, from its first block. With `guessed`
  // outputs, a cycle that none of them is on, from the first block on one (into `first`).
  std::string cycle_text(const std::vector<int>& loop,
                         const std::vector<detail::OutputRef>& guessed = {},
                         int* first = nullptr) const {
    std::vector<detail::FeedthroughEdge> kept;
    for (const detail::FeedthroughEdge& e : edges_) {
      const detail::OutputRef from{e.from, e.from_port};
      if (std::find(guessed.begin(), guessed.end(), from) == guessed.end()) kept.push_back(e);
    }
    std::vector<int> members = loop;
    for (std::size_t i = 0; i < loop.size(); ++i) {
      const std::vector<detail::FeedthroughEdge> cycle = detail::cycle_of(members, kept);
      std::rotate(members.begin(), members.begin() + 1, members.end());
      if (cycle.empty()) continue;
      if (first != nullptr) *first = cycle.front().from;
      std::string text;
      for (const detail::FeedthroughEdge& e : cycle) {
        if (!text.empty()) text += " → ";
        text += model_.blocks[e.from].name + "." +
                model_.blocks[e.from].block->outputs()[e.from_port].name + " → " +
                model_.blocks[e.to].name + "." +
                model_.blocks[e.to].block->inputs()[e.to_port].name;
      }
      return text;
    }
    return "";
  }

  void propagate_widths() {
    const std::size_t n = model_.blocks.size();
    widths_.reserve(first_output_[n]);
    for (std::size_t b = 0; b < n; ++b) {
      for (const PortDeclaration& p : model_.blocks[b].block->outputs()) {
        widths_.push_back(p.width);
      }
    }
    // A work list: a block is revisited when an output driving it changes. A loop that
    // nothing outside gives a width (x' = -x) is scalar, as in Simulink: the first unknown
    // output in execution order is seeded with width 1 and the list runs again.
    std::deque<int> work(model_.execution_order.begin(), model_.execution_order.end());
    std::vector<char> queued(n, 1);
    auto enqueue_consumers = [&](int b) {
      for (int c : consumers_[b]) {
        if (!queued[c]) {
          queued[c] = 1;
          work.push_back(c);
        }
      }
    };
    std::vector<int> in, out;
    long budget = 64 * static_cast<long>(n) + 64;
    for (;;) {
      while (!work.empty()) {
        const int b = work.front();
        work.pop_front();
        queued[b] = 0;
        if (--budget < 0) fail_at_block(b, "port widths do not settle around " + describe(b));
        input_widths(b, in);
        out.assign(widths(b).begin(), widths(b).end());
        // A fault here leaves the widths after it unknown: the first ends the propagation.
        try {
          if (!guarded(b, "infer_output_widths()",
                       [&] { model_.blocks[b].block->infer_output_widths(in, out); })) {
            return;
          }
        } catch (const BlockError& e) {
          fail_at_block(b, describe(b) + ": " + e.what());
        }
        for (std::size_t p = 0; p < out.size(); ++p) {
          if (out[p] == kInheritedWidth) out[p] = widths(b)[p];  // known widths stay known
          if (out[p] < kInheritedWidth || out[p] > kMaxWidth) {
            fail_at_block(b, output_name(b, static_cast<int>(p)) + " would be " +
                                 std::to_string(out[p]) + " wide (at most " +
                                 std::to_string(kMaxWidth) + ")");
          }
        }
        if (!std::ranges::equal(out, widths(b))) {
          std::ranges::copy(out, widths(b).begin());
          enqueue_consumers(b);
        }
      }
      const int seed = first_unknown_output();
      if (seed < 0) break;
      for (int& w : widths(seed)) {
        if (w == kInheritedWidth) w = 1;
      }
      enqueue_consumers(seed);
    }
    for (std::size_t b = 0; b < n; ++b) {
      for (std::size_t p = 0; p < output_count(b); ++p) {
        if (widths(b)[p] < 1) {
          report_at_block(
              static_cast<int>(b),
              "cannot infer the width of " + output_name(static_cast<int>(b), static_cast<int>(p)));
        }
      }
    }
  }

  int first_unknown_output() const {
    for (int b : model_.execution_order) {
      for (int w : widths(b)) {
        if (w == kInheritedWidth) return b;
      }
    }
    return -1;
  }

  // Each input's width: its driver's, or its declared width while the driver's is unknown.
  void input_widths(int b, std::vector<int>& in) const {
    const auto& declared = model_.blocks[b].block->inputs();
    in.assign(declared.size(), kInheritedWidth);
    for (std::size_t p = 0; p < declared.size(); ++p) {
      const PortRef d = model_.blocks[b].drivers[p];
      const int driver = widths(d.block)[d.port];
      in[p] = driver != kInheritedWidth ? driver : declared[p].width;
    }
  }

  // With every width known: each input's declared width checked against its driver's, and
  // each block configured (its state sizes). A block refused here is not configured: its
  // sizes stay 0, and the next block's are checked as if it had none.
  void configure_blocks() {
    std::vector<int> in;
    for (std::size_t b = 0; b < model_.blocks.size(); ++b) {
      CompiledBlock& cb = model_.blocks[b];
      const auto& declared = cb.block->inputs();
      bool widths_agree = true;
      for (std::size_t p = 0; p < declared.size(); ++p) {
        const PortRef d = model_.blocks[b].drivers[p];
        const int width = widths(d.block)[d.port];
        if (declared[p].width != kInheritedWidth && declared[p].width != width) {
          report_at_block(
              static_cast<int>(b),
              "width mismatch: " + input_name(static_cast<int>(b), static_cast<int>(p)) +
                  " takes width " + std::to_string(declared[p].width) + ", but " +
                  output_name(d.block, d.port) + " has width " + std::to_string(width));
          widths_agree = false;
        }
      }
      if (!widths_agree) continue;  // its configure() would only say so again
      input_widths(static_cast<int>(b), in);
      Configuration config(in, widths(b));
      try {
        if (!guarded(static_cast<int>(b), "configure()", [&] { cb.block->configure(config); })) {
          continue;
        }
      } catch (const BlockError& e) {
        // The block's own verdict, on a width or anything else it checks only now.
        report_at_block(static_cast<int>(b), describe(static_cast<int>(b)) + ": " + e.what());
        continue;
      }
      // Each kind of state and the zero crossings side by side, block after block.
      auto append = [&](int& total, int& size, const char* what) {
        if (size < 0 || total + std::int64_t{size} > kMaxSignalElements) {
          report_at_block(static_cast<int>(b), describe(static_cast<int>(b)) + " declares " +
                                                   std::to_string(size) + " " + what + " (0 to " +
                                                   std::to_string(kMaxSignalElements - total) +
                                                   " left in this model)");
          size = 0;
        }
        const int offset = total;
        total += size;
        return offset;
      };
      cb.continuous_size = config.continuous_state_size();
      cb.continuous_offset =
          append(model_.continuous_state_size, cb.continuous_size, "continuous states");
      cb.discrete_size = config.discrete_state_size();
      cb.discrete_offset = append(model_.discrete_state_size, cb.discrete_size, "discrete states");
      cb.mode_count = config.mode_count();
      cb.mode_offset = append(model_.mode_count, cb.mode_count, "modes");
      cb.scratch_size = config.scratch_size();
      cb.scratch_offset = append(model_.scratch_size, cb.scratch_size, "scratch elements");
      cb.updated_at_major_steps = config.updated_at_major_steps();
      cb.resets_state = config.resets_state();
      cb.supplies_jacobian = config.supplies_jacobian();
      if (config.holds_run_resource()) cb.resource = model_.resource_count++;
      cb.has_time_events = config.has_time_events();
      cb.zero_crossing_count = config.zero_crossing_count();
      cb.zero_crossing_offset =
          append(model_.zero_crossing_size, cb.zero_crossing_count, "zero crossings");
    }
  }

  // The copy of the continuous state first (state outputs are slices of it), then the
  // continuous blocks' other outputs, then the rest, each in execution order: a step walks
  // the buffer forwards, and what changes between hits (checked for finiteness at every
  // step) lies together.
  void lay_out_signals() {
    std::int64_t offset = model_.continuous_state_size;
    auto place = [&](int b) {
      CompiledBlock& cb = model_.blocks[b];
      const auto& declared = cb.block->outputs();
      cb.computes_outputs = false;
      for (std::size_t p = 0; p < output_count(b); ++p) {
        const int width = widths(b)[p];
        if (declared[p].state != kNotState) {
          if (declared[p].state + std::int64_t{width} > cb.continuous_size) {
            report_at_block(b, output_name(b, static_cast<int>(p)) +
                                   " is the block's continuous state [" +
                                   std::to_string(declared[p].state) + ", " +
                                   std::to_string(declared[p].state + std::int64_t{width}) +
                                   "), but the block has " + std::to_string(cb.continuous_size) +
                                   " continuous states");
            continue;
          }
          model_.output_slices[first_output_[b] + p] = {cb.continuous_offset + declared[p].state,
                                                        width};
          continue;
        }
        cb.computes_outputs = true;
        if (offset + width > kMaxSignalElements) {
          fail_at_block(b, "the signals reach " + std::to_string(offset + width) + " elements at " +
                               output_name(b, static_cast<int>(p)) + " (at most " +
                               std::to_string(kMaxSignalElements) + ")");
        }
        model_.output_slices[first_output_[b] + p] = {static_cast<int>(offset), width};
        offset += width;
      }
      // A block without outputs runs for its effect.
      if (output_count(b) == 0) cb.computes_outputs = true;
    };
    std::vector<char> placed(model_.blocks.size(), 0);  // a block called apart appears again
    for (bool continuous : {true, false}) {
      for (int b : model_.execution_order) {
        if (!placed[b] && model_.blocks[b].sample_time.is_continuous() == continuous) {
          placed[b] = 1;
          place(b);
        }
      }
    }
    model_.signal_size = static_cast<int>(offset);
    for (std::size_t b = 0; b < model_.blocks.size(); ++b) {
      CompiledBlock& cb = model_.blocks[b];
      for (std::size_t p = 0; p < cb.inputs.size(); ++p) {
        const PortRef d = model_.blocks[b].drivers[p];
        model_.input_slices[first_input_[b] + p] = model_.blocks[d.block].outputs[d.port];
      }
    }
  }

  void propagate_sample_times() {
    const std::size_t n = model_.blocks.size();
    std::vector<char> inherited(n, 0);
    for (std::size_t b = 0; b < n; ++b) {
      CompiledBlock& cb = model_.blocks[b];
      cb.sample_time = cb.block->sample_time();
      if (triggered(cb)) {
        check_triggered_member(cb);
        // It runs at any major step its trigger fires at: at the continuous rate, behind a
        // gate (the executor's); what it drives inherits that.
        cb.sample_time = SampleTime::continuous();
      } else if (cb.sample_time.kind() == SampleTime::Kind::kInherited) {
        inherited[b] = 1;
        if (cb.inputs.empty()) cb.sample_time = SampleTime::constant();
      }
    }
    // Passes in execution order until nothing changes; rates only get faster, so it ends.
    auto inherit = [&] {
      for (bool changed = true; changed;) {
        changed = false;
        for (int b : model_.execution_order) {
          if (!inherited[b]) continue;
          SampleTime fastest = model_.blocks[b].sample_time;
          for (const PortRef& d : model_.blocks[b].drivers) {
            const SampleTime& s = model_.blocks[d.block].sample_time;
            if (faster(s, fastest)) fastest = s;
          }
          if (!(fastest == model_.blocks[b].sample_time)) {
            model_.blocks[b].sample_time = fastest;
            changed = true;
          }
        }
      }
    };
    inherit();
    // A memory of past major steps changes at every one, even when what it reads does not
    // (a Memory of a constant gives its initial output first); what it drives follows it.
    bool promoted = false;
    for (std::size_t b = 0; b < n; ++b) {
      CompiledBlock& cb = model_.blocks[b];
      if (inherited[b] && cb.updated_at_major_steps && cb.discrete_size > 0 &&
          cb.sample_time.kind() == SampleTime::Kind::kConstant) {
        cb.sample_time = SampleTime::continuous();
        promoted = true;
      }
    }
    // Nothing in a conditional subsystem is constant: its outputs change as it switches, and a
    // constant block runs once, before the first enable is known.
    for (CompiledBlock& cb : model_.blocks) {
      if (cb.conditional_subsystem >= 0 && cb.sample_time.kind() == SampleTime::Kind::kConstant) {
        cb.sample_time = SampleTime::continuous();
        promoted = true;
      }
    }
    if (promoted) inherit();
    for (CompiledBlock& cb : model_.blocks) {
      // Still inherited: only inherited blocks drive it, in a loop. Run it at every step.
      if (cb.sample_time.kind() == SampleTime::Kind::kInherited) {
        cb.sample_time = SampleTime::continuous();
      }
      if (cb.continuous_size > 0 && !cb.sample_time.is_continuous()) {
        diagnostics_.add(cb.where, "block '" + cb.name + "' (" + cb.type +
                                       ") has continuous state but runs at a " +
                                       cb.sample_time.to_string() + " rate");
      }
      // update() runs at sample hits, at every major step if the block asked for it, or at
      // its subsystem's trigger: elsewhere the state would never change.
      const bool updated = cb.sample_time.is_discrete() || triggered(cb) ||
                           (cb.updated_at_major_steps && cb.sample_time.is_continuous());
      if (cb.discrete_size > 0 && !updated) {
        diagnostics_.add(cb.where, "block '" + cb.name + "' (" + cb.type +
                                       ") keeps a discrete state, updated at sample hits, but "
                                       "runs at a " +
                                       cb.sample_time.to_string() +
                                       " rate, where nothing would update it: give it, or "
                                       "what drives it, a sample time");
      }
      if (cb.sample_time.is_discrete()) add_rate(cb.sample_time);
    }
  }

  // Whether the block is in a triggered subsystem (nothing inside one is conditional
  // itself: check_conditional_subsystems()).
  bool triggered(const CompiledBlock& cb) const {
    const int g = cb.conditional_subsystem;
    return g >= 0 && model_.conditional_subsystems[g].trigger.has_value();
  }

  // A triggered subsystem's blocks run at its trigger, as Simulink's: none has a rate or a
  // continuous state of its own.
  void check_triggered_member(const CompiledBlock& cb) {
    const ConditionalSubsystem& g = model_.conditional_subsystems[cb.conditional_subsystem];
    const std::string block = "block '" + cb.name + "' (" + cb.type + ")";
    if (cb.continuous_size > 0) {
      diagnostics_.add(cb.where, block + " has continuous state, but " + g.title() +
                                     " runs its blocks only at its trigger's edges; "
                                     "integrate outside it and bring the integral in "
                                     "through an inport");
    } else if (cb.sample_time.is_discrete()) {
      diagnostics_.add(cb.where, block + " runs at its own " + cb.sample_time.to_string() +
                                     " rate, but " + g.title() +
                                     " runs its blocks at its trigger: give it "
                                     "sample_time=\"-1\" (inherited)");
    } else if (cb.sample_time.is_continuous()) {
      diagnostics_.add(cb.where, block + " runs continuously, but " + g.title() +
                                     " runs its blocks only at its trigger's edges; compute "
                                     "it outside and bring it in through an inport");
    }
  }

  int add_rate(const SampleTime& s) {
    for (std::size_t r = 0; r < model_.rates.size(); ++r) {
      if (same_time(model_.rates[r].period(), s.period()) &&
          same_time(model_.rates[r].offset(), s.offset())) {
        return static_cast<int>(r);
      }
    }
    model_.rates.push_back(s);
    return static_cast<int>(model_.rates.size()) - 1;
  }

  int rate_of(const SampleTime& s) {
    if (s.is_continuous()) return kContinuousRate;
    if (s.kind() == SampleTime::Kind::kConstant) return kConstantRate;
    return add_rate(s);
  }

  // Each log's first fault is reported and the log left out; the names of its columns are
  // kept (unlogged_), so that a plot of one is not reported as well.
  void resolve_logs() {
    std::unordered_set<std::string> columns{"time"};
    for (const detail::FlatLog& flat : flat_.logs) {
      bool logged = !flat.source_at_fault;
      if (logged) logged = diagnostics_.collect([&] { logged = resolve_log(flat, columns); });
      if (!logged) unlogged_.insert(flat.definition.name);
    }
  }

  // Whether the log's source is found; its other faults throw.
  bool resolve_log(const detail::FlatLog& flat, std::unordered_set<std::string>& columns) {
    const LogDefinition& log = flat.definition;
    const std::optional<PortRef> source = resolve_port(log.signal, true, log.where);
    if (!source) return false;
    const SignalSlice slice = model_.blocks[source->block].outputs[source->port];
    int rate = kContinuousRate;
    if (!log.every.empty()) {
      double every = 0;
      try {
        every = flat.scope->scalar(log.every);
      } catch (const std::invalid_argument& e) {
        throw DiagramError(log.where, "log '" + log.signal + "', every: " + e.what());
      }
      if (!(every > 0)) {
        throw DiagramError(
            log.where, "log '" + log.signal + "': every must be positive (got " + log.every + ")");
      }
      rate = add_rate(SampleTime::discrete(every));
    }
    const std::string name = log.name.empty() ? log.signal : log.name;
    for (int i = 0; i < slice.width; ++i) {
      const std::string column = slice.width == 1 ? name : name + "[" + std::to_string(i) + "]";
      if (!columns.insert(column).second) {
        throw DiagramError(log.where, "log column '" + column + "' is used twice");
      }
      model_.logs.push_back({column, slice.offset + i, rate, source->block});
    }
    return true;
  }

  // Each metric's first fault is reported.
  void resolve_metrics() {
    std::unordered_set<std::string> names;
    for (std::size_t i = 0; i < diagram_.metrics.size(); ++i) {
      diagnostics_.collect([&] { resolve_metric(diagram_.metrics[i], i, names); });
    }
  }

  void resolve_metric(const MetricDefinition& m, std::size_t i,
                      std::unordered_set<std::string>& names) {
    const std::string what = "metric '" + m.name + "'";
    if (!names.insert(m.name).second) throw DiagramError(m.where, what + " is defined twice");
    const std::optional<Reduction> reduction = parse_reduction(m.reduce);
    if (!reduction) {
      throw DiagramError(m.where, what + ": unknown reduce '" + m.reduce + "'" +
                                      did_you_mean(m.reduce, all_reduction_names()) +
                                      " (reductions: " + reduction_names() + ")");
    }
    const std::optional<std::string>& signal = flat_.metric_signals[i];
    if (!signal) return;
    const std::optional<PortRef> source = resolve_port(*signal, true, m.where);
    if (!source) return;
    const SignalSlice slice = model_.blocks[source->block].outputs[source->port];
    if (slice.width != 1) {
      throw DiagramError(m.where, what + ": signal '" + m.signal + "' is " +
                                      std::to_string(slice.width) +
                                      " wide; a metric reads a scalar signal");
    }
    auto bound = [&](const std::string& text, const char* name, double fallback) {
      if (text.empty()) return fallback;
      try {
        return scope_->scalar(text);
      } catch (const std::invalid_argument& e) {
        throw DiagramError(m.where, what + ", " + name + ": " + e.what());
      }
    };
    if (!m.target.empty() && !takes_target(*reduction)) {
      throw DiagramError(m.where, what + ": target applies to the step-response reductions (" +
                                      target_reduction_names() + "), not to " + m.reduce);
    }
    if (m.target.empty() && needs_target(*reduction)) {
      throw DiagramError(m.where, what + ": " + m.reduce +
                                      " needs target=, the value the signal should settle at");
    }
    if (!m.band.empty() && !takes_band(*reduction)) {
      throw DiagramError(m.where,
                         what + ": band applies to settling_time only, not to " + m.reduce);
    }
    CompiledMetric c;
    c.name = m.name;
    c.spec.reduction = *reduction;
    c.offset = slice.offset;
    c.block = source->block;
    c.spec.held = !model_.blocks[source->block].sample_time.is_continuous();
    // Unbounded by default: the window is the whole run, however long.
    c.spec.from = bound(m.from, "from", -std::numeric_limits<double>::infinity());
    c.spec.to = bound(m.to, "to", std::numeric_limits<double>::infinity());
    c.spec.band = bound(m.band, "band", c.spec.band);
    if (!m.target.empty()) c.spec.target = bound(m.target, "target", 0);
    c.where = m.where;
    // A window outside the run (say after --stop 2) leaves the metric without value; an
    // empty one is a mistake in the diagram.
    if (!(c.spec.from <= c.spec.to)) {
      throw DiagramError(m.where, what + ": the window [" + number_text(c.spec.from) + ", " +
                                      number_text(c.spec.to) + "] is empty (from > to)");
    }
    if (!(c.spec.band > 0 && c.spec.band < 1)) {
      throw DiagramError(m.where, what +
                                      ": band must be between 0 and 1 (a fraction of the "
                                      "step; got " +
                                      number_text(c.spec.band) + ")");
    }
    if (c.spec.target && !std::isfinite(*c.spec.target)) {
      throw DiagramError(m.where, what + ": target must be finite");
    }
    model_.metrics.push_back(std::move(c));
  }

  void check_figures() {
    std::unordered_set<std::string> columns;
    for (const LogColumn& column : model_.logs) columns.insert(column.name);
    // A column of a log at fault: "x", or "x[2]" of a wide one.
    auto unlogged = [&](const std::string& signal) {
      return unlogged_.count(signal) > 0 ||
             (signal.ends_with(']') && unlogged_.count(signal.substr(0, signal.rfind('['))) > 0);
    };
    for (const FigureDefinition& f : diagram_.figures) {
      for (const PlotDefinition& plot : f.plots) {
        for (const std::string& signal : plot.signals) {
          if (columns.count(signal) == 0 && !unlogged(signal)) {
            std::vector<std::string> names;
            for (const LogColumn& column : model_.logs) names.push_back(column.name);
            diagnostics_.add(plot.where, "figure '" + f.name + "': '" + signal +
                                             "' is not a logged column" +
                                             did_you_mean(signal, names) +
                                             "; plots draw the diagram's <log> columns");
          }
        }
      }
      model_.figures.push_back(f);
    }
  }

  // Rates were numbered as found; number them fastest first (the logs' too), and give each
  // block and metric its rate.
  void number_rates() {
    const std::vector<SampleTime> found = model_.rates;
    std::stable_sort(model_.rates.begin(), model_.rates.end(), faster);
    for (LogColumn& column : model_.logs) {
      if (column.rate >= 0) column.rate = add_rate(found[column.rate]);
    }
    model_.rate_runs_blocks.assign(model_.rates.size(), 0);
    for (CompiledBlock& cb : model_.blocks) {
      cb.rate = rate_of(cb.sample_time);
      if (cb.rate >= 0) model_.rate_runs_blocks[cb.rate] = 1;
      model_.has_continuous_part |= cb.rate == kContinuousRate;
    }
    for (CompiledMetric& metric : model_.metrics) metric.rate = model_.blocks[metric.block].rate;
  }

  // Each loop cut where the fewest signal elements are guessed, its blocks put in the order
  // one pass evaluates them (in execution_order too), and a warning for each.
  void plan_algebraic_loops() {
    model_.loop_of_block.assign(model_.blocks.size(), -1);
    std::vector<std::size_t> position(model_.blocks.size(), 0);  // in execution_order
    for (std::size_t i = model_.execution_order.size(); i-- > 0;) {
      position[static_cast<std::size_t>(model_.execution_order[i])] = i;
    }
    for (const std::vector<int>& members : loops_) {
      const int index = static_cast<int>(model_.algebraic_loops.size());
      AlgebraicLoop loop;
      loop.where = model_.blocks[members.front()].where;
      // Named in cycle order, then any blocks of the loop that cycle misses.
      std::vector<int> named;
      for (const detail::FeedthroughEdge& e : detail::cycle_of(members, edges_))
        named.push_back(e.from);
      for (int b : members) {
        if (std::find(named.begin(), named.end(), b) == named.end()) named.push_back(b);
      }
      std::vector<std::string> quoted;
      for (int b : named) quoted.push_back("'" + model_.blocks[b].name + "'");
      const auto other_rate = std::find_if(members.begin(), members.end(), [&](int b) {
        return model_.blocks[b].sample_time != model_.blocks[members.front()].sample_time;
      });
      if (other_rate != members.end()) {
        report_at_block(*other_rate, "algebraic loop " + cycle_text(members) +
                                         " runs at two rates (" + describe(members.front()) +
                                         " and " + describe(*other_rate) +
                                         "); a loop is solved at one rate");
        continue;
      }
      const auto gated = std::find_if(members.begin(), members.end(), [&](int b) {
        return model_.blocks[b].conditional_subsystem >= 0;
      });
      if (gated != members.end()) {
        const int g = model_.blocks[*gated].conditional_subsystem;
        report_at_block(*gated, "algebraic loop " + cycle_text(members) + " runs through " +
                                    model_.conditional_subsystems[g].title() +
                                    ", which cannot yet be solved; break it with a block "
                                    "whose output depends on its state only");
        continue;
      }
      for (int b : members) model_.loop_of_block[b] = index;
      loop.names = join(quoted, ", ");
      const std::vector<detail::OutputRef> algebraic = algebraic_outputs(members);
      const detail::LoopCut cut = detail::cut_loop(
          members, edges_, [&](int b, int port) { return widths(b)[port]; }, algebraic);
      loop.blocks = cut.order;
      for (const auto& [b, port] : cut.outputs) {
        loop.cuts.push_back({b, port});
        loop.residual_inputs.push_back(model_.blocks[b].block->outputs()[port].algebraic_residual);
        loop.elements += widths(b)[port];
      }
      // A constraint that changes inside steps is the model's algebraic variables, and so,
      // under a DAE solver (which integrates them), is any loop that does; one at a discrete
      // or constant rate is solved at its hits, as under any solver.
      const bool continuous = model_.blocks[members.front()].sample_time.is_continuous();
      const bool dae_solver = integrates_algebraic_variables(model_.solver);
      if (continuous && ((!algebraic.empty() && cut.outputs == algebraic) || dae_solver)) {
        loop.algebraic_offset = model_.algebraic_size;
        model_.algebraic_size += loop.elements;
      }
      // Each Newton iteration may cost a Jacobian of n passes and an n x n factorisation.
      constexpr int kMaxUnknowns = 1024;
      if (loop.elements > kMaxUnknowns) {
        diagnostics_.add(loop.where, "algebraic loop " + cycle_text(members) + " has " +
                                         std::to_string(loop.elements) + " unknowns (at most " +
                                         std::to_string(kMaxUnknowns) +
                                         "); break it with a block whose output depends on its "
                                         "state only (a delay, an integrator)");
        continue;
      }
      // The loop's blocks, side by side in execution_order (each once: a block in a loop is
      // never called apart), in its own order.
      std::size_t first = model_.execution_order.size();
      for (int b : members) first = std::min(first, position[static_cast<std::size_t>(b)]);
      std::copy(loop.blocks.begin(), loop.blocks.end(),
                model_.execution_order.begin() + static_cast<std::ptrdiff_t>(first));
      // No warning for the model's own constraints: the loop their algebraic outputs break.
      if (cut.outputs != algebraic) {
        const std::string how = continuous && dae_solver
                                    ? "integrated by " + model_.solver + " as algebraic variables"
                                    : "solved by Newton's method";
        model_.warnings.push_back({loop.where, "algebraic loop through " + loop.names + " (" +
                                                   std::to_string(loop.elements) +
                                                   " signal element" +
                                                   (loop.elements == 1 ? "" : "s") + ") " + how});
      }
      model_.algebraic_loops.push_back(std::move(loop));
    }
  }

  const DiagramDefinition& diagram_;
  const BlockRegistry& registry_;
  const CompileOptions& options_;
  detail::Diagnostics diagnostics_;
  detail::SimulationSettings settings_{diagram_, options_, diagnostics_};
  std::size_t settings_faults_ = 0;           // of diagnostics_: the settings' (they stop nothing)
  std::unordered_set<std::string> unlogged_;  // logs at fault: their column names
  detail::FlatDiagram flat_;
  const ExpressionScope* scope_ = nullptr;  // the diagram's own parameters
  CompiledModel model_;
  // The blocks by name (the keys view the model's names, which never move: the blocks are
  // reserved).
  std::unordered_map<std::string_view, int> index_;
  int scans_ = 0;  // lookups by name without the index (see find_block)
  DiagramDefinition* consumed_;
  // Every block's inputs, and outputs, numbered block after block: block b's start at
  // first_input_[b] (first_output_[b]); one more at the end.
  std::vector<std::size_t> first_input_{0}, first_output_{0};
  Lists consumers_;                             // per block: blocks it drives (repeats allowed)
  std::vector<int> widths_;                     // per output
  Lists depends_;                               // per output: the inputs of its block it depends on
  std::vector<char> reads_;                     // per input: read by its block's output call
  std::vector<detail::FeedthroughEdge> edges_;  // of the feedthrough graph
  std::vector<std::vector<int>> loops_;         // algebraic loops: their blocks, sorted
};

}  // namespace

CompiledModel compile(const DiagramDefinition& diagram, const BlockRegistry& registry,
                      const CompileOptions& options) {
  return Compiler(diagram, registry, options).run();
}

CompiledModel compile(DiagramDefinition&& diagram, const BlockRegistry& registry,
                      const CompileOptions& options) {
  return Compiler(diagram, registry, options, &diagram).run();
}

}  // namespace blockflow
