// The projection's per-row float sums and the texel stream (sh/project.h): one build per
// instruction set, chosen once by the CPU. Not for use outside src/sh/.
#pragma once

namespace shadelab::sh::detail {

// One build per instruction set, chosen once by the CPU: AVX-512 (16 lanes), AVX2 + FMA (8),
// the baseline SSE2 (8 lanes as two halves). The stream and the sums always take the same one.
struct RowKernels {
  void (*sums)(const float*, const float*, int, int, int, double*);
  double (*stream)(const float*, int);
  int lanes;
};
const RowKernels& rowKernels();

}  // namespace shadelab::sh::detail
