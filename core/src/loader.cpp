// XML diagram format 1 -> DiagramDefinition. Read as a stream of elements (expat, one
// callback per start and end tag): a 300 000-block diagram never exists as a document tree
// beside its definition. expat stays inside this file.
#include <algorithm>
#include <cctype>
#include <charconv>
#include <deque>
#include <exception>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <tuple>
#include <utility>
#include <vector>

#include <expat.h>

#include "blockflow/diagram.h"
#include "blockflow/parameters.h"
#include "blockflow/registry.h"
#include "blockflow/text.h"
#include "prefault.h"

namespace blockflow {
namespace {

// kMaxDiagramBytes (parameters.h) caps the file: a block's data files share it.
// Elements nest no deeper than this (subsystems, themselves capped at 32 when flattened,
// are most of the depth), so that a hostile file cannot grow the reader's stack of frames.
constexpr std::size_t kMaxElementDepth = 256;
// The shortest <block> or <connect> there can be (`<block type="X" name="y"/>`): the
// count of either is at most the text's size over this.
constexpr std::size_t kShortestElement = 26;
// expat takes a text's size as an int, and doubles its buffer as it grows.
static_assert(kMaxDiagramBytes < std::numeric_limits<int>::max() / 2);

// An attribute as its start tag's text has it: the value before expat read it, and the
// line its name is on.
struct WrittenAttribute {
  std::string_view name;
  std::string_view value;
  int line;
};

// A start tag as expat reports it.
struct Element {
  std::string_view name;
  const XML_Char** attributes;  // name, value, name, value, ..., null; in the order written
  int line;                     // of its '<'
  std::size_t offset;           // of its '<' in the text
  std::size_t length;           // of its start tag, in bytes
};

class Loader {
 public:
  explicit Loader(const std::string& file)
      : file_(file), parser_(XML_ParserCreate(nullptr)) {  // the encoding the text declares
    if (parser_ == nullptr) throw std::bad_alloc();
    XML_SetUserData(parser_, this);
    XML_SetElementHandler(parser_, &callback<&Loader::start>, &callback<&Loader::end>);
    XML_SetStartDoctypeDeclHandler(parser_, &callback<&Loader::doctype>);
  }
  ~Loader() { XML_ParserFree(parser_); }
  Loader(const Loader&) = delete;
  Loader& operator=(const Loader&) = delete;

  DiagramDefinition load(std::string_view text) {
    if (text.empty()) return parse("", 0);
    void* buffer = XML_GetBuffer(parser_, static_cast<int>(text.size()));
    if (buffer == nullptr) malformed();  // expat's verdict: out of memory
    std::copy(text.begin(), text.end(), static_cast<char*>(buffer));
    return parse(static_cast<const char*>(buffer), text.size());
  }

  // A regular file of `size` bytes, read straight into the parser's buffer (XML_Parse would
  // copy it there again: tens of MB for a generated diagram). None if it is no longer that
  // size (it grows, or shrank): the caller reads it as it comes.
  std::optional<DiagramDefinition> load(std::ifstream& in, std::size_t size) {
    // One byte more than the file's, to see that it ends there.
    char* buffer = static_cast<char*>(XML_GetBuffer(parser_, static_cast<int>(size + 1)));
    if (buffer == nullptr) malformed();
    in.read(buffer, static_cast<std::streamsize>(size + 1));
    if (static_cast<std::size_t>(in.gcount()) != size) return std::nullopt;
    return parse(buffer, size);
  }

 private:
  DiagramDefinition parse(const char* text, std::size_t size) {
    text_ = std::string_view(text, size);
    // In one call: expat 2.5, given pieces, scans a token that spans them again from its
    // start at each (a long comment or value would take quadratic time). (It gives no
    // buffer of 0 bytes, and parses none without one.)
    const XML_Status status = size == 0
                                  ? XML_Parse(parser_, text, 0, XML_TRUE)
                                  : XML_ParseBuffer(parser_, static_cast<int>(size), XML_TRUE);
    if (status != XML_STATUS_OK) {
      if (fault_) std::rethrow_exception(fault_);
      malformed();
    }
    return std::move(diagram_);
  }

  // What an element may hold: which of its children are read, and where they go.
  struct Frame {
    enum class Kind { kContents, kFileSubsystem, kParameters, kFigure, kBlock, kLeaf };
    Kind kind = Kind::kLeaf;
    std::string name;  // the element's
    int line = 0;
    DiagramDefinition* diagram = nullptr;  // kContents, kParameters: where children go
    bool is_diagram = false;               // kContents: the top level (not a subsystem)
    bool seen_simulation = false;
    // Held apart: a frame is pushed and popped for each of 10^5 elements, nearly all leaves.
    std::unique_ptr<SubsystemDefinition> subsystem;  // added to its parent at its end
    std::shared_ptr<DiagramDefinition> body;         // an inline subsystem's contents
    std::unique_ptr<FigureDefinition> figure;
  };

  // expat's callbacks are C: no exception may cross them. A fault is kept, the parse
  // stopped, and the fault thrown again once XML_Parse has returned.
  template <auto Handler, typename... Args>
  static void XMLCALL callback(void* data, Args... args) {
    auto* self = static_cast<Loader*>(data);
    if (self->fault_) return;
    try {
      (self->*Handler)(args...);
    } catch (...) {
      self->fault_ = std::current_exception();
      XML_StopParser(self->parser_, XML_FALSE);
    }
  }

  [[noreturn]] void fail(int line, const std::string& message) const {
    throw DiagramError({file_, line}, message);
  }
  [[noreturn]] void fail(const Element& e, const std::string& message) const {
    fail(e.line, message);
  }
  SourceLocation where(const Element& e) const { return {file_, e.line}; }

  // The parser's own verdict, at the line it stopped on; a tag closed out of turn also
  // names the element left open.
  [[noreturn]] void malformed() const {
    const XML_Error code = XML_GetErrorCode(parser_);
    std::string message = "malformed XML: " + std::string(XML_ErrorString(code));
    if (code == XML_ERROR_TAG_MISMATCH && !stack_.empty()) {
      message += "; <" + stack_.back().name + "> of line " + std::to_string(stack_.back().line) +
                 " is not closed";
    }
    // What a hand-written file most often has there, and tinyxml2 once let pass.
    const auto at = static_cast<std::size_t>(XML_GetCurrentByteIndex(parser_));
    if (code == XML_ERROR_INVALID_TOKEN && at < text_.size()) {
      const unsigned char c = static_cast<unsigned char>(text_[at]);
      if (c == '<' && inside_value(at)) {
        message += " ('<' in an attribute's value is written &lt;)";
      } else if (const std::size_t amp = text_.rfind('&', at);
                 amp != std::string_view::npos && at - amp < 32 && text_.find(';', amp) > at) {
        message += " ('&' is written &amp;)";
      } else if (c >= 0x80) {
        message +=
            " (the text is not UTF-8: declare its encoding, as in <?xml version=\"1.0\" "
            "encoding=\"ISO-8859-1\"?>)";
      }
    }
    fail(std::max(1, static_cast<int>(XML_GetCurrentLineNumber(parser_))), message);
  }

  // Whether offset `at` is inside a quoted value of a tag: past the tag's '<', after an odd
  // number of its quotes.
  bool inside_value(std::size_t at) const {
    const std::size_t open = text_.rfind('<', at == 0 ? 0 : at - 1);
    if (open == std::string_view::npos || at == 0) return false;
    const std::size_t close = text_.rfind('>', at - 1);
    if (close != std::string_view::npos && close > open) return false;
    char quote = 0;
    for (std::size_t i = open; i < at; ++i) {
      if (quote == 0 && (text_[i] == '"' || text_[i] == '\'')) {
        quote = text_[i];
      } else if (text_[i] == quote) {
        quote = 0;
      }
    }
    return quote != 0;
  }

  void doctype(const XML_Char*, const XML_Char*, const XML_Char*, int) {
    fail(static_cast<int>(XML_GetCurrentLineNumber(parser_)),
         "a diagram has no <!DOCTYPE>: its entities are not read");
  }

  void start(const XML_Char* name, const XML_Char** attributes) {
    Element e{name, attributes, static_cast<int>(XML_GetCurrentLineNumber(parser_)),
              static_cast<std::size_t>(XML_GetCurrentByteIndex(parser_)),
              static_cast<std::size_t>(XML_GetCurrentByteCount(parser_))};
    // A tag with a tab or line end is read again as written: for its values' white space
    // and its attributes' lines.
    written_.clear();
    if (e.offset < text_.size() && spans_lines(text_.substr(e.offset, e.length))) {
      written_ = written_attributes(e);
    }
    e.attributes = with_white_space_kept(e);
    if (stack_.size() >= kMaxElementDepth) {
      fail(e, "elements nested deeper than " + std::to_string(kMaxElementDepth));
    }
    if (stack_.empty()) return root(e);
    Frame& parent = stack_.back();
    switch (parent.kind) {
      case Frame::Kind::kContents:
        return contents(e, parent);
      case Frame::Kind::kFileSubsystem:
        if (e.name != "set") {
          fail(e, "a <subsystem> read from a file holds only <set> elements, not <" +
                      std::string(e.name) + ">");
        }
        return set(e, *parent.subsystem);
      case Frame::Kind::kParameters:
        if (e.name != "parameter") {
          fail(e, "unknown element <" + std::string(e.name) + "> in <parameters>" +
                      did_you_mean(e.name, {"parameter"}));
        }
        check_attributes(e, {"name", "value"});
        parent.diagram->parameters.push_back({required(e, "name"), required(e, "value"), where(e)});
        return leaf(e);
      case Frame::Kind::kFigure:
        return plot(e, *parent.figure);
      case Frame::Kind::kBlock:
        if (e.name != "set") {
          fail(e, "a <block> holds only <set> elements, not <" + std::string(e.name) + ">");
        }
        check_attributes(e, {"name", "value"});
        parent.diagram->blocks.back().sets.push_back(
            {required(e, "name"), required(e, "value"), where(e)});
        return leaf(e);
      case Frame::Kind::kLeaf:
        fail(e, "unexpected element <" + std::string(e.name) + "> inside <" + parent.name + ">");
    }
  }

  void end(const XML_Char*) {
    Frame frame = std::move(stack_.back());
    stack_.pop_back();
    if (frame.subsystem) {
      frame.subsystem->body = std::move(frame.body);
      stack_.back().diagram->subsystems.push_back(std::move(*frame.subsystem));
    } else if (frame.figure) {
      if (frame.figure->plots.empty()) {
        fail(frame.line, "<figure> '" + frame.figure->name + "' has no <plot>");
      }
      stack_.back().diagram->figures.push_back(std::move(*frame.figure));
    }
  }

  void push(const Element& e, Frame::Kind kind, DiagramDefinition* diagram = nullptr) {
    Frame frame;
    frame.kind = kind;
    frame.name = e.name;
    frame.line = e.line;
    frame.diagram = diagram;
    stack_.push_back(std::move(frame));
  }
  void leaf(const Element& e) { push(e, Frame::Kind::kLeaf); }

  // Every attribute of `e` must be one of `allowed`.
  // A list, not a vector: it is checked for every element of a diagram of 10^5 blocks.
  void check_attributes(const Element& e, std::initializer_list<std::string_view> allowed) const {
    for (const XML_Char** a = e.attributes; *a; a += 2) {
      const std::string_view name = a[0];
      if (std::find(allowed.begin(), allowed.end(), name) != allowed.end()) continue;
      fail(e, "unknown attribute '" + std::string(name) + "' of <" + std::string(e.name) + ">" +
                  did_you_mean(name, std::vector<std::string>(allowed.begin(), allowed.end())));
    }
  }

  static const char* attribute(const Element& e, std::string_view name) {
    for (const XML_Char** a = e.attributes; *a; a += 2) {
      if (name == a[0]) return a[1];
    }
    return nullptr;
  }

  std::string required(const Element& e, const char* name) const {
    return required(e, name, attribute(e, name));
  }
  // `value`: the attribute's, found by the caller (null when absent).
  std::string required(const Element& e, const char* name, const char* value) const {
    if (value == nullptr) {
      fail(e, "<" + std::string(e.name) + "> needs the attribute '" + name + "'");
    }
    if (*value == '\0') {
      fail(e, "attribute '" + std::string(name) + "' of <" + std::string(e.name) + "> is empty");
    }
    return value;
  }

  static std::optional<std::string> optional(const Element& e, const char* name) {
    const char* value = attribute(e, name);
    if (value == nullptr) return std::nullopt;
    return std::string(value);
  }

  void root(const Element& e) {
    if (e.name != "diagram") {
      fail(e, "the root element is <" + std::string(e.name) + ">; expected <diagram>");
    }
    check_attributes(e, {"name", "format"});
    diagram_.name = required(e, "name");
    diagram_.where = where(e);
    if (auto format = optional(e, "format"); format && *format != "1") {
      fail(e, "unsupported diagram format '" + *format + "'; this blockflow reads format 1");
    }
    // Counted first: grown by doubling, the two largest arrays would be up to twice their
    // size. Over all the text (a subsystem's count too, and a comment's): a bound, itself
    // bounded by what the text could hold.
    const std::size_t most = text_.size() / kShortestElement;
    const auto [blocks, connections] = count_blocks_and_connections();
    diagram_.blocks.reserve(std::min(blocks, most));
    diagram_.connections.reserve(std::min(connections, most));
    push(e, Frame::Kind::kContents, &diagram_);
    stack_.back().is_diagram = true;
  }

  // How often "<block" and "<connect" occur in the text, in one pass over it.
  std::pair<std::size_t, std::size_t> count_blocks_and_connections() const {
    std::size_t blocks = 0;
    std::size_t connections = 0;
    for (std::size_t at = text_.find('<'); at != std::string_view::npos;
         at = text_.find('<', at + 1)) {
      const std::string_view tag = text_.substr(at + 1, 7);
      blocks += tag.starts_with("block");
      connections += tag.starts_with("connect");
    }
    return {blocks, connections};
  }

  // An element of a diagram or of an inline subsystem.
  void contents(const Element& e, Frame& parent) {
    DiagramDefinition& d = *parent.diagram;
    const std::string_view name = e.name;
    if (name == "block") {
      block(e, d);
    } else if (name == "connect") {
      connection(e, d);
    } else if (name == "requires") {
      check_attributes(e, {"plugin"});
      d.requirements.push_back({required(e, "plugin"), where(e)});
      leaf(e);
    } else if (name == "parameters") {
      check_attributes(e, {});
      push(e, Frame::Kind::kParameters, &d);
    } else if (name == "simulation" && parent.is_diagram) {
      if (parent.seen_simulation) fail(e, "a second <simulation> element");
      parent.seen_simulation = true;
      simulation(e, d);
    } else if (name == "subsystem") {
      subsystem(e);
    } else if (name == "inport" || name == "outport") {
      check_attributes(e, {"name"});
      (name == "inport" ? d.inports : d.outports).push_back({required(e, "name"), where(e)});
      leaf(e);
    } else if (name == "log") {
      check_attributes(e, {"signal", "name", "every"});
      d.logs.push_back({required(e, "signal"), optional(e, "name").value_or(""),
                        optional(e, "every").value_or(""), where(e)});
      leaf(e);
    } else if (name == "metric" && parent.is_diagram) {
      check_attributes(e, {"name", "signal", "reduce", "from", "to", "band", "target"});
      d.metrics.push_back({required(e, "name"), required(e, "signal"), required(e, "reduce"),
                           optional(e, "from").value_or(""), optional(e, "to").value_or(""),
                           optional(e, "band").value_or(""), optional(e, "target").value_or(""),
                           where(e)});
      leaf(e);
    } else if (name == "figure" && parent.is_diagram) {
      figure(e);
    } else if (name == "set" && parent.subsystem) {
      set(e, *parent.subsystem);
    } else {
      std::vector<std::string> elements = {"requires", "parameters", "block",   "subsystem",
                                           "inport",   "outport",    "connect", "log"};
      if (parent.is_diagram) elements.insert(elements.end(), {"simulation", "metric", "figure"});
      fail(e, "unknown element <" + std::string(name) + "> in <" + parent.name + ">" +
                  did_you_mean(name, elements));
    }
  }

  void figure(const Element& e) {
    check_attributes(e, {"name", "file", "title"});
    FigureDefinition f;
    f.name = required(e, "name");
    f.file = required(e, "file");
    f.title = optional(e, "title").value_or("");
    f.where = where(e);
    push(e, Frame::Kind::kFigure);
    stack_.back().figure = std::make_unique<FigureDefinition>(std::move(f));
  }

  void plot(const Element& e, FigureDefinition& f) {
    if (e.name != "plot") {
      fail(e, "unknown element <" + std::string(e.name) + "> in <figure>" +
                  did_you_mean(e.name, {"plot"}));
    }
    check_attributes(e, {"signals", "ylabel", "title", "yrange"});
    PlotDefinition plot;
    plot.signals = split_list(required(e, "signals"));
    if (plot.signals.empty()) fail(e, "attribute 'signals' of <plot> names no signal");
    plot.ylabel = optional(e, "ylabel").value_or("");
    plot.title = optional(e, "title").value_or("");
    if (auto range = optional(e, "yrange")) {
      plot.yrange = number_range(*range);
      if (!plot.yrange) {
        fail(e, "attribute 'yrange' of <plot> must be LO:HI with LO < HI, not '" + *range + "'");
      }
    }
    plot.where = where(e);
    f.plots.push_back(std::move(plot));
    leaf(e);
  }

  // "yd, y" -> {"yd", "y"}; empty names dropped.
  static std::vector<std::string> split_list(const std::string& text) {
    std::vector<std::string> items = split_trimmed(text, ',');
    std::erase(items, std::string());
    return items;
  }

  // A <subsystem>'s enable or trigger (docs/events.md), each fault naming it.
  void condition(const Element& e, SubsystemDefinition& s) const {
    const std::string of = "subsystem '" + s.name + "': ";
    auto nonempty = [&](const char* name) {
      std::optional<std::string> value = optional(e, name);
      if (value && value->empty())
        fail(e, "attribute '" + std::string(name) + "' of <subsystem> is empty");
      return value;
    };
    s.enable = nonempty("enable");
    s.trigger = nonempty("trigger");
    if (s.enable && s.trigger) {
      fail(e, of + "a subsystem is enabled or triggered, not both: put a triggered subsystem "
                   "inside the enabled one");
    }
    // A word of `choices`, or a fault saying which.
    auto word = [&](const char* name, const std::string& value,
                    const std::vector<std::string>& choices) {
      for (std::size_t i = 0; i < choices.size(); ++i) {
        if (value == choices[i]) return i;
      }
      std::string listed;
      for (std::size_t i = 0; i < choices.size(); ++i) {
        listed += (i == 0 ? "" : i + 1 == choices.size() ? " or " : ", ") + choices[i];
      }
      fail(e, of + name + " is " + listed + ", not '" + value + "'" + did_you_mean(value, choices));
    };
    // held or reset; only with an enable signal.
    auto held_or_reset = [&](const char* name, bool& reset) {
      const std::optional<std::string> value = optional(e, name);
      if (!value) return;
      if (!s.enable) {
        fail(e, of + name + " is for an enabled subsystem" +
                    (s.trigger ? ", not a triggered one" : ": give it enable=\"SIGNAL\""));
      }
      reset = word(name, *value, {"held", "reset"}) == 1;
    };
    held_or_reset("states_when_enabling", s.reset_states_when_enabling);
    held_or_reset("outputs_when_disabled", s.reset_outputs_when_disabled);
    if (const std::optional<std::string> edge = optional(e, "edge")) {
      if (!s.trigger) fail(e, of + "edge is for a triggered subsystem: give it trigger=\"SIGNAL\"");
      constexpr TriggerEdge kEdges[] = {TriggerEdge::kRising, TriggerEdge::kFalling,
                                        TriggerEdge::kEither};
      s.edge = kEdges[word("edge", *edge, {"rising", "falling", "either"})];
    }
  }

  // <subsystem>: its <set>s, and an inline one's contents, are its children.
  void subsystem(const Element& e) {
    check_attributes(e, {"name", "file", "enable", "states_when_enabling", "outputs_when_disabled",
                         "trigger", "edge"});
    SubsystemDefinition s;
    s.name = required(e, "name");
    s.where = where(e);
    if (auto file = optional(e, "file")) {
      if (file->empty()) fail(e, "attribute 'file' of <subsystem> is empty");
      s.file = *file;
    }
    condition(e, s);
    if (!s.file.empty()) {
      push(e, Frame::Kind::kFileSubsystem);
    } else {
      auto body = std::make_shared<DiagramDefinition>();
      body->name = s.name;
      body->where = s.where;
      push(e, Frame::Kind::kContents, body.get());
      stack_.back().body = std::move(body);
    }
    stack_.back().subsystem = std::make_unique<SubsystemDefinition>(std::move(s));
  }

  void set(const Element& e, SubsystemDefinition& s) {
    check_attributes(e, {"name", "value"});
    s.sets.push_back({required(e, "name"), required(e, "value"), where(e)});
    leaf(e);
  }

  void simulation(const Element& e, DiagramDefinition& d) {
    check_attributes(e,
                     {"start", "stop", "solver", "step", "rtol", "atol", "max_step", "initial_step",
                      "max_order", "zero_crossings", "algebraic_loops", "algebraic_tolerance",
                      "algebraic_iterations", "min_event_interval", "max_consecutive_events"});
    SimulationDefinition& s = d.simulation;
    s.start = optional(e, "start");
    s.stop = optional(e, "stop");
    s.solver = optional(e, "solver");
    s.step = optional(e, "step");
    s.rtol = optional(e, "rtol");
    s.atol = optional(e, "atol");
    s.max_step = optional(e, "max_step");
    s.initial_step = optional(e, "initial_step");
    s.max_order = optional(e, "max_order");
    s.zero_crossings = optional(e, "zero_crossings");
    s.algebraic_loops = optional(e, "algebraic_loops");
    s.algebraic_tolerance = optional(e, "algebraic_tolerance");
    s.algebraic_iterations = optional(e, "algebraic_iterations");
    s.min_event_interval = optional(e, "min_event_interval");
    s.max_consecutive_events = optional(e, "max_consecutive_events");
    s.where = where(e);
    leaf(e);
  }

  // <block> and <connect> are most of a large diagram: their attributes are read in one
  // pass. Returns the values of the required attributes `first` and `second`; every other
  // attribute goes to other(name, value).
  template <typename Other>
  std::pair<std::string, std::string> read_pair(const Element& e, const char* first,
                                                const char* second, Other other) const {
    const char* values[2] = {nullptr, nullptr};
    for (const XML_Char** a = e.attributes; *a; a += 2) {
      const std::string_view name = a[0];
      if (name == first) {
        values[0] = a[1];
      } else if (name == second) {
        values[1] = a[1];
      } else {
        other(name, a[1]);
      }
    }
    return {required(e, first, values[0]), required(e, second, values[1])};
  }

  void block(const Element& e, DiagramDefinition& d) {
    BlockDefinition b;
    std::tie(b.type, b.name) = read_pair(
        e, "type", "name",
        [&](std::string_view name, const char* value) { b.parameters.emplace_back(name, value); });
    b.where = where(e);
    b.parameter_lines = attribute_lines(e, b.parameters.size());
    d.blocks.push_back(std::move(b));
    if (&d == &diagram_) blocks_ahead_.added();
    push(e, Frame::Kind::kBlock, &d);  // its <set> children, if any
  }

  // expat turns each tab and line end in an attribute's value into a space (XML 1.0 §3.3.3,
  // attribute-value normalisation), but a matrix literal's rows may end at line ends, as in
  // MATLAB (docs/diagram-format.md). A value written with them is taken as written (written_),
  // what expat made of each reference (&amp;, &#10;) kept. The attributes of `e`, those
  // values restored (in values_, pointed to by attributes_); expat's own when there are none,
  // or when the text does not read as expat read it (another encoding).
  const XML_Char** with_white_space_kept(const Element& e) {
    if (written_.empty()) return e.attributes;
    attributes_.clear();
    values_.clear();
    bool restored = false;
    std::size_t k = 0;
    for (const XML_Char** a = e.attributes; *a; a += 2, ++k) {
      if (k >= written_.size()) return e.attributes;
      attributes_.push_back(a[0]);
      attributes_.push_back(a[1]);
      const std::string_view raw = written_[k].value;
      if (raw.find_first_of("\t\n\r") == std::string_view::npos) continue;
      std::optional<std::string> kept = white_space_kept(raw, a[1]);
      if (!kept) return e.attributes;
      attributes_.back() = values_.emplace_back(std::move(*kept)).c_str();
      restored = true;
    }
    if (!restored || k != written_.size()) return e.attributes;
    attributes_.push_back(nullptr);
    return attributes_.data();
  }

  // Whether `tag` holds a tab or a line end. (Not find_first_of: it calls memchr once per
  // character, and every tag of a diagram of 10^5 blocks is looked at.)
  static bool spans_lines(std::string_view tag) {
    return std::any_of(tag.begin(), tag.end(),
                       [](char c) { return c == '\t' || c == '\n' || c == '\r'; });
  }

  // The attributes of `e` as its start tag's text has them, NAME = "VALUE" or 'VALUE', in
  // order (a value holds no quote of its own kind); none if the text does not read as a tag.
  std::vector<WrittenAttribute> written_attributes(const Element& e) const {
    if (e.offset >= text_.size() || text_[e.offset] != '<') return {};
    const std::string_view tag = text_.substr(e.offset, e.length);
    auto is_space = [](char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; };
    std::vector<WrittenAttribute> written;
    int line = e.line;
    for (std::size_t p = 1 + e.name.size();;) {
      for (; p < tag.size() && is_space(tag[p]); ++p) line += tag[p] == '\n';
      if (p >= tag.size() || tag[p] == '/' || tag[p] == '>') break;
      const std::size_t name_end = tag.find_first_of("= \t\r\n", p);
      const std::size_t quote = tag.find_first_of("\"'", name_end);
      if (quote == std::string_view::npos) return {};
      const std::size_t close = tag.find(tag[quote], quote + 1);
      if (close == std::string_view::npos) return {};
      written.push_back(
          {tag.substr(p, name_end - p), tag.substr(quote + 1, close - quote - 1), line});
      line += static_cast<int>(std::count(tag.begin() + p, tag.begin() + close, '\n'));
      p = close + 1;
    }
    return written;
  }

  // `raw` as written, with what expat made of it (`read`): its tabs and line ends back (a
  // "\r\n" or lone '\r' as '\n', as tinyxml2 read them); none if the two do not match.
  static std::optional<std::string> white_space_kept(std::string_view raw, std::string_view read) {
    std::string kept;
    std::size_t r = 0;  // in `read`
    for (std::size_t i = 0; i < raw.size(); ++i) {
      const char c = raw[i];
      if (c == '&') {
        const std::size_t end = raw.find(';', i);
        if (end == std::string_view::npos) return std::nullopt;
        const std::size_t n = reference_length(raw.substr(i + 1, end - i - 1));
        if (n == 0 || r + n > read.size()) return std::nullopt;
        kept.append(read.substr(r, n));
        r += n;
        i = end;
        continue;
      }
      if (r >= read.size()) return std::nullopt;
      if (c == '\t' || c == '\n' || c == '\r') {
        if (read[r] != ' ') return std::nullopt;
        kept += c == '\t' ? '\t' : '\n';
        if (c == '\r' && i + 1 < raw.size() && raw[i + 1] == '\n') ++i;
      } else {
        if (read[r] != c) return std::nullopt;
        kept += c;
      }
      ++r;
    }
    if (r != read.size()) return std::nullopt;
    return kept;
  }

  // The bytes (UTF-8) a reference "&NAME;" stands for, NAME given: 0 if it is none.
  static std::size_t reference_length(std::string_view name) {
    if (name == "amp" || name == "lt" || name == "gt" || name == "quot" || name == "apos") {
      return 1;
    }
    if (name.size() < 2 || name[0] != '#') return 0;
    const bool hex = name[1] == 'x';
    const std::string_view digits = name.substr(hex ? 2 : 1);
    unsigned long code = 0;
    const auto [end, ec] =
        std::from_chars(digits.data(), digits.data() + digits.size(), code, hex ? 16 : 10);
    if (ec != std::errc() || end != digits.data() + digits.size()) return 0;
    return code < 0x80 ? 1 : code < 0x800 ? 2 : code < 0x10000 ? 3 : 4;
  }

  // The lines of a block's `parameter_count` parameters (its attributes but type and name),
  // where its start tag spans several lines; empty when it does not. expat gives the tag's
  // line only: they are the lines of the attributes as written (written_).
  std::vector<int> attribute_lines(const Element& e, std::size_t parameter_count) const {
    std::vector<int> lines;
    bool spans = false;
    for (const WrittenAttribute& a : written_) {
      spans |= a.line != e.line;
      if (a.name != "type" && a.name != "name") lines.push_back(a.line);
    }
    // Read as the parser read it, or not at all.
    if (!spans || lines.size() != parameter_count) return {};
    return lines;
  }

  void connection(const Element& e, DiagramDefinition& d) {
    auto [from, to] = read_pair(e, "from", "to", [&](std::string_view, const char*) {
      check_attributes(e, {"from", "to"});  // names the unknown attribute
    });
    d.connections.push_back({std::move(from), std::move(to), where(e)});
    if (&d == &diagram_) connections_ahead_.added();
    leaf(e);
  }

  FileName file_;  // named once: every element's location holds it
  std::string_view text_;
  XML_Parser parser_ = nullptr;
  std::exception_ptr fault_;  // thrown in a callback, thrown again past the parser
  DiagramDefinition diagram_;
  // The top level's arrays, reserved from a count of the text's tags (see root()).
  detail::PresentAhead<BlockDefinition> blocks_ahead_{diagram_.blocks};
  detail::PresentAhead<ConnectionDefinition> connections_ahead_{diagram_.connections};
  std::vector<Frame> stack_;               // the open elements, the root first
  std::vector<WrittenAttribute> written_;  // the current element's, when read again
  // The current element's attributes when white space in a value was restored.
  std::vector<const XML_Char*> attributes_;
  std::deque<std::string> values_;  // a deque: pointers to its strings stay valid as it grows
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
  std::uintmax_t size = 0;
  bool sized = false;  // a regular file, of `size` bytes
  if (std::filesystem::is_regular_file(path, ec)) {
    size = std::filesystem::file_size(path, ec);
    sized = !ec;
    if (sized && size > kMaxDiagramBytes) throw too_large();
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DiagramError({path, 0}, "cannot open the diagram file");
  if (sized) {
    if (auto diagram = Loader(path).load(in, static_cast<std::size_t>(size))) {
      return std::move(*diagram);
    }
    in.clear();
    in.seekg(0);
  }
  // A pipe, or a file that changed size: read in large pieces straight into the string (a
  // stream copy costs twice as much).
  std::string text;
  char piece[1 << 16];
  while (in.read(piece, sizeof piece) || in.gcount() > 0) {
    text.append(piece, static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxDiagramBytes) throw too_large();  // a pipe, or a growing file
  }
  return load_diagram_text(text, path);
}

}  // namespace blockflow
