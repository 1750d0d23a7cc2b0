#include "routing.h"

#include <cmath>

#include "blockflow/error.h"

namespace blockflow::blocks {

Mux::Mux(int inputs) {
  for (int i = 0; i < inputs; ++i) declare_input(std::to_string(i + 1));
  declare_output("y");
  declare_sample_time(SampleTime::inherited());
}

void Mux::infer_output_widths(std::span<const int> in, std::span<int> out) const {
  std::int64_t total = 0;
  for (int w : in) {
    if (w == kInheritedWidth) return;  // known only once every input is
    total += w;
  }
  if (total > kMaxWidth)
    throw BlockError("the inputs together are wider than " + std::to_string(kMaxWidth));
  out[0] = static_cast<int>(total);
}

void Mux::output(Context& c) const {
  double* y = c.output(0).data();
  const int n = static_cast<int>(inputs().size());
  for (int p = 0; p < n; ++p) {
    const auto u = c.input(p);
    for (Eigen::Index i = 0; i < u.size(); ++i) *y++ = u[i];
  }
}

bool Mux::jacobian(const Context& c, BlockJacobian& jacobian) const {
  int element = 0;
  for (int p = 0; p < static_cast<int>(inputs().size()); ++p) {
    for (int k = 0; k < c.input_width(p); ++k) jacobian.output_by_input(0, element++, p, k, 1);
  }
  return true;
}

Demux::Demux(int outputs, std::vector<int> widths) : widths_(std::move(widths)) {
  declare_input("u");
  const int n = widths_.empty() ? outputs : static_cast<int>(widths_.size());
  for (int i = 0; i < n; ++i) {
    declare_output(std::to_string(i + 1), widths_.empty() ? kInheritedWidth : widths_[i]);
  }
  declare_sample_time(SampleTime::inherited());
}

void Demux::infer_output_widths(std::span<const int> in, std::span<int> out) const {
  if (!widths_.empty() || in[0] == kInheritedWidth) return;
  const int n = static_cast<int>(out.size());
  for (int& w : out) w = in[0] % n == 0 ? in[0] / n : 1;  // configure() reports the rest
}

void Demux::configure(Configuration& config) {
  int total = 0;
  for (int i = 0; i < config.output_count(); ++i) total += config.output_width(i);
  if (total != config.input_width(0)) {
    throw BlockError("input 'u' has width " + std::to_string(config.input_width(0)) +
                     (widths_.empty() ? ", which does not split into " +
                                            std::to_string(config.output_count()) + " equal parts"
                                      : ", but the widths add up to " + std::to_string(total)));
  }
  config.set_supplies_jacobian();
}

void Demux::output(Context& c) const {
  const double* u = c.input(0).data();
  for (int p = 0; p < static_cast<int>(outputs().size()); ++p) {
    auto y = c.output(p);
    for (Eigen::Index i = 0; i < y.size(); ++i) y[i] = *u++;
  }
}

bool Demux::jacobian(const Context& c, BlockJacobian& jacobian) const {
  int element = 0;
  for (int p = 0; p < static_cast<int>(outputs().size()); ++p) {
    for (int r = 0; r < c.output_width(p); ++r) jacobian.output_by_input(p, r, 0, element++, 1);
  }
  return true;
}

Selector::Selector(std::vector<int> indices) : indices_(std::move(indices)) {
  if (indices_.empty()) throw BlockError("indices is empty; give at least one index");
  declare_input("u");
  declare_output("y", static_cast<int>(indices_.size()));
  declare_sample_time(SampleTime::inherited());
}

void Selector::configure(Configuration& config) {
  for (int i : indices_) {
    if (i >= config.input_width(0)) {
      throw BlockError("index " + std::to_string(i + 1) + " is past the end of input 'u' (width " +
                       std::to_string(config.input_width(0)) + ")");
    }
  }
  config.set_supplies_jacobian();
}

void Selector::output(Context& c) const {
  const auto u = c.input(0);
  auto y = c.output(0);
  for (std::size_t i = 0; i < indices_.size(); ++i)
    y[static_cast<Eigen::Index>(i)] = u[indices_[i]];
}

bool Selector::jacobian(const Context&, BlockJacobian& jacobian) const {
  for (std::size_t i = 0; i < indices_.size(); ++i) {
    jacobian.output_by_input(0, static_cast<int>(i), 0, indices_[i], 1);
  }
  return true;
}

Terminator::Terminator() {
  declare_input("u", kInheritedWidth, Feedthrough::kNone);
  declare_sample_time(SampleTime::inherited());
}

Ground::Ground(int width) {
  declare_output("y", width);
  declare_sample_time(SampleTime::constant());
}

namespace {

// Whole numbers >= 1 from a vector parameter, or BlockError.
std::vector<int> counts(const Eigen::VectorXd& v, const char* what) {
  std::vector<int> out;
  for (double x : v) {
    if (x != std::floor(x) || x < 1 || x > 1e9) {
      throw BlockError(std::string(what) + " must be whole numbers >= 1");
    }
    out.push_back(static_cast<int>(x));
  }
  return out;
}

}  // namespace

void register_routing_blocks(BlockRegistry& registry) {
  registry.add({"Mux",
                "concatenates its inputs into one vector",
                {{"inputs", ParameterKind::kScalar, "2", "number of inputs, >= 1"}},
                {{"1, 2, ...", "one per input, any widths"}},
                {{"y", "the inputs one after another; width = the sum of theirs"}},
                [](const ParameterValues& p) {
                  const double n = p.scalar("inputs");
                  if (n != std::floor(n) || n < 1 || n > 1e6) {
                    throw BlockError("inputs must be a whole number >= 1");
                  }
                  return std::make_unique<Mux>(static_cast<int>(n));
                }});
  registry.add({"Demux",
                "splits a vector into consecutive pieces",
                {{"outputs", ParameterKind::kScalar, "2", "number of equal pieces"},
                 {"widths", ParameterKind::kVector, "",
                  "the pieces' widths, e.g. \"2, 1\" "
                  "(instead of outputs)"}},
                {{"u", "any width"}},
                {{"1, 2, ...", "the pieces, in order"}},
                [](const ParameterValues& p) {
                  const std::vector<int> widths = counts(p.vector("widths"), "widths");
                  const std::vector<int> n = counts(p.vector("outputs"), "outputs");
                  return std::make_unique<Demux>(n[0], widths);
                }});
  registry.add({"Selector",
                "picks elements of a vector, by 1-based index",
                {{"indices", ParameterKind::kVector, std::nullopt, "1-based, e.g. \"3, 1\""}},
                {{"u", "any width"}},
                {{"y", "u at the indices; width = their count"}},
                [](const ParameterValues& p) {
                  std::vector<int> indices = counts(p.vector("indices"), "indices");
                  for (int& i : indices) --i;
                  return std::make_unique<Selector>(indices);
                }});
  registry.add({"Terminator",
                "ends a signal that nothing else reads (an output may also stay unconnected)",
                {},
                {{"u", "any width"}},
                {},
                [](const ParameterValues&) { return std::make_unique<Terminator>(); }});
  registry.add({"Ground",
                "a zero signal, for an input that must be driven",
                {{"width", ParameterKind::kScalar, "1", "its width, >= 1"}},
                {},
                {{"y", "zeros"}},
                [](const ParameterValues& p) {
                  return std::make_unique<Ground>(
                      counts(Eigen::VectorXd::Constant(1, p.scalar("width")), "width")[0]);
                }});
}

}  // namespace blockflow::blocks
