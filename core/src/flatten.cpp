#include "flatten.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <optional>
#include <set>
#include <stdexcept>
#include <unordered_map>

#include "blockflow/text.h"
#include "name_index.h"
#include "prefault.h"

namespace blockflow::detail {
namespace {

constexpr int kMaxDepth = 32;

// Where a signal comes from, before the subsystem ports in between are looked through.
// kFault: a source at fault, already reported.
struct Endpoint {
  enum class Kind { kBlock, kInport, kOutport, kFault };
  Kind kind = Kind::kBlock;
  int instance = 0;  // kInport, kOutport: whose port
  std::string name;  // kInport, kOutport: the port's name
  FlatPort block;    // kBlock
};

// A flat block's name inside its instance: its path without the instance's.
struct LocalName {
  const std::deque<FlatBlock>* blocks = nullptr;
  std::size_t prefix = 0;  // the instance's path and its '.'
  std::string_view operator()(int b) const {
    return std::string_view((*blocks)[b].definition.name).substr(prefix);
  }
};

// One subsystem instance (the diagram itself is instance 0).
struct Instance {
  std::string path;  // "" for the diagram, "plant", "plant.motor", ...
  const DiagramDefinition* definition = nullptr;
  const ExpressionScope* scope = nullptr;
  SourceLocation where;  // the <subsystem> element (the diagram's own element for 0)
  std::map<std::string, int> children;
  // Its blocks, by name: their indices in FlatDiagram::blocks (a generated diagram has 10^5).
  NameIndex<LocalName> blocks;
  std::map<std::string, Endpoint> inport_drivers;   // set by the parent's connections
  std::map<std::string, Endpoint> outport_drivers;  // set by its own connections
  std::map<std::string, SourceLocation> driven_at;  // "in:NAME" / "out:NAME" -> connect line
  // A connection names an inport it lacks: its inports, if undriven, are not reported (the
  // connection was probably meant for one of them).
  bool misnamed = false;
  int group = -1;  // the innermost enabled subsystem its blocks are in (FlatGroup), or -1

  std::string prefixed(const std::string& name) const {
    return path.empty() ? name : path + "." + name;
  }
  // The block `text` names, or a port of it ("block.port"): none has a '.' in its name.
  std::optional<FlatPort> block_port(std::string_view text) const {
    const std::size_t dot = text.find('.');
    const int found = blocks.find(text.substr(0, dot));
    if (found < 0) return std::nullopt;
    return FlatPort{
        found, dot == std::string_view::npos ? std::string() : std::string(text.substr(dot + 1))};
  }
  std::string title() const {
    return path.empty() ? "diagram '" + definition->name + "'" : "subsystem '" + path + "'";
  }
  const PortDefinition* inport(const std::string& name) const {
    return find(definition->inports, name);
  }
  const PortDefinition* outport(const std::string& name) const {
    return find(definition->outports, name);
  }
  static const PortDefinition* find(const std::vector<PortDefinition>& ports,
                                    const std::string& n) {
    for (const PortDefinition& p : ports) {
      if (p.name == n) return &p;
    }
    return nullptr;
  }
};

std::string port_list(const std::vector<PortDefinition>& ports) {
  std::vector<std::string> names;
  for (const PortDefinition& p : ports) names.push_back(p.name);
  return names.empty() ? "none" : join(names, ", ");
}

// The identifiers an expression uses (not the functions it calls).
std::set<std::string> identifiers(const std::string& expression) {
  std::set<std::string> out;
  for (std::size_t i = 0; i < expression.size();) {
    const unsigned char c = static_cast<unsigned char>(expression[i]);
    if (std::isalpha(c) || c == '_') {
      std::size_t j = i;
      while (j < expression.size() &&
             (std::isalnum(static_cast<unsigned char>(expression[j])) || expression[j] == '_')) {
        ++j;
      }
      std::size_t k = j;
      while (k < expression.size() && expression[k] == ' ') ++k;
      if (k >= expression.size() || expression[k] != '(') out.insert(expression.substr(i, j - i));
      i = j;
    } else if (std::isdigit(c) || c == '.') {
      // Skip a number with its exponent (1e-3 has no identifier 'e').
      while (i < expression.size() &&
             (std::isalnum(static_cast<unsigned char>(expression[i])) || expression[i] == '.')) {
        ++i;
      }
    } else {
      ++i;
    }
  }
  return out;
}

// " (parameters: a, b)", or "; it has none": after a name that is not one of them.
std::string parameter_list(const std::vector<std::string>& names) {
  return names.empty() ? "; it has none" : " (parameters: " + join(names, ", ") + ")";
}

class Flattener {
 public:
  Flattener(const std::vector<ParameterOverride>& overrides, Diagnostics& diagnostics)
      : diagnostics_(diagnostics) {
    for (const ParameterOverride& o : overrides) {
      const std::size_t dot = o.name.rfind('.');
      const std::string path = dot == std::string::npos ? "" : o.name.substr(0, dot);
      const std::string name = dot == std::string::npos ? o.name : o.name.substr(dot + 1);
      overrides_[path][name] = {o.expression, o.option, false};
    }
  }

  // `consumed`: the diagram itself, whose blocks and connections may be taken.
  FlatDiagram run(const DiagramDefinition& diagram, DiagramDefinition* consumed = nullptr) {
    consumed_ = consumed;
    for (const PortDefinition& p : diagram.inports) {
      throw DiagramError(p.where, "diagram '" + diagram.name + "' has an inport ('" + p.name +
                                      "'): it is a subsystem; use it with <subsystem file=...>");
    }
    instances_.push_back({});
    Instance& root = instances_[0];
    root.blocks = NameIndex<LocalName>({&out_.blocks, 0});
    root.definition = &diagram;
    root.where = diagram.where;
    root.scope = define_scope(0, nullptr, {});
    out_.root_scope = root.scope;
    expand(0, {canonical(diagram.where.file)}, 0);
    resolve_pending();
    check_overrides_used(diagram);
    return std::move(out_);
  }

 private:
  struct Override {
    std::string expression;
    std::string option;  // --set, --vary
    bool used = false;
  };
  // A connection from a subsystem's port: its source is found once every port is driven.
  struct Pending {
    std::size_t connection;  // in FlatDiagram::connections
    Endpoint from;
  };

  // The scope of instance i: its parent's, then its own parameters, each from (first found)
  // the command line, a <set>, or its default.
  const ExpressionScope* define_scope(int i, const ExpressionScope* parent,
                                      const std::vector<ParameterDefinition>& sets) {
    const Instance& instance = instances_[i];
    auto scope = std::make_unique<ExpressionScope>();
    if (parent != nullptr) scope->define_all(*parent);
    const std::vector<ParameterDefinition>& declared = instance.definition->parameters;
    std::vector<std::string> names;
    for (const ParameterDefinition& p : declared) names.push_back(p.name);
    for (const ParameterDefinition& set : sets) {
      if (std::find(names.begin(), names.end(), set.name) == names.end()) {
        throw DiagramError(set.where, instance.title() + " has no parameter '" + set.name + "'" +
                                          did_you_mean(set.name, names) + parameter_list(names));
      }
    }
    std::set<std::string> seen;
    auto overridden = overrides_.find(instance.path);
    for (const ParameterDefinition& p : declared) {
      if (!seen.insert(p.name).second) {
        throw DiagramError(p.where, "parameter '" + p.name + "' is defined twice");
      }
      try {
        if (overridden != overrides_.end() && overridden->second.count(p.name)) {
          Override& o = overridden->second[p.name];
          o.used = true;
          try {
            scope->define(p.name, (parent ? *parent : *scope).value(o.expression));
          } catch (const std::invalid_argument& e) {
            throw DiagramError(SourceLocation::command_line(),
                               o.option + " " + instance.prefixed(p.name) + ": " + e.what());
          }
          continue;
        }
        const ParameterDefinition* set = nullptr;
        for (const ParameterDefinition& s : sets) {
          if (s.name == p.name) set = &s;
        }
        if (set != nullptr) {
          try {
            scope->define(p.name, parent->value(set->expression));
          } catch (const std::invalid_argument& e) {
            throw DiagramError(set->where, "<set> of parameter '" + p.name + "': " + e.what());
          }
          continue;
        }
        if (identifiers(p.expression).count(p.name)) {
          throw DiagramError(
              p.where, "parameter '" + p.name + "' depends on itself ('" + p.expression + "')");
        }
        scope->define(p.name, scope->value(p.expression));
      } catch (const std::invalid_argument& e) {
        throw DiagramError(p.where, "parameter '" + p.name + "': " + e.what());
      }
    }
    out_.scopes.push_back(std::move(scope));
    return out_.scopes.back().get();
  }

  // `--set PATH.NAME=EXPR` where PATH is a block: one of its settings, replacing a <set> of
  // that name (whether its type takes settings, the compiler checks).
  void override_settings(BlockDefinition& block) {
    if (overrides_.empty()) return;
    const auto overridden = overrides_.find(block.name);
    if (overridden == overrides_.end()) return;
    for (auto& [name, o] : overridden->second) {
      o.used = true;
      ParameterDefinition setting{name, o.expression, SourceLocation::command_line(), o.option};
      const auto s =
          std::find_if(block.sets.begin(), block.sets.end(),
                       [&](const ParameterDefinition& d) { return d.name == setting.name; });
      if (s != block.sets.end()) {
        *s = std::move(setting);
      } else {
        block.sets.push_back(std::move(setting));
      }
    }
  }

  void check_overrides_used(const DiagramDefinition& diagram) {
    for (const auto& [path, names] : overrides_) {
      for (const auto& [name, o] : names) {
        if (o.used) continue;
        const std::string full = path.empty() ? name : path + "." + name;
        const Instance* instance = nullptr;
        for (const Instance& i : instances_) {
          if (i.path == path) instance = &i;
        }
        const SourceLocation command_line = SourceLocation::command_line();
        if (instance == nullptr) {
          std::vector<std::string> paths;
          for (const Instance& i : instances_) {
            if (!i.path.empty()) paths.push_back(i.path);
          }
          throw DiagramError(command_line, o.option + " " + full + ": diagram '" + diagram.name +
                                               "' has no subsystem '" + path + "'" +
                                               did_you_mean(path, paths));
        }
        std::vector<std::string> declared;
        for (const ParameterDefinition& p : instance->definition->parameters) {
          declared.push_back(p.name);
        }
        throw DiagramError(
            command_line, o.option + " " + full + ": " + instance->title() + " has no parameter '" +
                              name + "'" + did_you_mean(name, declared) + parameter_list(declared));
      }
    }
  }

  // Reads a subsystem's file, relative to the file that names it.
  std::shared_ptr<const DiagramDefinition> read(const SubsystemDefinition& s,
                                                const std::vector<std::string>& files) {
    namespace fs = std::filesystem;
    const fs::path including = fs::path(s.where.file.str()).parent_path();
    const fs::path path = (including / s.file).lexically_normal();
    const std::string key = canonical(path.string());
    if (std::find(files.begin(), files.end(), key) != files.end()) {
      std::string chain;
      for (const std::string& f : files) chain += fs::path(f).filename().string() + " -> ";
      throw DiagramError(s.where, "subsystem '" + s.name + "' includes '" + s.file +
                                      "', which includes itself: " + chain +
                                      path.filename().string());
    }
    auto cached = out_.files.find(key);
    if (cached != out_.files.end()) return cached->second;
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) {
      throw DiagramError(s.where, "subsystem '" + s.name + "': cannot open the file '" + s.file +
                                      "' (looked for " + path.string() + ")");
    }
    auto loaded = std::make_shared<const DiagramDefinition>(load_diagram_file(path.string()));
    out_.files.emplace(key, loaded);
    return loaded;
  }

  static std::string canonical(const std::string& file) {
    std::error_code ec;
    const std::filesystem::path path = std::filesystem::weakly_canonical(file, ec);
    return ec ? file : path.string();
  }

  // Flattens instance i: its blocks, its children, its connections and logs. `files`: the
  // chain of files that include it, itself last (for cycles).
  void expand(int i, const std::vector<std::string>& files, int depth) {
    if (depth > kMaxDepth) {
      throw DiagramError(instances_[i].where,
                         "subsystems nested more than " + std::to_string(kMaxDepth) + " deep");
    }
    const DiagramDefinition& d = *instances_[i].definition;
    out_.requirements.insert(out_.requirements.end(), d.requirements.begin(), d.requirements.end());

    // Each name once among the ports, subsystems and blocks: the blocks' in their own map
    // (one hash per block), the others' here, with the line that used them.
    std::unordered_map<std::string, int> names;
    instances_[i].blocks.reserve(d.blocks.size());
    // (instances_[i] by index throughout: a subsystem's expansion adds instances.)
    auto claim = [&](const std::string& name, const SourceLocation& where, const char* what,
                     int block = -1) {
      if (name.find('.') != std::string::npos) {
        throw DiagramError(where, std::string(what) + " name '" + name +
                                      "' contains '.', which separates the parts of a path");
      }
      NameIndex<LocalName>& blocks = instances_[i].blocks;
      std::optional<int> first_line;
      if (auto other = names.find(name); other != names.end()) {
        first_line = other->second;
      } else if (block < 0) {
        if (const int b = blocks.find(name); b >= 0) {
          first_line = out_.blocks[b].definition.where.line;
        } else {
          names.emplace(name, where.line);
        }
      } else if (const int b = blocks.try_add(name, block); b != block) {
        first_line = out_.blocks[b].definition.where.line;
      }
      if (first_line) {
        // Blocks are claimed before subsystems: the error goes to the later line of the two.
        const int first = std::min(*first_line, where.line);
        const SourceLocation second{where.file, std::max(*first_line, where.line)};
        throw DiagramError(second, "duplicate name '" + name + "' in " + instances_[i].title() +
                                       " (first used at line " + std::to_string(first) + ")");
      }
    };
    for (const PortDefinition& p : d.inports) claim(p.name, p.where, "inport");
    for (const PortDefinition& p : d.outports) claim(p.name, p.where, "outport");
    // The diagram's own blocks are moved when it is consumed: their names need no prefix.
    DiagramDefinition* own = i == 0 ? consumed_ : nullptr;
    for (const BlockDefinition& b : d.blocks) {
      const int index = static_cast<int>(out_.blocks.size());
      if (own != nullptr) {
        out_.blocks.push_back({std::move(const_cast<BlockDefinition&>(b)), instances_[i].scope});
        override_settings(out_.blocks.back().definition);
        const BlockDefinition& moved = out_.blocks.back().definition;
        claim(moved.name, moved.where, "block", index);
        continue;
      }
      FlatBlock flat{b, instances_[i].scope, instances_[i].group};
      flat.definition.name = instances_[i].prefixed(b.name);
      override_settings(flat.definition);
      out_.blocks.push_back(std::move(flat));  // first: the index reads its name there
      claim(b.name, b.where, "block", index);
    }
    if (own != nullptr) own->blocks = std::vector<BlockDefinition>();  // = {} keeps the memory
    std::vector<std::pair<int, const SubsystemDefinition*>> conditional_here;
    for (const SubsystemDefinition& s : d.subsystems) {
      claim(s.name, s.where, "subsystem");
      std::shared_ptr<const DiagramDefinition> body = s.file.empty() ? s.body : read(s, files);
      Instance child;
      child.path = instances_[i].prefixed(s.name);
      child.blocks = NameIndex<LocalName>({&out_.blocks, child.path.size() + 1});
      child.definition = body.get();
      child.where = s.where;
      const int c = static_cast<int>(instances_.size());
      instances_[i].children[s.name] = c;
      child.group = instances_[i].group;
      if (s.enable || s.trigger) {
        child.group = static_cast<int>(out_.groups.size());
        out_.groups.push_back({child.path,
                               {},
                               s.trigger ? std::optional(s.edge) : std::nullopt,
                               s.reset_states_when_enabling,
                               s.reset_outputs_when_disabled,
                               {},
                               instances_[i].group,
                               s.where});
        group_instances_.push_back(c);
        conditional_here.push_back({child.group, &s});
      }
      instances_.push_back(std::move(child));
      instances_[c].scope = define_scope(c, instances_[i].scope, s.sets);
      std::vector<std::string> child_files = files;
      if (!s.file.empty()) child_files.push_back(canonical(body->where.file));
      expand(c, child_files, depth + 1);
    }
    // Each enable or trigger signal is the enclosing diagram's (any of its subsystems'
    // outports among them), found once every port there is driven.
    for (const auto& conditional : conditional_here) {
      const SubsystemDefinition& s = *conditional.second;
      Endpoint source;
      source.kind = Endpoint::Kind::kFault;
      diagnostics_.collect(
          [&] { source = signal(i, s.enable ? *s.enable : *s.trigger, s.where, false); });
      pending_groups_.push_back({conditional.first, source});
    }
    if (i == 0) reserve_present(out_.connections, out_.connections.size() + d.connections.size());
    for (const ConnectionDefinition& c : d.connections) connect(i, c);
    if (own != nullptr) own->connections = std::vector<ConnectionDefinition>();
    for (const LogDefinition& log : d.logs) {
      FlatLog flat{log, instances_[i].scope};
      const std::optional<std::string> signal = flat_signal(i, log.signal, log.where);
      flat.definition.signal = signal.value_or("");
      flat.source_at_fault = !signal;
      flat.definition.name = instances_[i].prefixed(log.name.empty() ? log.signal : log.name);
      out_.logs.push_back(std::move(flat));
    }
    if (i == 0) {
      for (const MetricDefinition& m : d.metrics) {
        out_.metric_signals.push_back(flat_signal(i, m.signal, m.where));
      }
    }
  }

  // A signal named inside instance i, as the flat block's output it is ("plant.load.x");
  // none if it is at fault (reported).
  std::optional<std::string> flat_signal(int i, const std::string& text,
                                         const SourceLocation& where) {
    FlatPort source;
    diagnostics_.collect([&] { source = resolve(signal(i, text, where), where); });
    if (source.block < 0) return std::nullopt;
    std::string flat = out_.blocks[source.block].definition.name;
    if (!source.port.empty()) flat += "." + source.port;
    return flat;
  }

  [[noreturn]] void unknown(int i, const std::string& head, const std::string& text,
                            const SourceLocation& where) const {
    // The close match is looked for among every name of the instance: not for a fault that
    // is only counted, as one of thousands would take minutes.
    if (!diagnostics_.would_list(where)) {
      throw DiagramError(where, "unknown block or subsystem '" + head + "'");
    }
    const Instance& in = instances_[i];
    std::vector<std::string> known = in.blocks.names();
    std::sort(known.begin(), known.end());  // the suggestion must not depend on hashing
    for (const auto& [name, c] : in.children) known.push_back(name);
    for (const PortDefinition& p : in.definition->inports) known.push_back(p.name);
    throw DiagramError(where, "unknown block or subsystem '" + head + "'" +
                                  (head == text ? "" : " in '" + text + "'") +
                                  did_you_mean(head, known));
  }

  // A signal source named inside instance i: a block's output, one of i's inports, or an
  // outport of one of i's subsystems. `deep` lets a log reach further inside.
  Endpoint signal(int i, const std::string& text, const SourceLocation& where, bool deep = true) {
    const Instance& in = instances_[i];
    if (auto block = in.block_port(text)) return {Endpoint::Kind::kBlock, 0, "", *block};
    if (in.inport(text)) return {Endpoint::Kind::kInport, i, text, {}};
    const std::size_t dot = text.find('.');
    const std::string head = text.substr(0, dot);
    auto child = in.children.find(head);
    if (child == in.children.end() || dot == std::string::npos) {
      if (child != in.children.end()) {
        const Instance& sub = instances_[child->second];
        throw DiagramError(where, "name an outport of subsystem '" + sub.path +
                                      "': " + port_list(sub.definition->outports));
      }
      unknown(i, head, text, where);
    }
    const std::string rest = text.substr(dot + 1);
    const Instance& sub = instances_[child->second];
    if (sub.outport(rest)) return {Endpoint::Kind::kOutport, child->second, rest, {}};
    if (deep && rest.find('.') != std::string::npos) return signal(child->second, rest, where);
    if (deep && sub.blocks.find(rest) >= 0) return signal(child->second, rest, where);
    throw DiagramError(where, "subsystem '" + sub.path + "' has no outport '" + rest +
                                  "'; its outports: " + port_list(sub.definition->outports));
  }

  // A fault in a connection is reported and the connection left out; one whose source is at
  // fault still drives what it names, which is then not reported undriven as well.
  void connect(int i, const ConnectionDefinition& c) {
    Endpoint from;
    from.kind = Endpoint::Kind::kFault;
    diagnostics_.collect([&] { from = signal(i, c.from, c.where, false); });
    diagnostics_.collect([&] { connect_to(i, c, from); });
  }

  void connect_to(int i, const ConnectionDefinition& c, const Endpoint& from) {
    Instance& in = instances_[i];
    auto drive = [&](std::map<std::string, Endpoint>& drivers, const std::string& key,
                     const std::string& port, const std::string& what) {
      if (drivers.count(port)) {
        throw DiagramError(c.where, what + " is driven twice (already connected at line " +
                                        std::to_string(in.driven_at[key].line) + ")");
      }
      drivers[port] = from;
      in.driven_at[key] = c.where;
    };
    if (auto to = in.block_port(c.to)) {
      const bool from_port =
          from.kind == Endpoint::Kind::kInport || from.kind == Endpoint::Kind::kOutport;
      if (from_port) pending_.push_back({out_.connections.size(), from});
      out_.connections.push_back(
          {from.kind == Endpoint::Kind::kBlock ? from.block : FlatPort{}, std::move(*to), c.where});
      return;
    }
    if (in.outport(c.to)) {
      drive(in.outport_drivers, "out:" + c.to, c.to, "outport '" + c.to + "' of " + in.title());
      return;
    }
    const std::size_t dot = c.to.find('.');
    const std::string head = c.to.substr(0, dot);
    auto child = in.children.find(head);
    if (child == in.children.end()) unknown(i, head, c.to, c.where);
    Instance& sub = instances_[child->second];
    const std::string port = dot == std::string::npos ? "" : c.to.substr(dot + 1);
    if (!sub.inport(port)) {
      sub.misnamed = true;
      throw DiagramError(c.where, "subsystem '" + sub.path + "' has no inport '" + port +
                                      "'; its inports: " + port_list(sub.definition->inports));
    }
    drive(sub.inport_drivers, "in:" + sub.path + "." + port, port,
          "inport '" + port + "' of subsystem '" + sub.path + "'");
  }

  // Looks through subsystem ports to the block output behind them.
  FlatPort resolve(Endpoint e, const SourceLocation& where) const {
    for (std::size_t hops = 0; hops <= instances_.size() * 4 + 4; ++hops) {
      if (e.kind == Endpoint::Kind::kBlock) return e.block;
      if (e.kind == Endpoint::Kind::kFault) return {};
      const Instance& in = instances_[e.instance];
      if (e.kind == Endpoint::Kind::kInport) {
        auto d = in.inport_drivers.find(e.name);
        if (d == in.inport_drivers.end()) {
          if (in.misnamed) return {};
          throw DiagramError(in.where,
                             "inport '" + e.name + "' of " + in.title() + " is not connected");
        }
        e = d->second;
      } else {
        auto d = in.outport_drivers.find(e.name);
        if (d == in.outport_drivers.end()) {
          throw DiagramError(in.outport(e.name)->where,
                             "outport '" + e.name + "' of " + in.title() + " is not driven");
        }
        e = d->second;
      }
    }
    throw DiagramError(where, "subsystem ports that feed each other with no block between");
  }

  void resolve_pending() {
    for (const Pending& p : pending_) {
      FlatConnection& c = out_.connections[p.connection];
      diagnostics_.collect([&] { c.from = resolve(p.from, c.where); });
    }
    // (No structured bindings: clang 14 cannot capture them in the lambdas.)
    for (const std::pair<int, Endpoint>& pending : pending_groups_) {
      const std::size_t group = static_cast<std::size_t>(pending.first);
      FlatGroup& g = out_.groups[group];
      diagnostics_.collect([&] { g.signal = resolve(pending.second, g.where); });
      const Instance& in = instances_[group_instances_[group]];
      for (const auto& outport : in.outport_drivers) {
        FlatPort& port = g.outports.emplace_back();
        diagnostics_.collect([&] { port = resolve(outport.second, g.where); });
      }
    }
  }

  std::map<std::string, std::map<std::string, Override>> overrides_;  // path -> name -> value
  std::vector<Instance> instances_;
  std::vector<Pending> pending_;
  std::vector<std::pair<int, Endpoint>> pending_groups_;  // each enable or trigger signal's source
  std::vector<int> group_instances_;                      // each FlatGroup's instance
  FlatDiagram out_;
  DiagramDefinition* consumed_ = nullptr;
  Diagnostics& diagnostics_;
};

}  // namespace

FlatDiagram flatten(const DiagramDefinition& diagram,
                    const std::vector<ParameterOverride>& overrides, Diagnostics& diagnostics) {
  return Flattener(overrides, diagnostics).run(diagram);
}

FlatDiagram flatten(DiagramDefinition&& diagram, const std::vector<ParameterOverride>& overrides,
                    Diagnostics& diagnostics) {
  return Flattener(overrides, diagnostics).run(diagram, &diagram);
}

}  // namespace blockflow::detail
