#pragma once
// The loss processes, with Linux netem's semantics (net/sched/sch_netem.c: loss_gilb_ell,
// loss_4state). One LossChain per link keeps the Markov state between packets.
#include <cstdint>

#include "tacit/core/rng.hpp"
#include "tacit/netem/profile.hpp"

namespace tacit {

/// Markov state of one loss process. Gilbert–Elliott: 1 = good, 2 = bad. 4-state: netem's
/// states 1 (TX in gap), 2 (TX in burst), 3 (lost in burst), 4 (lost in gap). Both start in 1.
struct LossChain {
  LossModel model = LossModel::none;  ///< model the state belongs to; a change resets to 1
  std::uint8_t state = 1;
};

/// Decides the fate of one packet and advances `chain`. Returns true when the packet is lost.
/// Draws (exactly, so a stream position is predictable):
///  - none: no draw, never lost;
///  - bernoulli: one draw u, lost iff u < probability;
///  - gilbert_elliott: two draws like netem: first the transition of the current state
///    (good: u1 < p → bad; bad: u1 < r → good), then the loss of the packet with the loss
///    probability of the state it was in before that transition (good: u2 < 1−k, bad: u2 < 1−h);
///  - four_state: one draw u; from 1: u < p14 → 4 (lost), else u < p14+p13 → 3 (lost), else 1;
///    from 2: u < p23 → 3 (lost), else 2; from 3: u < p32 → 2, else u < p32+p31 → 1, else 3
///    (lost); from 4: → 1. The packet is lost iff the new state is 3 or 4 (as netem).
/// If chain.model differs from params.model the chain is reset to state 1 first.
/// Preconditions: params passed validate_shaper_profile(). Never fails.
bool draw_loss(const LossParams& params, LossChain& chain, Rng& rng);

}  // namespace tacit
