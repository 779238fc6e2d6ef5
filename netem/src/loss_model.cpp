#include "tacit/netem/loss_model.hpp"

namespace tacit {

namespace {

bool gilbert_elliott(const GilbertElliottParams& ge, LossChain& chain, Rng& rng) {
  const double u_transition = rng.uniform();
  const double u_loss = rng.uniform();
  if (chain.state == 1) {  // good
    if (u_transition < ge.p) chain.state = 2;
    return u_loss < ge.one_minus_k;
  }
  // bad
  if (u_transition < ge.r) chain.state = 1;
  return u_loss < ge.one_minus_h;
}

bool four_state(const FourStateParams& fs, LossChain& chain, Rng& rng) {
  const double u = rng.uniform();
  switch (chain.state) {
    case 1:
      if (u < fs.p14) {
        chain.state = 4;
        return true;
      }
      if (u < fs.p14 + fs.p13) {
        chain.state = 3;
        return true;
      }
      return false;
    case 2:
      if (u < fs.p23) {
        chain.state = 3;
        return true;
      }
      return false;
    case 3:
      if (u < fs.p32) {
        chain.state = 2;
        return false;
      }
      if (u < fs.p32 + fs.p31) {
        chain.state = 1;
        return false;
      }
      return true;
    default:  // 4: an isolated loss is always followed by a received packet
      chain.state = 1;
      return false;
  }
}

}  // namespace

bool draw_loss(const LossParams& params, LossChain& chain, Rng& rng) {
  if (chain.model != params.model) {
    chain.model = params.model;
    chain.state = 1;
  }
  switch (params.model) {
    case LossModel::none:
      return false;
    case LossModel::bernoulli:
      return rng.uniform() < params.probability;
    case LossModel::gilbert_elliott:
      return gilbert_elliott(params.gilbert_elliott, chain, rng);
    case LossModel::four_state:
      return four_state(params.four_state, chain, rng);
  }
  return false;
}

}  // namespace tacit
