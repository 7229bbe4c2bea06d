#pragma once
// The sensory input p of the forward model (section 4.1): the compressed range profile p^r (the
// Kohonen winner's lattice address, l units), the local travel distance p^l, and a fifth unit
// the paper leaves unnamed. We make it a terminal-point flag: the paper's net has 5 sensory
// units (10 inputs = 5 + 1 motor + 4 context) while l = 3 and one distance make 4; a terminal
// point is the one fact of a branch event neither the profile's winner nor the distance states
// outright (docs/LEARNING.md discusses the choice). Every unit lies in the sigmoid range so
// that the RNN's outputs can reach it. Pure math: no DDS, no protobuf.
#include <Eigen/Core>

#include "situated/som/address.hpp"
#include "situated/som/codebook.hpp"

namespace situated::kohonen_encoder {

struct EncodingConfig {
  som::AddressConfig address;   // lattice coordinate -> [lo, hi]
  double distance_scale = 5.0;  // m: travel distances 0..scale map linearly to [lo, hi], longer ones to hi
  bool terminal_flag = true;    // the fifth unit: lo at a branch, hi at a terminal point
  double soft_address = 0.0;    // m: > 0 gives p^r as som::soft_address of this width (beyond the
                                // paper: no jumps between neighbouring winners); 0 the winner's address
};
EncodingConfig default_encoding_config();
void validate(const EncodingConfig& cfg);  // throws std::invalid_argument naming the field

// Units of p for a codebook of l dimensions: l + 1 (+ 1 with the terminal flag).
int sensory_units(const som::Codebook& codebook, const EncodingConfig& cfg);

struct Encoded {
  Eigen::VectorXd p;
  int winner = 0;
};
// Throws std::invalid_argument for a profile of the wrong size, NaN, or a negative distance.
Encoded encode(const som::Codebook& codebook, const Eigen::Ref<const Eigen::VectorXd>& profile,
               double travel_distance, bool terminal, const EncodingConfig& cfg);

}  // namespace situated::kohonen_encoder
