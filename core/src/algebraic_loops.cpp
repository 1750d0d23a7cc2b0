#include "algebraic_loops.h"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <deque>
#include <map>
#include <set>

namespace blockflow::detail {
namespace {

// The edges between members, with the members numbered 0..n-1 in `members` order.
struct LocalGraph {
  std::vector<int> members;
  std::map<int, int> local;  // block -> its number
  std::vector<FeedthroughEdge> edges;

  LocalGraph(const std::vector<int>& m, const std::vector<FeedthroughEdge>& all) : members(m) {
    for (std::size_t i = 0; i < members.size(); ++i) local[members[i]] = static_cast<int>(i);
    for (const FeedthroughEdge& e : all) {
      if (local.contains(e.from) && local.contains(e.to)) edges.push_back(e);
    }
  }
  int at(int block) const { return local.at(block); }
};

// The members in an order in which no edge kept runs backwards (the lowest-numbered ready
// block first, so that the order is the same on every machine), or empty if none exists.
std::vector<int> order_without(const LocalGraph& g, const std::vector<char>& cut_edge) {
  const std::size_t n = g.members.size();
  std::vector<int> pending(n, 0);
  std::vector<std::vector<int>> readers(n);
  for (std::size_t i = 0; i < g.edges.size(); ++i) {
    if (cut_edge[i]) continue;
    ++pending[static_cast<std::size_t>(g.at(g.edges[i].to))];
    readers[static_cast<std::size_t>(g.at(g.edges[i].from))].push_back(g.at(g.edges[i].to));
  }
  std::set<int> ready;
  for (std::size_t v = 0; v < n; ++v) {
    if (pending[v] == 0) ready.insert(static_cast<int>(v));
  }
  std::vector<int> order;
  while (!ready.empty()) {
    const int v = *ready.begin();
    ready.erase(ready.begin());
    order.push_back(g.members[static_cast<std::size_t>(v)]);
    for (int r : readers[static_cast<std::size_t>(v)]) {
      if (--pending[static_cast<std::size_t>(r)] == 0) ready.insert(r);
    }
  }
  if (order.size() != n) order.clear();
  return order;
}

}  // namespace

std::vector<FeedthroughEdge> cycle_of(const std::vector<int>& members,
                                      const std::vector<FeedthroughEdge>& edges) {
  const LocalGraph g(members, edges);
  const std::size_t n = g.members.size();
  std::vector<std::vector<std::size_t>> leaving(n);
  for (std::size_t i = 0; i < g.edges.size(); ++i) {
    leaving[static_cast<std::size_t>(g.at(g.edges[i].from))].push_back(i);
  }
  // Breadth first from the first member; the first edge back to it closes the cycle.
  std::vector<std::ptrdiff_t> reached_by(n, -1);  // the edge each vertex was reached by
  std::deque<int> queue{0};
  while (!queue.empty()) {
    const int v = queue.front();
    queue.pop_front();
    for (std::size_t i : leaving[static_cast<std::size_t>(v)]) {
      const int w = g.at(g.edges[i].to);
      if (w == 0) {
        std::vector<FeedthroughEdge> cycle{g.edges[i]};
        for (int u = v; u != 0; u = g.at(g.edges[static_cast<std::size_t>(reached_by[u])].from)) {
          cycle.push_back(
              g.edges[static_cast<std::size_t>(reached_by[static_cast<std::size_t>(u)])]);
        }
        std::reverse(cycle.begin(), cycle.end());
        return cycle;
      }
      if (reached_by[static_cast<std::size_t>(w)] < 0) {
        reached_by[static_cast<std::size_t>(w)] = static_cast<std::ptrdiff_t>(i);
        queue.push_back(w);
      }
    }
  }
  return {};
}

bool breaks_loop(const std::vector<int>& members, const std::vector<FeedthroughEdge>& edges,
                 const std::vector<OutputRef>& outputs) {
  const LocalGraph g(members, edges);
  std::vector<char> cut(g.edges.size(), 0);
  for (std::size_t i = 0; i < g.edges.size(); ++i) {
    const OutputRef from{g.edges[i].from, g.edges[i].from_port};
    cut[i] = std::find(outputs.begin(), outputs.end(), from) != outputs.end();
  }
  return !order_without(g, cut).empty();
}

LoopCut cut_loop(const std::vector<int>& members, const std::vector<FeedthroughEdge>& edges,
                 const std::function<int(int block, int port)>& width,
                 const std::vector<OutputRef>& forced) {
  const LocalGraph g(members, edges);
  // The outputs read inside the loop: the candidates, each with the edges it would cut.
  std::map<OutputRef, std::vector<std::size_t>> read;
  for (std::size_t i = 0; i < g.edges.size(); ++i) {
    read[{g.edges[i].from, g.edges[i].from_port}].push_back(i);
  }
  for (const OutputRef& output : forced) read.erase(output);  // guessed whatever the rest
  std::vector<std::size_t> edges_of_forced;
  for (std::size_t i = 0; i < g.edges.size(); ++i) {
    const OutputRef from{g.edges[i].from, g.edges[i].from_port};
    if (std::find(forced.begin(), forced.end(), from) != forced.end()) edges_of_forced.push_back(i);
  }
  const std::vector<std::pair<OutputRef, std::vector<std::size_t>>> candidates(read.begin(),
                                                                               read.end());
  auto cut_by = [&](const std::vector<std::size_t>& chosen) {
    std::vector<char> cut(g.edges.size(), 0);
    for (std::size_t e : edges_of_forced) cut[e] = 1;
    for (std::size_t c : chosen) {
      for (std::size_t e : candidates[c].second) cut[e] = 1;
    }
    return cut;
  };
  auto elements = [&](const std::vector<std::size_t>& chosen) {
    std::int64_t sum = 0;
    for (std::size_t c : chosen)
      sum += width(candidates[c].first.first, candidates[c].first.second);
    return sum;
  };

  std::vector<std::size_t> best;
  constexpr std::size_t kExhaustive = 16;  // 65 536 sets at most, each checked in O(edges)
  if (!forced.empty() && !order_without(g, cut_by({})).empty()) {
    // the forced outputs alone break it
  } else if (candidates.size() <= kExhaustive) {
    std::int64_t best_elements = -1;
    int best_count = 0;
    const std::uint32_t sets = std::uint32_t{1} << candidates.size();
    for (std::uint32_t set = 1; set < sets; ++set) {
      std::vector<std::size_t> chosen;
      for (std::size_t c = 0; c < candidates.size(); ++c) {
        if (set & (std::uint32_t{1} << c)) chosen.push_back(c);
      }
      const std::int64_t e = elements(chosen);
      const int count = std::popcount(set);
      const bool better = best_elements < 0 || e < best_elements ||
                          (e == best_elements && count < best_count) ||
                          (e == best_elements && count == best_count && chosen < best);
      if (better && !order_without(g, cut_by(chosen)).empty()) {
        best = chosen;
        best_elements = e;
        best_count = count;
      }
    }
  } else {
    // Too many to try every set: cut the narrowest outputs until no cycle is left, then
    // drop, widest first, each cut the others made needless.
    std::vector<std::size_t> by_width(candidates.size());
    for (std::size_t c = 0; c < by_width.size(); ++c) by_width[c] = c;
    auto width_of = [&](std::size_t c) {
      return width(candidates[c].first.first, candidates[c].first.second);
    };
    std::stable_sort(by_width.begin(), by_width.end(),
                     [&](std::size_t a, std::size_t b) { return width_of(a) < width_of(b); });
    for (std::size_t c : by_width) {
      if (!order_without(g, cut_by(best)).empty()) break;
      best.push_back(c);
    }
    for (std::size_t i = best.size(); i-- > 0;) {
      std::vector<std::size_t> without = best;
      without.erase(without.begin() + static_cast<std::ptrdiff_t>(i));
      if (!order_without(g, cut_by(without)).empty()) best = std::move(without);
    }
    std::sort(best.begin(), best.end());
  }
  LoopCut cut;
  cut.outputs = forced;
  for (std::size_t c : best) cut.outputs.push_back(candidates[c].first);
  std::sort(cut.outputs.begin(), cut.outputs.end());
  cut.order = order_without(g, cut_by(best));
  return cut;
}

}  // namespace blockflow::detail
