// Algebraic loops at compile time: the cycle a message names, and where a loop is cut so
// that Newton's method solves for the fewest signal elements (the run's side is in
// algebraic_loop_solver.h).
#pragma once

#include <functional>
#include <utility>
#include <vector>

namespace blockflow::detail {

// Output `from_port` of block `from` is read, at the same instant, by input `to_port` of
// block `to`: an edge of the direct-feedthrough graph.
struct FeedthroughEdge {
  int from = 0;
  int from_port = 0;
  int to = 0;
  int to_port = 0;
};

// A shortest cycle through the loop's first block (members[0]), as the edges it takes from
// there; `edges` may hold edges leaving the loop too.
std::vector<FeedthroughEdge> cycle_of(const std::vector<int>& members,
                                      const std::vector<FeedthroughEdge>& edges);

using OutputRef = std::pair<int, int>;  // (block, output port)

// The outputs whose values a loop's solver guesses, `forced` among them (algebraic
// outputs, sorted), the others chosen so that the fewest signal elements are guessed (ties:
// fewer outputs, then the earlier ones), sorted; and the order in which one pass over the
// loop's blocks then evaluates them.
struct LoopCut {
  std::vector<OutputRef> outputs;
  std::vector<int> order;
};
LoopCut cut_loop(const std::vector<int>& members, const std::vector<FeedthroughEdge>& edges,
                 const std::function<int(int block, int port)>& width,
                 const std::vector<OutputRef>& forced = {});

// Whether guessing `outputs` leaves no cycle among the members.
bool breaks_loop(const std::vector<int>& members, const std::vector<FeedthroughEdge>& edges,
                 const std::vector<OutputRef>& outputs);

}  // namespace blockflow::detail
