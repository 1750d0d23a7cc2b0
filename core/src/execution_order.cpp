// The direct-feedthrough graph: Boost.Graph stays inside this file.
#include <algorithm>
#include <iterator>

#include <boost/graph/compressed_sparse_row_graph.hpp>
#include <boost/graph/strong_components.hpp>
#include <boost/graph/topological_sort.hpp>

#include "blockflow/compiler.h"
#include "lists.h"

namespace blockflow {
namespace {

// In compressed rows (an array of edges and one offset per vertex): a graph of 10^5 blocks
// as lists per vertex would be an allocation each. `edges` as (source, target), each
// vertex's out-edges in the order given, which sets the order its searches take.
using Graph = boost::compressed_sparse_row_graph<boost::directedS>;
Graph graph_of(std::vector<std::pair<int, int>> edges, int vertex_count) {
  std::stable_sort(edges.begin(), edges.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  return Graph(boost::edges_are_sorted, edges.begin(), edges.end(),
               static_cast<std::size_t>(vertex_count));
}

}  // namespace

ExecutionOrder sort_by_feedthrough(int block_count, const std::vector<std::pair<int, int>>& edges) {
  // Each edge reversed, from reader to driver: its loops are the same, and searching it
  // gives the order wanted below.
  std::vector<std::pair<int, int>> reversed;
  reversed.reserve(edges.size());
  for (const auto& [from, to] : edges) reversed.emplace_back(to, from);
  const Graph graph = graph_of(std::move(reversed), block_count);

  ExecutionOrder result;

  // Loops: strongly connected components of more than one block, or a block feeding itself.
  const std::size_t n = static_cast<std::size_t>(block_count);
  std::vector<int> component(n);
  const int count = boost::strong_components(
      graph, boost::make_iterator_property_map(component.begin(), get(boost::vertex_index, graph)));
  // Each component's blocks, in index order.
  std::vector<std::pair<int, int>> component_of;
  component_of.reserve(n);
  for (int b = 0; b < block_count; ++b) component_of.emplace_back(component[b], b);
  const detail::Lists members =
      detail::Lists::grouped(static_cast<std::size_t>(count), component_of);
  std::vector<char> feeds_itself(static_cast<std::size_t>(count), 0);
  for (const auto& [from, to] : edges) {
    if (from == to) feeds_itself[component[from]] = 1;
  }
  for (int c = 0; c < count; ++c) {
    if (members[c].size() > 1 || feeds_itself[c]) {
      result.loops.emplace_back(members[c].begin(), members[c].end());
    }
  }
  std::sort(result.loops.begin(), result.loops.end());
  result.order.reserve(n);
  if (!result.loops.empty()) {
    // Each loop as one vertex: the graph of the components has no cycle, and its order,
    // each component's blocks in index order, puts a loop's blocks side by side, after
    // what they read from outside it.
    std::vector<std::pair<int, int>> between;
    for (const auto& [from, to] : edges) {
      if (component[from] != component[to]) between.emplace_back(component[to], component[from]);
    }
    const Graph condensed = graph_of(std::move(between), count);
    std::vector<int> components;
    components.reserve(static_cast<std::size_t>(count));
    boost::topological_sort(condensed, std::back_inserter(components));
    for (int c : components) {
      result.order.insert(result.order.end(), members[c].begin(), members[c].end());
    }
    return result;
  }

  // topological_sort emits vertices in reverse topological order, searching from them in
  // index order. On the reversed graph that is each block right after the blocks it reads
  // with feedthrough, in declaration order otherwise: a run's passes then walk the blocks,
  // their ports and their signals forwards (on the drivers-to-readers graph, a chain came
  // out backwards).
  boost::topological_sort(graph, std::back_inserter(result.order));
  return result;
}

}  // namespace blockflow
