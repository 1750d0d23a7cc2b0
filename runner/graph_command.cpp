// blockflow graph DIAGRAM [--out FILE.dot|.svg|.png|.pdf] [--flatten]
//
// The compiled diagram as Graphviz DOT, written by Boost.Graph's write_graphviz: a record
// per block (type, name, parameters as written, sample time), filled by sample time; an
// edge per connection, labelled with the ports; subsystems as clusters unless --flatten.
#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <map>
#include <sstream>

// g++ 12 sees maybe-uninitialized edge iterators inside write_graphviz (a false positive).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/graphviz.hpp>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

#include "blockflow/text.h"
#include "commands.h"
#include "external_tools.h"
#include "output_file.h"

namespace blockflow::runner {
namespace {

struct Connection {
  PortRef from, to;
};
using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::directedS, boost::no_property,
                                    Connection>;

// Text inside a record label: its structure characters (and backslashes) escaped.
std::string record_text(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (std::string_view("{}|<>\\").find(c) != std::string_view::npos) out += '\\';
    out += c;
  }
  return out;
}

// A DOT string. Backslashes stay: in labels they are escapes (\l, \{) meant for dot.
std::string dot_string(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '\\';
    out += c;
  }
  return out + "\"";
}

// "0.001" or "0.001, offset 0.0005"
std::string period_text(const SampleTime& s) {
  std::string text = number_text(s.period());
  if (s.offset() != 0) text += ", offset " + number_text(s.offset());
  return text;
}

// Fill colours: continuous, constant, then one per discrete rate (fastest first).
constexpr const char* kContinuousColour = "#d4e4f4";
constexpr const char* kConstantColour = "#e4e4e4";
constexpr const char* kRateColours[] = {"#fbd0a8", "#cde6c3", "#e6cdeb",
                                        "#fbeea0", "#f4c2c2", "#c4e8e4"};

std::string colour_of(int rate) {
  if (rate == kContinuousRate) return kContinuousColour;
  if (rate == kConstantRate) return kConstantColour;
  return kRateColours[rate % std::size(kRateColours)];
}

std::string shortened(const std::string& text, std::size_t limit) {
  return text.size() <= limit ? text : text.substr(0, limit - 3) + "...";
}

// The blocks of each subsystem, by the prefix of their flattened names ("plant.load").
struct Cluster {
  std::vector<int> blocks;
  std::map<std::string, Cluster> children;
};

void write_cluster(std::ostream& out, const std::string& path, const std::string& name,
                   const Cluster& c, int depth) {
  const std::string indent(static_cast<std::size_t>(depth) * 2, ' ');
  out << indent << "subgraph " << dot_string("cluster_" + path) << " {\n"
      << indent << "  label=" << dot_string(name) << "; style=\"rounded\"; color=\"gray45\";"
      << " fontname=\"Helvetica-Bold\";\n";
  for (int b : c.blocks) out << indent << "  " << b << ";\n";
  for (const auto& [child, sub] : c.children) {
    write_cluster(out, path + "." + child, child, sub, depth + 1);
  }
  out << indent << "}\n";
}

std::string dot_of(const CompiledModel& model, bool flatten) {
  Graph graph(model.blocks.size());
  for (std::size_t b = 0; b < model.blocks.size(); ++b) {
    const CompiledBlock& cb = model.blocks[b];
    for (std::size_t p = 0; p < cb.drivers.size(); ++p) {
      const PortRef from = cb.drivers[p];
      boost::add_edge(static_cast<std::size_t>(from.block), b,
                      Connection{from, {static_cast<int>(b), static_cast<int>(p)}}, graph);
    }
  }

  auto vertex_writer = [&](std::ostream& out, std::size_t v) {
    const CompiledBlock& cb = model.blocks[v];
    // Within a cluster the block's own name; flattened, the full one.
    const std::size_t dot = cb.name.rfind('.');
    const std::string name =
        flatten || dot == std::string::npos ? cb.name : cb.name.substr(dot + 1);
    std::string details;
    for (const auto& [parameter, expression] : cb.parameters) {
      if (parameter == "sample_time") continue;  // shown as Ts below, evaluated
      details += record_text(shortened(parameter + " = " + expression, 32)) + "\\l";
    }
    if (cb.sample_time.is_discrete()) {
      details += record_text("Ts = " + period_text(cb.sample_time)) + "\\l";
    }
    // Left to right, a record's fields stack top to bottom: type, name, parameters.
    std::string label = record_text(cb.type) + "|" + record_text(name);
    if (!details.empty()) label += "|" + details;
    out << "[label=" << dot_string(label) << ", fillcolor=" << dot_string(colour_of(cb.rate))
        << ", tooltip="
        << dot_string(cb.name + " (" + cb.type + "), line " + std::to_string(cb.where.line)) << "]";
  };

  auto edge_writer = [&](std::ostream& out, const Graph::edge_descriptor& e) {
    const Connection& c = graph[e];
    const CompiledBlock& from = model.blocks[c.from.block];
    const CompiledBlock& to = model.blocks[c.to.block];
    std::string label = from.block->outputs()[c.from.port].name + " \xe2\x86\x92 " +
                        to.block->inputs()[c.to.port].name;
    const int width = from.outputs[c.from.port].width;
    if (width > 1) label += " [" + std::to_string(width) + "]";
    out << "[label=" << dot_string(label) << "]";
  };

  auto graph_writer = [&](std::ostream& out) {
    out << "label=" << dot_string(model.name + " (" + model.file + ")") << ";\n"
        << "labelloc=\"t\"; fontname=\"Helvetica-Bold\"; rankdir=\"LR\";\n"
        << "node [shape=\"record\", style=\"rounded,filled\", fontname=\"Helvetica\", "
           "fontsize=10];\n"
        << "edge [fontname=\"Helvetica\", fontsize=8, color=\"gray30\"];\n";
    // The legend: what each fill colour means.
    out << "legend [shape=\"plaintext\", style=\"\", label=<<table border=\"0\" "
           "cellborder=\"1\" cellspacing=\"0\" cellpadding=\"3\"><tr><td colspan=\"2\">"
           "<b>sample time</b></td></tr>";
    auto row = [&](const std::string& colour, const std::string& what) {
      out << "<tr><td bgcolor=\"" << colour << "\">   </td><td align=\"left\">" << what
          << "</td></tr>";
    };
    row(kContinuousColour, "continuous");
    for (std::size_t r = 0; r < model.rates.size(); ++r) {
      if (model.rate_runs_blocks[r]) {
        row(colour_of(static_cast<int>(r)), "every " + period_text(model.rates[r]) + " s");
      }
    }
    if (std::any_of(model.blocks.begin(), model.blocks.end(),
                    [](const CompiledBlock& b) { return b.rate == kConstantRate; }))
      row(kConstantColour, "constant");
    out << "</table>>];\n";
    if (flatten) return;
    Cluster top;
    for (std::size_t b = 0; b < model.blocks.size(); ++b) {
      Cluster* c = &top;
      const std::string& name = model.blocks[b].name;
      for (std::size_t begin = 0, dot; (dot = name.find('.', begin)) != std::string::npos;
           begin = dot + 1) {
        c = &c->children[name.substr(begin, dot - begin)];
      }
      c->blocks.push_back(static_cast<int>(b));
    }
    for (const auto& [name, cluster] : top.children) write_cluster(out, name, name, cluster, 0);
  };

  std::ostringstream dot;
  boost::write_graphviz(dot, graph, vertex_writer, edge_writer, graph_writer);
  return dot.str();
}

std::string extension_of(const std::string& path) {
  const std::size_t dot = path.rfind('.');
  const std::size_t slash = path.rfind('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  return path.substr(dot + 1);
}

}  // namespace

void setup_graph(CLI::App& app, GraphOptions& options) {
  CLI::App* command =
      app.add_subcommand("graph", "draw a diagram's blocks and connections (Graphviz)");
  add_diagram_options(*command, options.diagram, false);
  command->add_option("--out,-o", options.out,
                      "FILE.dot (DOT text), or FILE.svg, FILE.png, FILE.pdf drawn by Graphviz's "
                      "dot (default: DOT on standard output)");
  command->add_flag("--flatten", options.flatten,
                    "one flat graph, as the engine runs it, without subsystem clusters");
}

int run_graph(const GraphOptions& options) {
  CompiledModel model;
  if (!load_and_compile(options.diagram, model)) return kBadInput;
  const std::string dot = dot_of(model, options.flatten);
  if (options.out.empty() || options.out == "-") {
    std::fwrite(dot.data(), 1, dot.size(), stdout);
    return kSuccess;
  }
  const std::string ext = extension_of(options.out);
  if (ext == "dot" || ext == "gv") {
    return OutputFile::write_whole(options.out, dot, "the graph") ? kSuccess : kSimulationFailed;
  }
  if (ext != "svg" && ext != "png" && ext != "pdf") {
    std::fprintf(stderr,
                 "blockflow: error: cannot draw the graph to '%s': write FILE.dot, "
                 "FILE.svg, FILE.png or FILE.pdf\n",
                 options.out.c_str());
    return kBadInput;
  }
  const std::string program = find_program("dot", "BLOCKFLOW_DOT");
  if (program.empty()) {
    std::fprintf(stderr,
                 "blockflow: error: drawing the graph as %s needs Graphviz's dot, "
                 "which is not installed (not on PATH); install it (apt-get install "
                 "graphviz), or write --out FILE.dot\n",
                 ext.c_str());
    return kBadInput;
  }
  OutputFile out(options.out);
  const std::string written = out.error().empty() ? out.path_for_program() : "";
  if (written.empty()) {
    std::fprintf(stderr, "blockflow: error: cannot write the graph to %s: %s\n",
                 options.out.c_str(),
                 out.error().empty() ? "cannot make a temporary file" : out.error().c_str());
    return kSimulationFailed;
  }
  std::string message;
  if (run_program(program, {"-T" + ext, "-o", written}, dot, message) != 0) {
    out.discard();
    std::fprintf(stderr, "blockflow: error: dot failed drawing %s%s%s\n", options.out.c_str(),
                 message.empty() ? "" : ": ", message.c_str());
    return kSimulationFailed;
  }
  if (!out.commit()) {
    std::fprintf(stderr, "blockflow: error: cannot write the graph to %s: %s\n",
                 options.out.c_str(), std::strerror(errno));
    return kSimulationFailed;
  }
  std::fprintf(stderr, "wrote %s\n", options.out.c_str());
  return kSuccess;
}

}  // namespace blockflow::runner
