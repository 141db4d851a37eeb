#include "global/chain_symmetry.hpp"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cstring>
#include <utility>

#include "support/parallel.hpp"

namespace swarmform::global {

using core::Cell;
using core::GridSymmetry;
using support::for_each_chunk;

namespace {

constexpr std::size_t kNodeChunk = 4096;
constexpr std::uint32_t kMissing = ArrangementSpace::kMissing;

// The image key of one node's cells and, in `robot`, each robot's number in it (0 when the
// image is no arrangement of the space).
ArrangementKey image_key(const ArrangementSpace& space, const GridSymmetry& symmetry, std::size_t node,
                         std::uint8_t* robot) {
  Cell cells[128];
  space.decode(space.key(node), cells);
  for (int i = 0; i < space.robots(); ++i) cells[i] = symmetry.apply(cells[i]);
  return space.numbered_node_key(cells, space.robots(), robot).value_or(0);
}

}  // namespace

NodeImages node_images(const ArrangementSpace& space, const GridSymmetry& symmetry, int threads) {
  const std::size_t nodes = space.size();
  const int n = space.robots();
  NodeImages images;
  images.symmetry = symmetry;
  images.node.assign(nodes, kMissing);
  images.robot.assign(nodes * n, 0);
  std::atomic<bool> complete{true};
  for_each_chunk(nodes, kNodeChunk, threads, [&](std::size_t, std::size_t begin, std::size_t end) {
    std::vector<ArrangementKey> keys(end - begin);
    for (std::size_t x = begin; x < end; ++x) keys[x - begin] = image_key(space, symmetry, x, &images.robot[x * n]);
    space.find_many(keys.data(), keys.size(), &images.node[begin]);
    for (std::size_t x = begin; x < end; ++x)
      if (images.node[x] == kMissing) complete = false;
  });
  if (!complete) images.node.clear();
  return images;
}

namespace {

// A 64-bit mix (splitmix64's finaliser).
std::uint64_t mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// The sum of the fingerprints of a multiset of moves (source state, mover, target state,
// probability): 64-bit, added in any order.
struct MovePrint {
  std::uint64_t sum = 0;
  void add(std::uint64_t source, int mover, std::uint64_t target, int last, double probability) {
    std::uint64_t bits;
    std::memcpy(&bits, &probability, sizeof bits);
    const std::uint64_t head = mix((source << 8 | static_cast<std::uint64_t>(mover)) ^ 0x9E3779B97F4A7C15ULL);
    sum += mix(head ^ (target << 8 | static_cast<std::uint64_t>(last)) ^ (bits ? mix(bits) : 0));
  }
};

}  // namespace

bool maps_chain_onto_itself(const PatternGraph& g, const NodeImages& images, const ChainView& chain, int threads) {
  const int n = g.space().robots();
  const int slots = chain.slots;
  const auto& eligible = *chain.eligible;
  const auto& unknown = *chain.unknown;
  const std::vector<double>* probability = chain.probability;
  const std::size_t chunks = (g.node_count() + kNodeChunk - 1) / kNodeChunk;
  // Per chunk the sums of the fingerprints of the moves and of their images: the two
  // multisets of moves are equal when the sums are (a different pair of multisets gives the
  // same sum with probability about 2^-64), added in any order, so per chunk.
  std::vector<MovePrint> moves(chunks), imaged(chunks);
  std::atomic<bool> holds{true};
  for_each_chunk(g.node_count(), kNodeChunk, threads, [&](std::size_t c, std::size_t begin, std::size_t end) {
    MovePrint mine, theirs;
    for (std::size_t x = begin; x < end && holds; ++x) {
      const std::size_t y = images.node[x];
      const std::uint8_t* to = &images.robot[x * n];
      // Each state's eligible movers and unknown flag, exactly.
      for (int m = 0; m < slots; ++m) {
        const std::uint16_t mask = eligible[x * slots + m];
        std::uint16_t mapped = 0;
        for (std::uint16_t k = mask; k; k &= k - 1)
          mapped = static_cast<std::uint16_t>(mapped | 1u << to[std::countr_zero(k)]);
        const std::size_t image_state = y * slots + (slots == 1 ? 0 : to[m]);
        if (eligible[image_state] != mapped || unknown[image_state] != unknown[x * slots + m]) holds = false;
      }
      for (auto e = g.edge_begin(x); e < g.edge_end(x); ++e) {
        const GraphEdge& ge = g.edge(e);
        const double p = probability ? (*probability)[e] : 0.0;
        const std::size_t t = ge.target;
        mine.add(x, ge.mover, t, slots == 1 ? 0 : ge.moved_to, p);
        theirs.add(y, to[ge.mover], images.node[t], slots == 1 ? 0 : images.robot[t * n + ge.moved_to], p);
      }
    }
    moves[c] = mine;
    imaged[c] = theirs;
  });
  if (!holds) return false;
  std::uint64_t all = 0, all_imaged = 0;
  for (std::size_t c = 0; c < chunks; ++c) {
    all += moves[c].sum;
    all_imaged += imaged[c].sum;
  }
  return all == all_imaged;
}

namespace {

// The images of two symmetries composed: first `inner`, then `outer`.
// Without `with_robots` the robots' numbers are left out (a one-slot chain needs them only
// for the check, which composed symmetries skip).
NodeImages compose_images(const NodeImages& outer, const NodeImages& inner, int robots, bool with_robots, int threads) {
  NodeImages out;
  out.symmetry = core::compose(outer.symmetry, inner.symmetry);
  const std::size_t nodes = inner.node.size();
  out.node.resize(nodes);
  if (with_robots) out.robot.resize(nodes * robots);
  for_each_chunk(nodes, kNodeChunk, threads, [&](std::size_t, std::size_t begin, std::size_t end) {
    for (std::size_t x = begin; x < end; ++x) {
      const std::size_t mid = inner.node[x];
      out.node[x] = outer.node[mid];
      if (with_robots)
        for (int r = 0; r < robots; ++r)
          out.robot[x * robots + r] = outer.robot[mid * robots + inner.robot[x * robots + r]];
    }
  });
  return out;
}

}  // namespace

ChainSymmetry chain_symmetry(const PatternGraph& g, std::uint32_t pattern_node, const ChainView& chain, int threads) {
  const ArrangementSpace& space = g.space();
  const int n = space.robots();
  ChainSymmetry result;
  // The group found so far (identity left out) and the symmetries checked on the chain that
  // generate it: the composition of two automorphisms is one, so only symmetries outside the
  // group are checked.
  std::vector<NodeImages> group, generators;
  const auto& all = core::grid_symmetries();
  auto in_group = [&](const GridSymmetry& s) {
    if (core::same_map(s, all[0])) return true;
    for (const auto& e : group)
      if (core::same_map(e.symmetry, s)) return true;
    return false;
  };
  // Up to turns the turns act on no class; every mirror image acts as the first one does.
  const std::size_t last = space.up_to_turns() ? 5 : all.size();
  for (std::size_t s = space.up_to_turns() ? 4 : 1; s < last; ++s) {
    if (in_group(all[s])) continue;
    std::uint8_t robot[kMaxChainRobots];
    const auto key = image_key(space, all[s], pattern_node, robot);
    if (!key || space.find(key) != pattern_node) continue;
    NodeImages images = node_images(space, all[s], threads);
    if (images.node.empty() || !maps_chain_onto_itself(g, images, chain, threads)) continue;
    generators.push_back(images);
    group.push_back(std::move(images));
    // Close the group: every element times every generator.
    for (std::size_t k = 0; k < group.size(); ++k)
      for (std::size_t j = 0; j < generators.size(); ++j) {
        NodeImages product = compose_images(generators[j], group[k], n, chain.slots > 1, threads);
        if (!in_group(product.symmetry)) group.push_back(std::move(product));
      }
  }
  if (group.empty()) return result;
  for (const auto& s : all)
    for (const auto& e : group)
      if (core::same_map(e.symmetry, s)) result.names.push_back(s.name);
  // The representative: the smallest image (the images under the group are the orbit).
  const std::size_t nodes = space.size();
  result.representative.resize(nodes);
  if (chain.slots > 1) result.robot.resize(nodes * n);
  for_each_chunk(nodes, kNodeChunk, threads, [&](std::size_t, std::size_t begin, std::size_t end) {
    for (std::size_t x = begin; x < end; ++x) {
      std::uint32_t best = static_cast<std::uint32_t>(x);
      const NodeImages* via = nullptr;
      for (const auto& images : group)
        if (images.node[x] < best) {
          best = images.node[x];
          via = &images;
        }
      result.representative[x] = best;
      if (chain.slots > 1)
        for (int r = 0; r < n; ++r)
          result.robot[x * n + r] = via ? via->robot[x * n + r] : static_cast<std::uint8_t>(r);
    }
  });
  return result;
}

}  // namespace swarmform::global
