#pragma once
// The pair loop of both pair passes (gradient_pass.hpp, force_pass.hpp): each pair once, from
// its lower index, in blocks of consecutive particles (one per thread), with results that do
// not depend on the thread count.
//
// A pair (p, q), p < q, is evaluated once by the pass's term, which adds p's contributions into
// p's sums and q's into q's. A block owns the sums of its particles. A pair inside one block is
// evaluated from p. A pair whose p lies in an earlier block is evaluated by q's block, before
// that block's own pairs, in ascending p: the order in which a single block would have added it.
// The half that belongs to another block goes to a sink. So each particle's sums run over its
// partners p < q in ascending order, then its partners j > q in list order, for any partition.
//
// The pass says where its pairs come from (Source) and what a pair adds (Term):
//   Source::Scratch                        per-block work arrays
//   source.lower_pairs(j, lo, scratch, emit)  emit(i, pair) for the pairs (i, j), i < lo,
//                                          ascending i
//   source.upper_pairs(i, scratch, emit)   emit(j, pair) for the pairs (i, j), j > i, in list
//                                          order
//   term(p, q, pair, sums_p, sums_q)       the pair's contributions
//   finish(i, sums)                        particle i's sums are complete
#include <cstddef>
#include <cstdint>
#include <vector>

#include "solver/pair/isa.hpp"

namespace sphield::solver::pair {

/// One block per thread: block b holds the particles [bounds[b], bounds[b + 1]) of n, with
/// about the same work each, a particle's work being its list entries plus one (offsets: the
/// neighbour list's, n + 1 of them), so that particles with empty lists (resting bodies) do not
/// leave a thread idle. Any partition gives the same sums.
SPHIELD_PAIR_KERNEL void partition_blocks(std::size_t n, std::size_t blocks,
                                          const std::uint32_t* offsets,
                                          std::vector<std::uint32_t>& bounds) {
  bounds.resize(blocks + 1);
  const std::uint64_t total = offsets[n] - offsets[0] + n;
  bounds[0] = 0;
  std::size_t i = 0;
  for (std::size_t b = 1; b < blocks; ++b) {
    const std::uint64_t target = total * b / blocks;
    while (i < n && (offsets[i] - offsets[0]) + i < target) ++i;
    bounds[b] = static_cast<std::uint32_t>(i);
  }
  bounds[blocks] = static_cast<std::uint32_t>(n);
}

/// Runs the pass given by source, term and finish over the blocks `bounds` (one per thread),
/// with per-particle sums in sums[0, bounds.back()).
template <class Sums, class Source, class Term, class Finish>
void for_each_pair(const std::vector<std::uint32_t>& bounds, Sums* sums, const Source& source,
                   const Term& term, const Finish& finish) {
  const auto nblocks = static_cast<std::int64_t>(bounds.size()) - 1;
#pragma omp parallel for schedule(static)
  for (std::int64_t bb = 0; bb < nblocks; ++bb) {
    const auto b = static_cast<std::size_t>(bb);
    const std::uint32_t lo = bounds[b], hi = bounds[b + 1];
    for (std::uint32_t i = lo; i < hi; ++i) sums[i] = Sums{};
    Sums sink{};  // the halves nobody in this block keeps
    typename Source::Scratch scratch;
    // Pairs with a partner in an earlier block first, in ascending partner index.
    for (std::uint32_t j = lo; j < hi; ++j)
      source.lower_pairs(j, lo, scratch,
                         [&](std::uint32_t i, const auto& pair)
                             SPHIELD_PAIR_LAMBDA { term(i, j, pair, sink, sums[j]); });
    for (std::uint32_t i = lo; i < hi; ++i) {
      Sums self = sums[i];
      source.upper_pairs(i, scratch, [&](std::uint32_t j, const auto& pair) SPHIELD_PAIR_LAMBDA {
        term(i, j, pair, self, j < hi ? sums[j] : sink);
      });
      finish(i, self);
    }
  }
}

}  // namespace sphield::solver::pair
