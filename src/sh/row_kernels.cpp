#include "sh/row_kernels.h"

#include <cstring>

namespace shadelab::sh::detail {

namespace {

// Per row, the direct sums in float: sum_i L_c(i) t_k(i) for every table k and channel c, on
// the interleaved row itself (3w floats) against tables repeated over the three channels, three
// vectors (W texels) at a time, so lane s of vector v always holds channel (W v + s) % 3. (A
// first version de-interleaved each row into planes: the scalar shuffle cost more than the
// sums.) The row is folded at half a turn first: column i + w/2 is phi_i + pi, where cos and sin
// of m phi change sign with odd m, so the even m see a_i = L_i + L_{i+w/2} and the odd m
// d_i = L_i - L_{i+w/2} over half the row, halving the multiply-adds and the tables. Tables go
// three at a time (9 accumulators, 3 texel vectors and a table vector stay in registers); each
// group reads the row again, but from L1/L2: memory sees the row once. Built for AVX-512,
// AVX2 + FMA and SSE2 and chosen by the CPU (rowKernels); the benchmark's stream (streamSum) is
// the same build. (Everything is inlined into the per-target functions, so each is that target
// throughout; -Wpsabi only notes that a vector passed by value would change ABI, and none is
// passed across a call.)
#pragma GCC diagnostic ignored "-Wpsabi"
template <int W>
using vf __attribute__((vector_size(4 * W))) = float;

template <int W>
__attribute__((always_inline)) inline vf<W> loadv(const float* p) {
  vf<W> v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

// Tables k of one parity: p, q the two half rows (n floats each), trig[k * n + r]; W lanes a
// vector, 3 vectors (W texels) a step, so lane s of vector v holds channel (W v + s) % 3.
template <int W, int G, bool Odd>
__attribute__((always_inline)) inline void tableGroup(const float* p, const float* q, const float* trig, int n, double* out) {
  vf<W> acc[G][3] = {};
  int r = 0;
  for (; r + 3 * W <= n; r += 3 * W) {
    vf<W> a = loadv<W>(p + r), b = loadv<W>(p + r + W), c = loadv<W>(p + r + 2 * W);
    const vf<W> a2 = loadv<W>(q + r), b2 = loadv<W>(q + r + W), c2 = loadv<W>(q + r + 2 * W);
    if (Odd) a -= a2, b -= b2, c -= c2;
    else a += a2, b += b2, c += c2;
    for (int k = 0; k < G; ++k) {
      const float* t = trig + size_t(k) * n + r;
      acc[k][0] += a * loadv<W>(t);
      acc[k][1] += b * loadv<W>(t + W);
      acc[k][2] += c * loadv<W>(t + 2 * W);
    }
  }
  for (int k = 0; k < G; ++k) {
    double sum[3] = {0, 0, 0};
    for (int v = 0; v < 3; ++v)
      for (int lane = 0; lane < W; ++lane) sum[(W * v + lane) % 3] += acc[k][v][lane];
    for (int i = r; i < n; ++i) sum[i % 3] += (Odd ? double(p[i]) - q[i] : double(p[i]) + q[i]) * trig[size_t(k) * n + i];
    for (int c = 0; c < 3; ++c) out[k * 3 + c] = sum[c];
  }
}

template <int W, bool Odd>
__attribute__((always_inline)) inline void tableGroups(const float* p, const float* q, const float* trig, int n, int tables, double* out) {
  int k = 0;
  for (; k + 3 <= tables; k += 3) tableGroup<W, 3, Odd>(p, q, trig + size_t(k) * n, n, out + k * 3);
  if (tables - k == 2) tableGroup<W, 2, Odd>(p, q, trig + size_t(k) * n, n, out + k * 3);
  if (tables - k == 1) tableGroup<W, 1, Odd>(p, q, trig + size_t(k) * n, n, out + k * 3);
}

// Orders 1 to 3 (SH9) in one pass: the even tables (the first, m = 0, is ones: no load) and the
// odd ones together, so each texel vector and each table vector is loaded once (18 loads per
// 6 texel vectors against 27 in two passes; 15 accumulators fit AVX-512's 32 registers).
template <int W, int GE, int GO>
__attribute__((always_inline)) inline void fusedLow(const float* p, const float* q, const float* trig, int n, double* out) {
  vf<W> acc[GE + GO][3] = {};
  int r = 0;
  for (; r + 3 * W <= n; r += 3 * W) {
    for (int v = 0; v < 3; ++v) {
      const vf<W> x = loadv<W>(p + r + v * W), y = loadv<W>(q + r + v * W);
      const vf<W> a = x + y, d = x - y;
      acc[0][v] += a;
      for (int k = 1; k < GE; ++k) acc[k][v] += a * loadv<W>(trig + size_t(k) * n + r + v * W);
      for (int k = 0; k < GO; ++k) acc[GE + k][v] += d * loadv<W>(trig + size_t(GE + k) * n + r + v * W);
    }
  }
  for (int k = 0; k < GE + GO; ++k) {
    double sum[3] = {0, 0, 0};
    for (int v = 0; v < 3; ++v)
      for (int lane = 0; lane < W; ++lane) sum[(W * v + lane) % 3] += acc[k][v][lane];
    for (int i = r; i < n; ++i) sum[i % 3] += (k < GE ? double(p[i]) + q[i] : double(p[i]) - q[i]) * trig[size_t(k) * n + i];
    for (int c = 0; c < 3; ++c) out[k * 3 + c] = sum[c];
  }
}

// row: 3w floats, w even; trig: the even tables, then the odd ones, n = 3w/2 floats each.
template <int W>
__attribute__((always_inline)) inline void rowSumsFoldedW(const float* row, const float* trig, int n, int evenTables, int oddTables, double* out) {
  if (evenTables == 1 && oddTables == 0) return fusedLow<W, 1, 0>(row, row + n, trig, n, out);
  if (evenTables == 1 && oddTables == 2) return fusedLow<W, 1, 2>(row, row + n, trig, n, out);
  if (evenTables == 3 && oddTables == 2) return fusedLow<W, 3, 2>(row, row + n, trig, n, out);
  tableGroups<W, false>(row, row + n, trig, n, evenTables, out);
  tableGroups<W, true>(row, row + n, trig + size_t(evenTables) * n, n, oddTables, out + evenTables * 3);
}

// Every float of a row summed: six vectors in flight, so that the adds' latency does not bound it.
template <int W>
__attribute__((always_inline)) inline double rowStreamW(const float* row, int n) {
  vf<W> acc[6] = {};
  int r = 0;
  for (; r + 6 * W <= n; r += 6 * W)
    for (int v = 0; v < 6; ++v) acc[v] += loadv<W>(row + r + W * v);
  double sum = 0;
  for (int v = 0; v < 6; ++v)
    for (int lane = 0; lane < W; ++lane) sum += acc[v][lane];
  for (; r < n; ++r) sum += row[r];
  return sum;
}

#if defined(__x86_64__) && defined(__GNUC__)
__attribute__((target("avx512f,avx512vl,avx512bw,avx512dq,avx2,fma"))) void sums512(const float* r, const float* t, int n, int e, int o, double* out) {
  rowSumsFoldedW<16>(r, t, n, e, o, out);
}
__attribute__((target("avx512f,avx512vl,avx512bw,avx512dq,avx2,fma"))) double stream512(const float* r, int n) { return rowStreamW<16>(r, n); }
__attribute__((target("avx2,fma"))) void sums256(const float* r, const float* t, int n, int e, int o, double* out) {
  rowSumsFoldedW<8>(r, t, n, e, o, out);
}
__attribute__((target("avx2,fma"))) double stream256(const float* r, int n) { return rowStreamW<8>(r, n); }
#endif
void sumsBase(const float* r, const float* t, int n, int e, int o, double* out) { rowSumsFoldedW<8>(r, t, n, e, o, out); }
double streamBase(const float* r, int n) { return rowStreamW<8>(r, n); }

}  // namespace

const RowKernels& rowKernels() {
  static const RowKernels k = [] {
#if defined(__x86_64__) && defined(__GNUC__)
    __builtin_cpu_init();
    if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512bw") &&
        __builtin_cpu_supports("avx512dq"))
      return RowKernels{sums512, stream512, 16};
    if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) return RowKernels{sums256, stream256, 8};
#endif
    return RowKernels{sumsBase, streamBase, 8};
  }();
  return k;
}

}  // namespace shadelab::sh::detail
