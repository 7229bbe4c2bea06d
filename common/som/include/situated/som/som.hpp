// The Kohonen map: lattice, codebook and quality, training, addresses.
#pragma once

#include "situated/som/address.hpp"
#include "situated/som/codebook.hpp"
#include "situated/som/lattice.hpp"
#include "situated/som/train.hpp"
