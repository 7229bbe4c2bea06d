// train()'s float descent compiled for AVX2 and FMA (CMake gives this file alone -mavx2 -mfma);
// train.cpp calls it only when the CPU has both. Its kernels sit in their own inline namespace
// (SITUATED_RNN_ISA), so no symbol of theirs is shared with the generic build. Eigen's memory
// handling is kept as the generic build has it (16-byte alignment; on 64-bit glibc, plain malloc
// and free, as Eigen chooses there without AVX), so that a matrix allocated here can be freed
// elsewhere and the other way round.
//
// Eigen's fast approximate square root of 8-float packets (EIGEN_FAST_MATH) is off: Adam's update
// runs the first elements of an unaligned vector through std::sqrt and the rest in packets, and
// the two must round alike for a training not to depend on the addresses.
#include <cstdlib>  // __GLIBC__
#define EIGEN_FAST_MATH 0
#define EIGEN_MAX_ALIGN_BYTES 16
#if defined(__GLIBC__) && defined(__LP64__) && !defined(__SANITIZE_ADDRESS__)
#define EIGEN_MALLOC_ALREADY_ALIGNED 1
#endif
#define SITUATED_RNN_ISA avx2_fma
#include "train_impl.hpp"

#if !defined(__AVX2__) || !defined(__FMA__)
#error "train_avx2.cpp must be compiled with -mavx2 -mfma"
#endif

namespace situated::rnn::detail {

// flatten: every call in here is inlined, so that this file emits no out-of-line copy of an
// Eigen or standard-library function that other objects also define (the linker would keep one
// copy for all, and the copy compiled for AVX2 must not be the one a generic caller gets).
__attribute__((flatten)) TrainResult train_float_avx2_fma(const TrainedModel& start, const Dataset& data, const TrainConfig& config,
                                 const ProgressFn& progress, bool paper_size) {
  return paper_size ? train_impl<float, 5, 4, 12>(start, data, config, progress)
                    : train_impl<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::Dynamic>(start, data, config, progress);
}

}  // namespace situated::rnn::detail
