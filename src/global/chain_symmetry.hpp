#pragma once
// The symmetries of the expected-steps chain (docs/global.md, "Lumping by the pattern's
// symmetry"): the turns and mirror images of the grid that map the pattern onto itself and
// every chain state's moves onto the moves of its image state, with the same probabilities.
// The expected steps are the same on a state and on its images, so the solve needs one
// state per orbit. Nothing is assumed about the rules: each symmetry is checked on every
// state of the chain, and one that fails is not used.
#include <cstdint>
#include <string>
#include <vector>

#include "core/pattern_symmetry.hpp"
#include "global/pattern_graph.hpp"

namespace swarmform::global {

// A chain state keeps its eligible movers as a 16-bit mask: at most this many robots.
inline constexpr int kMaxChainRobots = 16;

// The image of every node of G_P under one symmetry of the grid.
struct NodeImages {
  core::GridSymmetry symmetry;
  std::vector<std::uint32_t> node;  // per node: the node of its image
  std::vector<std::uint8_t> robot;  // per node * robots + r: robot r's number in the image node
};

// The images under `symmetry`, or an empty `node` list when some arrangement's image is no
// node (the link relation is not closed under it). Up to turns the image is the class of the
// mirrored (or turned) arrangements.
NodeImages node_images(const ArrangementSpace& space, const core::GridSymmetry& symmetry, int threads);

// The chain as the symmetry check sees it: per chain state (node * slots + last mover) the
// eligible movers and whether it is an unknown of the solve; per G_P edge its probability
// given its mover moves (null: uniform over the mover's actions).
struct ChainView {
  int slots = 1;
  const std::vector<std::uint16_t>* eligible = nullptr;
  const std::vector<std::uint8_t>* unknown = nullptr;
  const std::vector<double>* probability = nullptr;
};

// Whether the images map every chain state's transitions onto its image state's: the same
// eligible movers (renumbered) and unknown flag, compared exactly, and the moves of G_P onto
// its moves (each move's image: the image source, the renumbered mover, the image of its
// target and last mover, the same probability), compared as multisets by a 64-bit sum of
// fingerprints, so a map that is no symmetry passes with probability about 2^-64. The solve
// does not rest on that: it recomputes the residual of the lumped solution on every state
// of the chain and solves again without lumping when it misses the tolerance.
bool maps_chain_onto_itself(const PatternGraph& graph, const NodeImages& images, const ChainView& chain, int threads);

struct ChainSymmetry {
  // The symmetries used, identity first (its order is the group's order: 1 = none).
  std::vector<std::string> names{"identity"};
  // Per node: the smallest node of its orbit. Empty when only the identity is used.
  std::vector<std::uint32_t> representative;
  // Per node * robots + r: robot r's number in its representative (with more than one slot).
  std::vector<std::uint8_t> robot;
  int order() const { return static_cast<int>(names.size()); }
};

// Every symmetry of the grid (every mirror image up to turns) that fixes the pattern node
// and maps the chain onto itself; they form a group (the automorphisms among them).
ChainSymmetry chain_symmetry(const PatternGraph& graph, std::uint32_t pattern_node, const ChainView& chain,
                             int threads);

}  // namespace swarmform::global
