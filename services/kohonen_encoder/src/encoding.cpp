#include "situated/kohonen_encoder/encoding.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace situated::kohonen_encoder {

EncodingConfig default_encoding_config() { return EncodingConfig{}; }

void validate(const EncodingConfig& cfg) {
  som::validate(cfg.address);
  if (!(cfg.distance_scale > 0.0) || !std::isfinite(cfg.distance_scale))
    throw std::invalid_argument("encoding.distance_scale must be a finite number > 0 m");
  if (!(cfg.soft_address >= 0.0) || !std::isfinite(cfg.soft_address))
    throw std::invalid_argument("encoding.soft_address must be a finite number >= 0 m");
}

int sensory_units(const som::Codebook& codebook, const EncodingConfig& cfg) {
  return codebook.shape.dims + 1 + (cfg.terminal_flag ? 1 : 0);
}

Encoded encode(const som::Codebook& codebook, const Eigen::Ref<const Eigen::VectorXd>& profile,
               double travel_distance, bool terminal, const EncodingConfig& cfg) {
  if (profile.size() != codebook.dimension())
    throw std::invalid_argument("profile has " + std::to_string(profile.size()) + " values, the codebook " +
                                std::to_string(codebook.dimension()));
  if (!profile.allFinite()) throw std::invalid_argument("profile has NaN or infinite values");
  if (!(travel_distance >= 0.0) || !std::isfinite(travel_distance))
    throw std::invalid_argument("travel_distance must be finite and >= 0, got " + std::to_string(travel_distance));
  const double lo = cfg.address.lo, hi = cfg.address.hi;
  Encoded e;
  e.winner = som::winner(codebook, profile);
  const Eigen::VectorXd pr = cfg.soft_address > 0.0 ? som::soft_address(codebook, profile, cfg.soft_address, cfg.address)
                                                     : som::node_address(codebook.shape, e.winner, cfg.address);
  e.p.resize(sensory_units(codebook, cfg));
  // p^r: the winner's lattice address (or the soft address).
  e.p.head(pr.size()) = pr;
  // p^l: the local travel distance, scaled into [lo, hi].
  e.p[pr.size()] = lo + (hi - lo) * std::min(travel_distance / cfg.distance_scale, 1.0);
  // The fifth unit: the terminal-point flag.
  if (cfg.terminal_flag) e.p[pr.size() + 1] = terminal ? hi : lo;
  return e;
}

}  // namespace situated::kohonen_encoder
