// XML diagram format 1 -> DiagramDefinition. tinyxml2 stays inside this file.
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <tuple>
#include <utility>
#include <vector>

#include <tinyxml2.h>

#include "blockflow/diagram.h"
#include "blockflow/parameters.h"
#include "blockflow/registry.h"
#include "blockflow/text.h"

namespace blockflow {
namespace {

// kMaxDiagramBytes (parameters.h) caps the file: a block's data files share it.

using tinyxml2::XMLAttribute;
using tinyxml2::XMLDocument;
using tinyxml2::XMLElement;

class Loader {
 public:
  explicit Loader(std::string file) : file_(std::move(file)) {}

  DiagramDefinition load(const std::string& text) {
    text_ = text;
    XMLDocument doc(true, tinyxml2::COLLAPSE_WHITESPACE);
    if (doc.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS) {
      fail(std::max(1, doc.ErrorLineNum()), "malformed XML: " + describe(doc));
    }
    const XMLElement* root = doc.RootElement();
    if (root == nullptr) fail(1, "no root element; expected <diagram>");
    if (std::string(root->Name()) != "diagram") {
      fail(root, "the root element is <" + std::string(root->Name()) + ">; expected <diagram>");
    }
    return diagram(root);
  }

 private:
  [[noreturn]] void fail(int line, const std::string& message) const {
    throw DiagramError({file_, line}, message);
  }
  [[noreturn]] void fail(const XMLElement* e, const std::string& message) const {
    fail(e->GetLineNum(), message);
  }
  SourceLocation where(const XMLElement* e) const { return {file_, e->GetLineNum()}; }

  static std::string describe(const XMLDocument& doc) {
    std::string name = XMLDocument::ErrorIDToName(doc.ErrorID());
    if (name.rfind("XML_ERROR_", 0) == 0) name = name.substr(10);
    for (char& c : name) c = c == '_' ? ' ' : static_cast<char>(std::tolower(c));
    return name;
  }

  // Every attribute of `e` must be one of `allowed`.
  // A list, not a vector: it is checked for every element of a diagram of 10^5 blocks.
  void check_attributes(const XMLElement* e,
                        std::initializer_list<std::string_view> allowed) const {
    for (const XMLAttribute* a = e->FirstAttribute(); a; a = a->Next()) {
      const std::string_view name = a->Name();
      if (std::find(allowed.begin(), allowed.end(), name) != allowed.end()) continue;
      fail(e, "unknown attribute '" + std::string(name) + "' of <" + e->Name() + ">" +
                  did_you_mean(name, std::vector<std::string>(allowed.begin(), allowed.end())));
    }
  }

  std::string required(const XMLElement* e, const char* attribute) const {
    return required(e, attribute, e->Attribute(attribute));
  }
  // `value`: the attribute's, found by the caller (null when absent).
  std::string required(const XMLElement* e, const char* attribute, const char* value) const {
    if (value == nullptr) {
      fail(e, "<" + std::string(e->Name()) + "> needs the attribute '" + attribute + "'");
    }
    if (*value == '\0') {
      fail(e, "attribute '" + std::string(attribute) + "' of <" + e->Name() + "> is empty");
    }
    return value;
  }

  static std::optional<std::string> optional(const XMLElement* e, const char* attribute) {
    const char* value = e->Attribute(attribute);
    if (value == nullptr) return std::nullopt;
    return std::string(value);
  }

  DiagramDefinition diagram(const XMLElement* root) {
    check_attributes(root, {"name", "format"});
    DiagramDefinition d;
    d.name = required(root, "name");
    d.where = where(root);
    if (auto format = optional(root, "format"); format && *format != "1") {
      fail(root, "unsupported diagram format '" + *format + "'; this blockflow reads format 1");
    }
    contents(root, d, true);
    return d;
  }

  // The elements of a diagram or of an inline subsystem.
  void contents(const XMLElement* parent, DiagramDefinition& d, bool is_diagram) {
    std::vector<std::string> elements = {"requires", "parameters", "block",   "subsystem",
                                         "inport",   "outport",    "connect", "log"};
    if (is_diagram) elements.insert(elements.end(), {"simulation", "metric", "figure"});
    bool seen_simulation = false;
    // Counted first: grown by doubling, the two largest arrays would be up to twice their size.
    std::size_t blocks = 0, connections = 0;
    for (const XMLElement* e = parent->FirstChildElement(); e; e = e->NextSiblingElement()) {
      const std::string_view name = e->Name();
      blocks += name == "block";
      connections += name == "connect";
    }
    d.blocks.reserve(d.blocks.size() + blocks);
    d.connections.reserve(d.connections.size() + connections);
    for (const XMLElement* e = parent->FirstChildElement(); e; e = e->NextSiblingElement()) {
      const std::string_view name = e->Name();
      if (name == "requires") {
        check_attributes(e, {"plugin"});
        no_children(e);
        d.requirements.push_back({required(e, "plugin"), where(e)});
      } else if (name == "parameters") {
        parameters(e, d);
      } else if (name == "simulation" && is_diagram) {
        if (seen_simulation) fail(e, "a second <simulation> element");
        seen_simulation = true;
        simulation(e, d);
      } else if (name == "block") {
        block(e, d);
      } else if (name == "subsystem") {
        subsystem(e, d);
      } else if (name == "inport" || name == "outport") {
        check_attributes(e, {"name"});
        no_children(e);
        (name == "inport" ? d.inports : d.outports).push_back({required(e, "name"), where(e)});
      } else if (name == "connect") {
        connection(e, d);
      } else if (name == "log") {
        check_attributes(e, {"signal", "name", "every"});
        d.logs.push_back({required(e, "signal"), optional(e, "name").value_or(""),
                          optional(e, "every").value_or(""), where(e)});
      } else if (name == "metric" && is_diagram) {
        check_attributes(e, {"name", "signal", "reduce", "from", "to", "band", "target"});
        no_children(e);
        d.metrics.push_back({required(e, "name"), required(e, "signal"), required(e, "reduce"),
                             optional(e, "from").value_or(""), optional(e, "to").value_or(""),
                             optional(e, "band").value_or(""), optional(e, "target").value_or(""),
                             where(e)});
      } else if (name == "figure" && is_diagram) {
        figure(e, d);
      } else if (!(name == "set" && !is_diagram)) {
        fail(e, "unknown element <" + std::string(name) + "> in <" + parent->Name() + ">" +
                    did_you_mean(name, elements));
      }
    }
  }

  void figure(const XMLElement* e, DiagramDefinition& d) {
    check_attributes(e, {"name", "file", "title"});
    FigureDefinition f;
    f.name = required(e, "name");
    f.file = required(e, "file");
    f.title = optional(e, "title").value_or("");
    f.where = where(e);
    for (const XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
      if (std::string(c->Name()) != "plot") {
        fail(c, "unknown element <" + std::string(c->Name()) + "> in <figure>" +
                    did_you_mean(c->Name(), {"plot"}));
      }
      check_attributes(c, {"signals", "ylabel", "title", "yrange"});
      no_children(c);
      PlotDefinition plot;
      plot.signals = split_list(required(c, "signals"));
      if (plot.signals.empty()) fail(c, "attribute 'signals' of <plot> names no signal");
      plot.ylabel = optional(c, "ylabel").value_or("");
      plot.title = optional(c, "title").value_or("");
      if (auto range = optional(c, "yrange")) {
        plot.yrange = number_range(*range);
        if (!plot.yrange) {
          fail(c, "attribute 'yrange' of <plot> must be LO:HI with LO < HI, not '" + *range + "'");
        }
      }
      plot.where = where(c);
      f.plots.push_back(std::move(plot));
    }
    if (f.plots.empty()) fail(e, "<figure> '" + f.name + "' has no <plot>");
    d.figures.push_back(std::move(f));
  }

  // "yd, y" -> {"yd", "y"}; empty names dropped.
  static std::vector<std::string> split_list(const std::string& text) {
    std::vector<std::string> items = split_trimmed(text, ',');
    std::erase(items, std::string());
    return items;
  }

  void subsystem(const XMLElement* e, DiagramDefinition& d) {
    check_attributes(e, {"name", "file"});
    SubsystemDefinition s;
    s.name = required(e, "name");
    s.where = where(e);
    if (auto file = optional(e, "file")) {
      if (file->empty()) fail(e, "attribute 'file' of <subsystem> is empty");
      s.file = *file;
    }
    for (const XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
      if (std::string(c->Name()) == "set") {
        check_attributes(c, {"name", "value"});
        no_children(c);
        s.sets.push_back({required(c, "name"), required(c, "value"), where(c)});
      } else if (!s.file.empty()) {
        fail(c, "a <subsystem> read from a file holds only <set> elements, not <" +
                    std::string(c->Name()) + ">");
      }
    }
    if (s.file.empty()) {
      auto body = std::make_shared<DiagramDefinition>();
      body->name = s.name;
      body->where = s.where;
      contents(e, *body, false);
      s.body = std::move(body);
    }
    d.subsystems.push_back(std::move(s));
  }

  void parameters(const XMLElement* list, DiagramDefinition& d) {
    check_attributes(list, {});
    for (const XMLElement* e = list->FirstChildElement(); e; e = e->NextSiblingElement()) {
      if (std::string(e->Name()) != "parameter") {
        fail(e, "unknown element <" + std::string(e->Name()) + "> in <parameters>" +
                    did_you_mean(e->Name(), {"parameter"}));
      }
      check_attributes(e, {"name", "value"});
      d.parameters.push_back({required(e, "name"), required(e, "value"), where(e)});
    }
  }

  void simulation(const XMLElement* e, DiagramDefinition& d) {
    check_attributes(
        e, {"start", "stop", "solver", "step", "rtol", "atol", "max_step", "initial_step",
            "zero_crossings", "algebraic_loops", "algebraic_tolerance", "algebraic_iterations"});
    no_children(e);
    SimulationDefinition& s = d.simulation;
    s.start = optional(e, "start");
    s.stop = optional(e, "stop");
    s.solver = optional(e, "solver");
    s.step = optional(e, "step");
    s.rtol = optional(e, "rtol");
    s.atol = optional(e, "atol");
    s.max_step = optional(e, "max_step");
    s.initial_step = optional(e, "initial_step");
    s.zero_crossings = optional(e, "zero_crossings");
    s.algebraic_loops = optional(e, "algebraic_loops");
    s.algebraic_tolerance = optional(e, "algebraic_tolerance");
    s.algebraic_iterations = optional(e, "algebraic_iterations");
    s.where = where(e);
  }

  // <block> and <connect> are most of a large diagram: their attributes are read in one
  // pass. Returns the values of the required attributes `first` and `second`; every other
  // attribute goes to other(name, value).
  template <typename Other>
  std::pair<std::string, std::string> read_pair(const XMLElement* e, const char* first,
                                                const char* second, Other other) const {
    const char* values[2] = {nullptr, nullptr};
    for (const XMLAttribute* a = e->FirstAttribute(); a; a = a->Next()) {
      const std::string_view attribute = a->Name();
      if (attribute == first) {
        values[0] = a->Value();
      } else if (attribute == second) {
        values[1] = a->Value();
      } else {
        other(attribute, a->Value());
      }
    }
    return {required(e, first, values[0]), required(e, second, values[1])};
  }

  void block(const XMLElement* e, DiagramDefinition& d) {
    no_children(e);
    BlockDefinition b;
    std::tie(b.type, b.name) =
        read_pair(e, "type", "name", [&](std::string_view attribute, const char* value) {
          b.parameters.emplace_back(attribute, value);
        });
    b.where = where(e);
    b.parameter_lines = attribute_lines(e, b.parameters);
    d.blocks.push_back(std::move(b));
  }

  // The lines of a block element's `parameters` (its attributes but type and name), where it
  // spans several lines; empty when it does not. The parser gives an element's line only,
  // so the text is read again, lexed as markup (comments, CDATA, processing instructions,
  // tags with their quoted values) by a cursor (scanned_, at line scanned_line_) that blocks,
  // coming in the order written, move forward through the text once.
  std::vector<int> attribute_lines(
      const XMLElement* e, const std::vector<std::pair<std::string, std::string>>& parameters) {
    const int line = e->GetLineNum();
    if (line < scanned_line_) scanned_ = 0, scanned_line_ = 1;
    const std::string_view text = text_;
    auto advance_to = [&](std::size_t to) {
      for (; scanned_ < to && scanned_ < text.size(); ++scanned_) {
        scanned_line_ += text[scanned_] == '\n';
      }
    };
    // Past `what` (the end of a comment, ...) from scanned_; false at the text's end.
    auto skip_past = [&](std::string_view what) {
      const std::size_t end = text.find(what, scanned_);
      if (end == std::string_view::npos) return false;
      advance_to(end + what.size());
      return true;
    };
    // To the element's start: "<block" at its line, outside any comment or other markup.
    for (;;) {
      const std::size_t at = text.find('<', scanned_);
      if (at == std::string_view::npos) return {};
      advance_to(at);
      const std::string_view rest = text.substr(at);
      if (rest.starts_with("<!--")) {
        if (!skip_past("-->")) return {};
      } else if (rest.starts_with("<![CDATA[")) {
        if (!skip_past("]]>")) return {};
      } else if (rest.starts_with("<?")) {
        if (!skip_past("?>")) return {};
      } else if (rest.starts_with("<!")) {
        if (!skip_past(">")) return {};
      } else if (scanned_line_ == line && rest.starts_with("<block") && rest.size() > 6 &&
                 std::isspace(static_cast<unsigned char>(rest[6]))) {
        advance_to(at + 6);
        break;
      } else if (scanned_line_ > line) {
        return {};  // passed it: read otherwise than the parser did
      } else {
        // Another tag: to its end, past the quoted values (which may hold '>').
        std::size_t p = at + 1;
        while (p < text.size() && text[p] != '>') {
          if (text[p] == '"' || text[p] == '\'') {
            p = text.find(text[p], p + 1);
            if (p == std::string_view::npos) return {};
          }
          ++p;
        }
        advance_to(p + 1);
      }
    }
    // Its attributes, NAME = "VALUE" or 'VALUE', in order, to its end.
    std::vector<int> lines;
    bool spans = false;
    const int first = scanned_line_;
    for (;;) {
      while (scanned_ < text.size() && std::isspace(static_cast<unsigned char>(text[scanned_]))) {
        advance_to(scanned_ + 1);
      }
      if (scanned_ >= text.size() || text[scanned_] == '/' || text[scanned_] == '>') break;
      const std::size_t name_end = text.find_first_of("= \t\r\n", scanned_);
      if (name_end == std::string_view::npos) return {};
      const std::string_view name = text.substr(scanned_, name_end - scanned_);
      const int name_line = scanned_line_;
      const std::size_t quote = text.find_first_of("\"'", name_end);
      if (quote == std::string_view::npos) return {};
      const std::size_t close = text.find(text[quote], quote + 1);
      if (close == std::string_view::npos) return {};
      advance_to(close + 1);
      spans |= name_line != first;
      if (name != "type" && name != "name") lines.push_back(name_line);
    }
    // Read as the parser read it, or not at all.
    if (!spans || lines.size() != parameters.size()) return {};
    return lines;
  }

  void connection(const XMLElement* e, DiagramDefinition& d) {
    auto [from, to] = read_pair(e, "from", "to", [&](std::string_view, const char*) {
      check_attributes(e, {"from", "to"});  // names the unknown attribute
    });
    d.connections.push_back({std::move(from), std::move(to), where(e)});
  }

  void no_children(const XMLElement* e) const {
    if (const XMLElement* child = e->FirstChildElement()) {
      fail(child,
           "unexpected element <" + std::string(child->Name()) + "> inside <" + e->Name() + ">");
    }
  }

  std::string file_;
  std::string_view text_;
  std::size_t scanned_ = 0;  // attribute_lines' cursor: an offset in text_, and its line
  int scanned_line_ = 1;
};

}  // namespace

DiagramDefinition load_diagram_text(const std::string& text, const std::string& file_name) {
  if (text.size() > kMaxDiagramBytes) {
    throw DiagramError({file_name, 0}, "the diagram is larger than " +
                                           std::to_string(kMaxDiagramBytes >> 20) + " MiB");
  }
  return Loader(file_name).load(text);
}

DiagramDefinition load_diagram_file(const std::string& path) {
  const auto too_large = [&] {
    return DiagramError({path, 0}, "the diagram file is larger than " +
                                       std::to_string(kMaxDiagramBytes >> 20) + " MiB");
  };
  std::error_code ec;
  if (std::filesystem::is_regular_file(path, ec) &&
      std::filesystem::file_size(path, ec) > kMaxDiagramBytes) {
    throw too_large();
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DiagramError({path, 0}, "cannot open the diagram file");
  // Read in large pieces straight into the string (a stream copy costs twice as much).
  std::string text;
  char piece[1 << 16];
  while (in.read(piece, sizeof piece) || in.gcount() > 0) {
    text.append(piece, static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxDiagramBytes) throw too_large();  // a pipe, or a growing file
  }
  return load_diagram_text(text, path);
}

}  // namespace blockflow
