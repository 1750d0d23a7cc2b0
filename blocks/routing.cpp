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
  int total = 0;
  for (int w : in) {
    if (w == kInheritedWidth) return;  // known only once every input is
    total += w;
  }
  out[0] = total;
}

void Mux::output(Context& c) const {
  double* y = c.output(0).data();
  const int n = static_cast<int>(inputs().size());
  for (int p = 0; p < n; ++p) {
    const auto u = c.input(p);
    for (Eigen::Index i = 0; i < u.size(); ++i) *y++ = u[i];
  }
}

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
}

}  // namespace blockflow::blocks
