// The direct-feedthrough graph: Boost.Graph stays inside this file.
#include <algorithm>
#include <iterator>

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/strong_components.hpp>
#include <boost/graph/topological_sort.hpp>

#include "blockflow/compiler.h"

namespace blockflow {

ExecutionOrder sort_by_feedthrough(int block_count, const std::vector<std::pair<int, int>>& edges) {
  // Each edge reversed, from reader to driver: its loops are the same, and searching it
  // gives the order wanted below.
  using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::directedS>;
  Graph graph(static_cast<std::size_t>(block_count));
  for (const auto& [from, to] : edges) boost::add_edge(to, from, graph);

  ExecutionOrder result;

  // Loops: strongly connected components of more than one block, or a block feeding itself.
  std::vector<int> component(static_cast<std::size_t>(block_count));
  const int count = boost::strong_components(graph, component.data());
  std::vector<std::vector<int>> members(static_cast<std::size_t>(count));
  for (int b = 0; b < block_count; ++b) members[component[b]].push_back(b);
  for (const auto& [from, to] : edges) {
    if (from == to && members[component[from]].size() == 1) {
      members[component[from]].push_back(-1);  // mark the self-loop
    }
  }
  for (std::vector<int>& m : members) {
    if (m.size() > 1) {
      std::erase(m, -1);
      result.loops.push_back(m);
    }
  }
  std::sort(result.loops.begin(), result.loops.end());
  if (!result.loops.empty()) {
    // Each loop as one vertex: the graph of the components has no cycle, and its order,
    // each component's blocks in index order, puts a loop's blocks side by side, after
    // what they read from outside it.
    Graph condensed(static_cast<std::size_t>(count));
    for (const auto& [from, to] : edges) {
      if (component[from] != component[to]) {
        boost::add_edge(component[to], component[from], condensed);
      }
    }
    std::vector<int> components;
    components.reserve(static_cast<std::size_t>(count));
    boost::topological_sort(condensed, std::back_inserter(components));
    for (int c : components) {
      std::vector<int>& m = members[static_cast<std::size_t>(c)];
      std::erase(m, -1);
      result.order.insert(result.order.end(), m.begin(), m.end());
    }
    return result;
  }

  // topological_sort emits vertices in reverse topological order, searching from them in
  // index order. On the reversed graph that is each block right after the blocks it reads
  // with feedthrough, in declaration order otherwise: a run's passes then walk the blocks,
  // their ports and their signals forwards (on the drivers-to-readers graph, a chain came
  // out backwards).
  result.order.reserve(static_cast<std::size_t>(block_count));
  boost::topological_sort(graph, std::back_inserter(result.order));
  return result;
}

}  // namespace blockflow
