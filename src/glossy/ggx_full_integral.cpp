#include "glossy/ggx_full_integral.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "brdf/ggx_microfacet.h"
#include "core/conventions.h"
#include "glossy/ggx_cells.h"

namespace shadelab::glossy {

namespace {
// A value with its first and second partial derivatives in (a, b) = (n.l, v.l).
struct Jet {
  double v = 0, a = 0, b = 0, aa = 0, ab = 0, bb = 0;
};
Jet operator*(const Jet& x, const Jet& y) {
  return {x.v * y.v,
          x.a * y.v + x.v * y.a,
          x.b * y.v + x.v * y.b,
          x.aa * y.v + 2.0 * x.a * y.a + x.v * y.aa,
          x.ab * y.v + x.a * y.b + x.b * y.a + x.v * y.ab,
          x.bb * y.v + 2.0 * x.b * y.b + x.v * y.bb};
}
// g(x) by the chain rule, from g, g' and g'' at x.v.
Jet apply(const Jet& x, double g0, double g1, double g2) {
  return {g0, g1 * x.a, g1 * x.b, g2 * x.a * x.a + g1 * x.aa, g2 * x.a * x.b + g1 * x.ab, g2 * x.b * x.b + g1 * x.bb};
}

// The kernels of S1 and S5 (ggxFullIntegral) as functions of a = n.l and b = v.l, at (a, b):
// k1 = D(n.h) V(n.l) n.l with n.h = (n.v + a) / sqrt(2 + 2b), k5 = k1 (1 - v.h)^5, v.h = sqrt((1 + b) / 2).
void kernelJets(double a, double b, double nv, double alpha, Jet& k1, Jet& k5) {
  const double a2 = alpha * alpha, s = 2.0 + 2.0 * b, rs = 1.0 / std::sqrt(s);
  const Jet R{rs, 0.0, -rs / s, 0.0, 0.0, 3.0 * rs / (s * s)};  // (2 + 2b)^-1/2
  const Jet nh = Jet{nv + a, 1.0, 0.0, 0.0, 0.0, 0.0} * R;
  const Jet nh2 = nh * nh;
  const double t = nh2.v * (a2 - 1.0) + 1.0;
  const Jet tj{t, nh2.a * (a2 - 1.0), nh2.b * (a2 - 1.0), nh2.aa * (a2 - 1.0), nh2.ab * (a2 - 1.0), nh2.bb * (a2 - 1.0)};
  const double it = 1.0 / t, c = a2 / conv::kPiD;
  const Jet d = apply(tj, c * it * it, -2.0 * c * it * it * it, 6.0 * c * it * it * it * it);
  // G(a) = a V(a) = 0.5 a / (a c1 + n.v g(a)), g = sqrt((1 - a^2) a^2 + alpha^2) (smithVisibility).
  const double c1 = std::sqrt(nv * nv * (1.0 - a2) + a2), g = std::sqrt((1.0 - a2) * a * a + a2);
  const double g1 = (1.0 - a2) * a / g, g2 = (1.0 - a2) * a2 / (g * g * g);
  const double den = a * c1 + nv * g, den1 = c1 + nv * g1, den2 = nv * g2;
  const double G = 0.5 * a / den, G1 = 0.5 * (den - a * den1) / (den * den),
               G2 = 0.5 * (-a * den2 * den - 2.0 * den1 * (den - a * den1)) / (den * den * den);
  k1 = d * Jet{G, G1, 0.0, G2, 0.0, 0.0};
  const double vh = std::sqrt(0.5 * (1.0 + b)), vh1 = 0.25 / vh, vh2 = -1.0 / (16.0 * vh * vh * vh), x = 1.0 - vh;
  const double x2 = x * x, p = x2 * x2 * x, p1 = -5.0 * x2 * x2 * vh1, p2 = 20.0 * x2 * x * vh1 * vh1 - 5.0 * x2 * x2 * vh2;
  k5 = k1 * Jet{p, 0.0, p1, 0.0, 0.0, p2};
}

// The brute force's centre sums over n texels (SoA), in float, the texels it cuts (Peak)
// flagged and left out: acc = S1 rgb, S5 rgb, E rgb; returns how many were flagged. Branch-free
// (every value taken, then selected) so that it vectorises.
struct CentreConsts {
  float nx, ny, nz, vx, vy, vz, nv, a2, coneK2, alphaLimit2, straddle;
};
// GCC leaves the loop scalar under -ftrapping-math (a select may not hide an FP exception);
// the lab never traps, so the function is built without it (the values are the same), and
// calls only builtins (a std:: helper built with other options would not be inlined); an
// AVX-512 or AVX2 clone is picked at load time where the CPU has it (16 or 8 lanes).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC push_options
#pragma GCC optimize("no-trapping-math")
#endif
#if defined(__x86_64__)
#define SHADELAB_SIMD_CLONES target_clones("avx512f", "avx2", "default")
#else  // WebAssembly (the page) and other targets: one plain build
#define SHADELAB_SIMD_CLONES
#endif
__attribute__((noinline, SHADELAB_SIMD_CLONES)) int centreSums(const CentreConsts& k, const float* __restrict X, const float* __restrict Y, const float* __restrict Z,
               const float* __restrict LR, const float* __restrict LG, const float* __restrict LB, int n, int* __restrict cutFlag,
               float* acc) {
  const float nx = k.nx, ny = k.ny, nz = k.nz, vx = k.vx, vy = k.vy, vz = k.vz, fnv = k.nv, fa2 = k.a2, fa2m1 = k.a2 - 1.0f;
  const float coneK2 = k.coneK2, alphaLimit2 = k.alphaLimit2, straddle = k.straddle;
  const float sqVis0 = __builtin_sqrtf(fnv * fnv * (1.0f - fa2) + fa2);
  float s1r = 0, s1g = 0, s1b = 0, s5r = 0, s5g = 0, s5b = 0, er = 0, eg = 0, eb = 0;
  int cuts = 0;
#pragma omp simd reduction(+ : s1r, s1g, s1b, s5r, s5g, s5b, er, eg, eb, cuts)
  for (int j = 0; j < n; ++j) {
    const float dx = X[j], dy = Y[j], dz = Z[j];
    const float nl = nx * dx + ny * dy + nz * dz, vl = vx * dx + vy * dy + vz * dz;
    // (n.h)^2 = (n.v + n.l)^2 / |v + l|^2 and v.h = |v + l| / 2: one division and two roots a
    // texel (the brute force's form takes three of each; the same values to float rounding).
    const float len2 = 2.0f + 2.0f * vl;
    const int open = len2 > 1e-12f;  // else l = -v: no half vector
    const float rlen2 = 1.0f / (open ? len2 : 1.0f);
    const float nvl = fnv + nl, nh2 = open ? nvl * nvl * rlen2 : 0.0f;
    const float vh = __builtin_sqrtf(open ? 0.25f * len2 : 0.0f);
    const float sin2 = (1.0f - (nh2 < 1.0f ? nh2 : 1.0f)) * len2;
    const int cut = ((open & (nvl > 0.0f)) & (sin2 < coneK2) & (fa2 * len2 < alphaLimit2)) | (__builtin_fabsf(nl) < straddle);
    cutFlag[j] = cut;
    cuts += cut;
    const int lit = (cut == 0) & (nl > 0.0f);
    const float nlLit = lit ? nl : 0.0f;
    const float t = nh2 * fa2m1 + 1.0f;
    // D V (n.l) = a^2 / (pi t^2) * 0.5 / (n.l sqrt(vis0) + n.v sqrt(...)) * n.l, as one quotient.
    const float den = conv::kPi * t * t * (nlLit * sqVis0 + fnv * __builtin_sqrtf(nlLit * nlLit * (1.0f - fa2) + fa2));
    const float full = 0.5f * fa2 * nl / den;
    const float w = (lit & open) ? full : 0.0f;
    const float x = 1.0f - vh, x2 = x * x, fc = x2 * x2 * x;
    const float lr = LR[j], lg = LG[j], lb = LB[j];
    er += nlLit * lr, eg += nlLit * lg, eb += nlLit * lb;
    s1r += w * lr, s1g += w * lg, s1b += w * lb;
    s5r += w * fc * lr, s5g += w * fc * lg, s5b += w * fc * lb;
  }
  acc[0] = s1r, acc[1] = s1g, acc[2] = s1b, acc[3] = s5r, acc[4] = s5g, acc[5] = s5b, acc[6] = er, acc[7] = eg, acc[8] = eb;
  return cuts;
}
// The same sums over texels none of which the brute force cuts (a node whose cone bounds rule
// out every cut, not opposite v): no flags. n.l is clamped at 0, which zeroes the kernel and E
// below the horizon (the kernel is n.l times a positive factor there) without a select.
// acc = S1 rgb, S5 rgb, E rgb.
constexpr float kDenFloor = 1e-37f;
__attribute__((noinline, SHADELAB_SIMD_CLONES)) void uncutSums(const CentreConsts& k, const float* __restrict X, const float* __restrict Y,
                                                                        const float* __restrict Z, const float* __restrict LR,
                                                                        const float* __restrict LG, const float* __restrict LB, int n, float* acc) {
  const float nx = k.nx, ny = k.ny, nz = k.nz, vx = k.vx, vy = k.vy, vz = k.vz, fnv = k.nv, fa2 = k.a2, fa2m1 = k.a2 - 1.0f;
  const float sqVis0 = __builtin_sqrtf(fnv * fnv * (1.0f - fa2) + fa2);
  float s1r = 0, s1g = 0, s1b = 0, s5r = 0, s5g = 0, s5b = 0, er = 0, eg = 0, eb = 0;
#pragma omp simd reduction(+ : s1r, s1g, s1b, s5r, s5g, s5b, er, eg, eb)
  for (int j = 0; j < n; ++j) {
    const float dx = X[j], dy = Y[j], dz = Z[j];
    const float nlRaw = nx * dx + ny * dy + nz * dz, vl = vx * dx + vy * dy + vz * dz;
    const float nl = nlRaw > 0.0f ? nlRaw : 0.0f;
    // The centre sums' own arithmetic (centreSums), so that a texel reads the same either way.
    const float len2 = 2.0f + 2.0f * vl, nvl = fnv + nlRaw, nh2 = nvl * nvl * (1.0f / len2);
    const float vh = __builtin_sqrtf(0.25f * len2);
    const float t = nh2 * fa2m1 + 1.0f;
    // den > 0 but for t rounded to 0 below the horizon, where the floor keeps 0 / den = 0.
    const float denRaw = conv::kPi * t * t * (nl * sqVis0 + fnv * __builtin_sqrtf(nl * nl * (1.0f - fa2) + fa2));
    const float den = denRaw > kDenFloor ? denRaw : kDenFloor;
    const float w = 0.5f * fa2 * nl / den;
    const float x = 1.0f - vh, x2 = x * x, fc = x2 * x2 * x;
    const float lr = LR[j], lg = LG[j], lb = LB[j];
    er += nl * lr, eg += nl * lg, eb += nl * lb;
    s1r += w * lr, s1g += w * lg, s1b += w * lb;
    s5r += w * fc * lr, s5g += w * fc * lg, s5b += w * fc * lb;
  }
  acc[0] = s1r, acc[1] = s1g, acc[2] = s1b, acc[3] = s5r, acc[4] = s5g, acc[5] = s5b;
  acc[6] = er, acc[7] = eg, acc[8] = eb;
}

// Leaves summed by the kernels' second-order expansion (as GgxFullIntegralTree's expand, in
// float and many leaves at once), where a leaf is narrow against the kernel's local width: its
// extent in h (extent / |v + l|min) times `narrow` at most alpha, or at most half of h's least
// angle from n (theta_c >= (2 narrow + 1) rho_h, by cos theta_c <= 1 - x^2 / 2 <= cos x), and at
// most kWidest; and wholly above the horizon. The caller's node holds no cut texel. acc = radiance
// rgb, E rgb of the leaves taken; taken[l] says which (1), or that the leaf is wholly below the
// horizon (2: nothing to sum).
struct LeafConsts {
  float nx, ny, nz, vx, vy, vz, nv, alpha, a2, c1, narrow, widest, margin;
  float f0[3];
  float nn6[6], nv6[6], vv6[6];
  float nxv[3];  // n x v
};
struct LeafArrays {
  const float *cx, *cy, *cz, *extent, *f[3], *m[9], *q[18];
};
__attribute__((noinline, SHADELAB_SIMD_CLONES)) void leafExpansions(const LeafConsts& k, const LeafArrays& lv, int first, int n,
                                                                     int* __restrict taken, float* acc) {
  const float nx = k.nx, ny = k.ny, nz = k.nz, vx = k.vx, vy = k.vy, vz = k.vz, nv = k.nv, a2 = k.a2, c1 = k.c1;
  const float narrow = k.narrow, widest = k.widest, margin = k.margin, cd = a2 / conv::kPi;
  const float nn0 = k.nn6[0], nn1 = k.nn6[1], nn2 = k.nn6[2], nn3 = k.nn6[3], nn4 = k.nn6[4], nn5 = k.nn6[5];
  const float nv0 = k.nv6[0], nv1 = k.nv6[1], nv2 = k.nv6[2], nv3 = k.nv6[3], nv4 = k.nv6[4], nv5 = k.nv6[5];
  const float vv0 = k.vv6[0], vv1 = k.vv6[1], vv2 = k.vv6[2], vv3 = k.vv6[3], vv4 = k.vv6[4], vv5 = k.vv6[5];
  const float g0 = k.f0[0], g1 = k.f0[1], g2 = k.f0[2], nxvx = k.nxv[0], nxvy = k.nxv[1], nxvz = k.nxv[2];
  const float* __restrict CX = lv.cx + first;
  const float* __restrict CY = lv.cy + first;
  const float* __restrict CZ = lv.cz + first;
  const float* __restrict EXT = lv.extent + first;
  const float *__restrict f0 = lv.f[0] + first, *__restrict f1 = lv.f[1] + first, *__restrict f2 = lv.f[2] + first;
  const float *__restrict m0x = lv.m[0] + first, *__restrict m0y = lv.m[1] + first, *__restrict m0z = lv.m[2] + first;
  const float *__restrict m1x = lv.m[3] + first, *__restrict m1y = lv.m[4] + first, *__restrict m1z = lv.m[5] + first;
  const float *__restrict m2x = lv.m[6] + first, *__restrict m2y = lv.m[7] + first, *__restrict m2z = lv.m[8] + first;
  const float *__restrict Q00 = lv.q[0] + first, *__restrict Q01 = lv.q[1] + first, *__restrict Q02 = lv.q[2] + first;
  const float *__restrict Q03 = lv.q[3] + first, *__restrict Q04 = lv.q[4] + first, *__restrict Q05 = lv.q[5] + first;
  const float *__restrict Q10 = lv.q[6] + first, *__restrict Q11 = lv.q[7] + first, *__restrict Q12 = lv.q[8] + first;
  const float *__restrict Q13 = lv.q[9] + first, *__restrict Q14 = lv.q[10] + first, *__restrict Q15 = lv.q[11] + first;
  const float *__restrict Q20 = lv.q[12] + first, *__restrict Q21 = lv.q[13] + first, *__restrict Q22 = lv.q[14] + first;
  const float *__restrict Q23 = lv.q[15] + first, *__restrict Q24 = lv.q[16] + first, *__restrict Q25 = lv.q[17] + first;
  float rr = 0, rg = 0, rb = 0, er = 0, eg = 0, eb = 0;
#pragma omp simd reduction(+ : rr, rg, rb, er, eg, eb)
  for (int j = 0; j < n; ++j) {
    const float cx = CX[j], cy = CY[j], cz = CZ[j], ext = EXT[j];
    const float a = nx * cx + ny * cy + nz * cz, b = vx * cx + vy * cy + vz * cz;
    const float len2Min = 2.0f + 2.0f * (b - ext), s = 2.0f + 2.0f * b, sc = s > 1e-6f ? s : 1e-6f, sq = __builtin_sqrtf(sc);
    // rhoH = ext / sqrt(len2Min) is compared squared, times len2Min (> 1e-3 where taken): no root, no division.
    const float lm = len2Min > 1e-6f ? len2Min : 1e-6f, ext2 = ext * ext, xk = 2.0f * narrow + 1.0f;
    const float u = nv + a;
    // t = 1 - (1 - a^2) (n.h)^2 = sin^2 theta_h + a^2 (n.h)^2 at c, times s = |v + c|^2: sin^2 from
    // |n x (v + c)|^2 (no cancellation near the peak), |v + c|^2 - u^2 = that + (1 - |c|^2): c lies inside the sphere.
    const float wx = nxvx + (ny * cz - nz * cy), wy = nxvy + (nz * cx - nx * cz), wz = nxvz + (nx * cy - ny * cx);
    const float ts = wx * wx + wy * wy + wz * wz + (1.0f - (cx * cx + cy * cy + cz * cz)) + a2 * u * u;
    const float tsc = ts > 1e-30f * sc ? ts : 1e-30f * sc;
    // G(a) = a V(a) = 0.5 a / (a c1 + n.v g(a)), g = sqrt((1 - alpha^2) a^2 + alpha^2).
    const float gg = __builtin_sqrtf((1.0f - a2) * a * a + a2), den = a * c1 + nv * gg;
    // One division for 1 / sqrt(s), 1 / (t s), 1 / g and 1 / den (each the product's reciprocal times the others).
    const float p01 = sq * tsc, p23 = gg * den, rAll = 1.0f / (p01 * p23), r01 = p23 * rAll, r23 = p01 * rAll;
    const float rs = tsc * r01, its = sq * r01, rgg = den * r23, rden = gg * r23;
    const float rs2 = rs * rs;
    const int take = (a - ext > margin) & (len2Min > 1e-3f) & (narrow * narrow * ext2 <= widest * widest * lm) &
                     ((narrow * narrow * ext2 <= a2 * lm) | (u * rs * lm <= lm - 0.5f * xk * xk * ext2));
    // 2: every texel centre below the horizon, where the centre sums add 0 (uncutSums clamps n.l).
    taken[j] = take | ((a + ext < -margin) << 1);
    // n.h at c and its derivatives in (a, b) (kernelJets): nh = u R, R = (2 + 2b)^-1/2.
    const float rs3 = rs * rs2;
    const float hv = u * rs, ha = rs, hb = -u * rs3, hab = -rs3, hbb = 3.0f * u * rs3 * rs2;
    const float am1 = a2 - 1.0f;
    const float ta = am1 * 2.0f * hv * ha, tb = am1 * 2.0f * hv * hb, taa = am1 * 2.0f * ha * ha;
    const float tab = am1 * 2.0f * (ha * hb + hv * hab), tbb = am1 * 2.0f * (hb * hb + hv * hbb);
    const float it = sc * its, D0 = cd * it * it, D1 = -2.0f * D0 * it, D2 = 6.0f * D0 * it * it;
    const float dv = D0, da = D1 * ta, db = D1 * tb, daa = D2 * ta * ta + D1 * taa, dab = D2 * ta * tb + D1 * tab, dbb = D2 * tb * tb + D1 * tbb;
    const float gg1 = (1.0f - a2) * a * rgg, gg2 = (1.0f - a2) * a2 * rgg * rgg * rgg;
    const float den1 = c1 + nv * gg1, den2 = nv * gg2;
    const float G = 0.5f * a * rden, G1 = 0.5f * (den - a * den1) * rden * rden,
                G2 = 0.5f * (-a * den2 * den - 2.0f * den1 * (den - a * den1)) * rden * rden * rden;
    const float k1v = dv * G, k1a = da * G + dv * G1, k1b = db * G, k1aa = daa * G + 2.0f * da * G1 + dv * G2, k1ab = dab * G + db * G1,
                k1bb = dbb * G;
    // v.h = sqrt((1 + b) / 2) = sqrt(s) / 2, its derivative 1 / (4 v.h) = rs / 2.
    const float vh = 0.5f * sq, vh1 = 0.5f * rs, vh2 = -vh1 * vh1 * vh1 * 4.0f;
    const float xx = 1.0f - vh, x2 = xx * xx, p = x2 * x2 * xx, p1 = -5.0f * x2 * x2 * vh1, p2 = 20.0f * x2 * xx * vh1 * vh1 - 5.0f * x2 * x2 * vh2;
    const float k5v = k1v * p, k5a = k1a * p, k5b = k1b * p + k1v * p1, k5aa = k1aa * p, k5ab = k1ab * p + k1a * p1,
                k5bb = k1bb * p + 2.0f * k1b * p1 + k1v * p2;
    // Per channel: F0 k1 + (1 - F0) k5 against the leaf's moments (written out so that the loop vectorises).
#define SHADELAB_LEAF_CHANNEL(ch, out, eout)                                                                                             \
  {                                                                                                                                      \
    const float F = f##ch[j], mx = m##ch##x[j], my = m##ch##y[j], mz = m##ch##z[j];                                                      \
    const float dA = nx * mx + ny * my + nz * mz, dB = vx * mx + vy * my + vz * mz;                                                      \
    const float q0 = Q##ch##0[j], q1 = Q##ch##1[j], q2 = Q##ch##2[j], q3 = Q##ch##3[j], q4 = Q##ch##4[j], q5 = Q##ch##5[j];            \
    const float dAA = nn0 * q0 + nn1 * q1 + nn2 * q2 + nn3 * q3 + nn4 * q4 + nn5 * q5;                                                   \
    const float dAB = nv0 * q0 + nv1 * q1 + nv2 * q2 + nv3 * q3 + nv4 * q4 + nv5 * q5;                                                   \
    const float dBB = vv0 * q0 + vv1 * q1 + vv2 * q2 + vv3 * q3 + vv4 * q4 + vv5 * q5;                                                   \
    const float g = g##ch, h = 1.0f - g##ch;                                                                                             \
    out = (g * k1v + h * k5v) * F + (g * k1a + h * k5a) * dA + (g * k1b + h * k5b) * dB + 0.5f * (g * k1aa + h * k5aa) * dAA +            \
          (g * k1ab + h * k5ab) * dAB + 0.5f * (g * k1bb + h * k5bb) * dBB;                                                               \
    eout = F * a + dA;                                                                                                                    \
  }
    float r0, r1, r2, e0, e1, e2;
    SHADELAB_LEAF_CHANNEL(0, r0, e0)
    SHADELAB_LEAF_CHANNEL(1, r1, e1)
    SHADELAB_LEAF_CHANNEL(2, r2, e2)
#undef SHADELAB_LEAF_CHANNEL
    rr += take ? r0 : 0.0f, rg += take ? r1 : 0.0f, rb += take ? r2 : 0.0f;
    er += take ? e0 : 0.0f, eg += take ? e1 : 0.0f, eb += take ? e2 : 0.0f;
  }
  acc[0] = rr, acc[1] = rg, acc[2] = rb, acc[3] = er, acc[4] = eg, acc[5] = eb;
}
// The cells of cut texels (addCutTexel's, above the horizon), gathered so that their kernels
// are summed many at once: ggxSpecular's D V F (n.l) in double, as S1 and S5 (ggxFullIntegral),
// and E. acc = S1 rgb, S5 rgb, E rgb, added to.
constexpr int kCellBatch = 256;  // at least kTableGrid^2: one texel's grid at once
struct CellBatch {
  double x[kCellBatch], y[kCellBatch], z[kCellBatch], w[kCellBatch], r[kCellBatch], g[kCellBatch], b[kCellBatch];
  int n = 0;
};
struct CellConsts {
  double nx, ny, nz, vx, vy, vz, nv, a2, sqVis0, nxvx, nxvy, nxvz;
};
__attribute__((noinline, SHADELAB_SIMD_CLONES)) void cellSums(const CellConsts& k, const CellBatch& c, double* acc) {
  const double nx = k.nx, ny = k.ny, nz = k.nz, vx = k.vx, vy = k.vy, vz = k.vz, nv = k.nv, a2 = k.a2, sqVis0 = k.sqVis0;
  const double nxvx = k.nxvx, nxvy = k.nxvy, nxvz = k.nxvz, cd = a2 / conv::kPiD;
  double s1r = 0, s1g = 0, s1b = 0, s5r = 0, s5g = 0, s5b = 0, er = 0, eg = 0, eb = 0;
#pragma omp simd reduction(+ : s1r, s1g, s1b, s5r, s5g, s5b, er, eg, eb)
  for (int j = 0; j < c.n; ++j) {
    const double dx = c.x[j], dy = c.y[j], dz = c.z[j];
    const double nl = nx * dx + ny * dy + nz * dz, vl = vx * dx + vy * dy + vz * dz;
    const double hx = vx + dx, hy = vy + dy, hz = vz + dz, len2 = hx * hx + hy * hy + hz * hz;
    const int open = len2 > 1e-24;  // |v + l| > 1e-12, as ggxSpecular
    const double rl2 = 1.0 / (open ? len2 : 1.0), rl = __builtin_sqrt(rl2);
    // n.h, v.h and |n x h|^2 from v + l (ggxSpecular's h = (v + l) / |v + l|).
    const double nh = (nv + nl) * rl, vh = (1.0 + vl) * rl;
    const double cx = nxvx + (ny * dz - nz * dy), cy = nxvy + (nz * dx - nx * dz), cz = nxvz + (nx * dy - ny * dx);
    const double t = (cx * cx + cy * cy + cz * cz) * rl2 + a2 * nh * nh;
    const double den = t * t * (nl * sqVis0 + nv * __builtin_sqrt(nl * nl * (1.0 - a2) + a2));
    const int ok = open & (nh > 0.0) & (nl > 0.0) & (den > 0.0);
    const double kv = ok ? 0.5 * cd * nl * c.w[j] / (ok ? den : 1.0) : 0.0;
    const double x0 = 1.0 - vh, x = x0 < 0.0 ? 0.0 : (x0 > 1.0 ? 1.0 : x0), x2 = x * x, fc = x2 * x2 * x;
    const double ew = nl > 0.0 ? nl * c.w[j] : 0.0;
    const double lr = c.r[j], lg = c.g[j], lb = c.b[j];
    s1r += kv * lr, s1g += kv * lg, s1b += kv * lb;
    s5r += kv * fc * lr, s5g += kv * fc * lg, s5b += kv * fc * lb;
    er += ew * lr, eg += ew * lg, eb += ew * lb;
  }
  acc[0] += s1r, acc[1] += s1g, acc[2] += s1b, acc[3] += s5r, acc[4] += s5g, acc[5] += s5b, acc[6] += er, acc[7] += eg, acc[8] += eb;
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC pop_options
#endif
}  // namespace

GgxFullIntegralTree::GgxFullIntegralTree(TexelField src) : src_(std::move(src)) {
  const size_t n = src_.size();
  // Fresh arrays resized (their pages zeroed) a thread each and filled by all, as DirectionTree's.
  std::vector<glm::dvec3> dirs;
  std::vector<glm::vec3> flux;
#pragma omp parallel for schedule(dynamic, 1)
  for (int a = 0; a < 2; ++a) a == 0 ? dirs.resize(n) : flux.resize(n);
#pragma omp parallel for schedule(static)
  for (size_t i = 0; i < n; ++i) {
    dirs[i] = glm::dvec3(src_.dx[i], src_.dy[i], src_.dz[i]);
    flux[i] = glm::vec3(src_.lr[i], src_.lg[i], src_.lb[i]);
  }
  tree_ = DirectionTree(dirs, flux, src_.omega);
  const auto& moments = tree_.moments();
  const auto& nodes = tree_.nodes();
  central_.resize(moments.size());
  halfAngle_.resize(nodes.size());
#pragma omp parallel for schedule(static)
  for (size_t at = 0; at < moments.size(); ++at) {
    const DirectionTree::Moments& m = moments[at];
    Central k{};
    const glm::dvec3 c = m.omega > 0.0 ? m.omegaMoment / m.omega : glm::dvec3(0.0, 1.0, 0.0);
    for (int i = 0; i < 3; ++i) k.c[i] = float(c[i]);
    k.omega = float(m.omega);
    for (int ch = 0; ch < 3; ++ch) {
      const double F = m.flux[ch];
      const glm::dvec3 M = m.moment[ch];
      const glm::dmat3 Q = m.second[ch] - glm::outerProduct(c, M) - glm::outerProduct(M, c) + F * glm::outerProduct(c, c);
      const glm::dvec3 Mc = M - F * c;
      k.f[ch] = float(F);
      for (int i = 0; i < 3; ++i) k.m[ch][i] = float(Mc[i]);
      const double q[6] = {Q[0][0], Q[1][1], Q[2][2], Q[0][1], Q[0][2], Q[1][2]};
      for (int i = 0; i < 6; ++i) k.q[ch][i] = float(q[i]);
    }
    central_[at] = k;
    const DirectionTree::Node& nd = nodes[at];
    halfAngle_[at] = nd.cosHalf < 0 ? float(conv::kPiD) : float(std::atan2(double(nd.sinHalf), double(nd.cosHalf)));
  }
#pragma omp parallel for schedule(dynamic, 1)
  for (int a = 0; a < 3; ++a) {
    const std::vector<double>& from = a == 0 ? tree_.x : (a == 1 ? tree_.y : tree_.z);
    (a == 0 ? x_ : (a == 1 ? y_ : z_)).assign(from.begin(), from.end());
  }
  std::vector<uint32_t> leafNodes;
  for (uint32_t at = 0; at < nodes.size(); ++at)
    if (nodes[at].child == 0) leafNodes.push_back(at);
  std::sort(leafNodes.begin(), leafNodes.end(), [&](uint32_t a, uint32_t b) { return nodes[a].first < nodes[b].first; });
  const size_t nl = leafNodes.size();
  Leaves& lv = leaves_;
  for (auto* a : {&lv.cx, &lv.cy, &lv.cz, &lv.extent}) a->resize(nl);
  for (auto& a : lv.f) a.resize(nl);
  for (auto& a : lv.m) a.resize(nl);
  for (auto& a : lv.q) a.resize(nl);
  lv.first.resize(nl), lv.count.resize(nl);
#pragma omp parallel for schedule(static)
  for (size_t l = 0; l < nl; ++l) {
    const DirectionTree::Node& nd = nodes[leafNodes[l]];
    const Central& k = central_[leafNodes[l]];
    lv.cx[l] = k.c[0], lv.cy[l] = k.c[1], lv.cz[l] = k.c[2];
    // The widest angle of a texel centre (as the float texels read) from the centroid's direction, widened for rounding.
    const glm::dvec3 c = glm::normalize(glm::dvec3(k.c[0], k.c[1], k.c[2]));
    double cosMin = 1.0;
    for (uint32_t i = nd.first; i < nd.first + nd.count; ++i) cosMin = std::min(cosMin, c.x * x_[i] + c.y * y_[i] + c.z * z_[i]);
    // |d - c| <= that angle + (1 - |c|): a bound on |n . (d - c)| for any unit n.
    lv.extent[l] = float(std::acos(std::clamp(cosMin, -1.0, 1.0)) + (1.0 - glm::length(glm::dvec3(k.c[0], k.c[1], k.c[2]))) + 1e-5);
    for (int ch = 0; ch < 3; ++ch) {
      lv.f[ch][l] = k.f[ch];
      for (int i = 0; i < 3; ++i) lv.m[3 * ch + i][l] = k.m[ch][i];
      for (int i = 0; i < 6; ++i) lv.q[6 * ch + i][l] = k.q[ch][i];
    }
    lv.first[l] = nd.first, lv.count[l] = nd.count;
  }
  if (src_.isEquirect()) {
    const int w = src_.width(), h = src_.height();
    for (int m = 1; m <= kTableGrid; ++m) {
      // TexelField::subdivide's arithmetic, so that a cell here is the cell there.
      const double dPhi = 2.0 * conv::kPiD / (double(w) * m), dTheta = conv::kPiD / (double(h) * m);
      std::vector<double>& col = colTrig_[m];
      std::vector<double>& row = rowTrig_[m];
      col.resize(2 * size_t(w) * m), row.resize(3 * size_t(h) * m);
#pragma omp parallel for schedule(static)
      for (int x = 0; x < w; ++x)
        for (int a = 0; a < m; ++a) {
          const double phi = (x * m + a + 0.5) * dPhi - conv::kPiD;
          col[2 * (size_t(x) * m + a)] = std::sin(phi), col[2 * (size_t(x) * m + a) + 1] = std::cos(phi);
        }
#pragma omp parallel for schedule(static)
      for (int y = 0; y < h; ++y) {
        double cosTop = std::cos(y * m * dTheta);
        for (int b = 0; b < m; ++b) {
          const double t0 = (y * m + b) * dTheta, theta = t0 + 0.5 * dTheta;
          const double cosBottom = std::cos(t0 + dTheta);
          double* r = &row[3 * (size_t(y) * m + b)];
          r[0] = std::sin(theta), r[1] = std::cos(theta), r[2] = (cosTop - cosBottom) * dPhi;
          cosTop = cosBottom;
        }
      }
    }
  }
  firstLeaf_.resize(nodes.size()), leafCount_.resize(nodes.size());
  for (uint32_t at = 0; at < nodes.size(); ++at) {
    const auto lo = std::lower_bound(lv.first.begin(), lv.first.end(), nodes[at].first);
    const auto hi = std::lower_bound(lv.first.begin(), lv.first.end(), nodes[at].first + nodes[at].count);
    firstLeaf_[at] = uint32_t(lo - lv.first.begin()), leafCount_[at] = uint32_t(hi - lo);
  }
}

FullIntegral GgxFullIntegralTree::operator()(glm::dvec3 n, glm::dvec3 v, glm::dvec3 f0, double alpha, int q) const {
  FullIntegral out{glm::dvec3(0.0), glm::dvec3(0.0)};
  const double nv = glm::dot(n, v);
  if (!(nv > 0.0) || tree_.nodes().empty()) return out;
  const Peak peak = peakOf(src_, alpha, q);
  const double a2 = alpha * alpha;
  // Nodes below this n.l hold no texel that adds anything (no texel reaches further than its
  // half diagonal from its centre); above `cut`, none the horizon may cut.
  const double below = -1.01 * src_.halfDiagonal(), cut = std::max(0.0, double(peak.straddle));
  const double tol = kTreeTolerance / q;
  constexpr double kNarrow = 3.0, kWidest = 0.25;  // a node's extent in h against the kernel's local width (rad), at most
  // A leaf's extent in h against the kernel's local width, at most (q 1; q^(1/4) times narrower at
  // q): on the default view at roughness 0.4 the tree read 1.8e-4 (6), 4e-5 (8) and 1.0e-5 (10,
  // 12, 24: every leaf summed texel by texel) off the brute force at worst.
  constexpr double kLeafNarrow = 12.0;
  constexpr uint32_t kDirect = 2048;  // texels: a node this small costs less summed texel by texel (vectorised) than expanded
  const auto& nodes = tree_.nodes();

  // Whether node nd may be summed from its moments (bmin: its least v.l); `uncut` is set to
  // whether its cone bounds rule out every texel the brute force cuts for the peak. With
  // uncutOnly, only `uncut` is wanted: where alpha alone rules the cut out, h's angle (an acos)
  // is not taken; without it, only the answer is (`uncut` then left false where the node is too
  // wide for any lobe: kWidest, again without the acos).
  auto smooth = [&](uint32_t at, double bmin, bool& uncut, bool uncutOnly) {
    uncut = false;
    const DirectionTree::Node& nd = nodes[at];
    const double len2 = 2.0 + 2.0 * bmin;
    if (nd.cosHalf < 0 || !(len2 > 1e-12)) return false;
    const glm::dvec3 axis(nd.axis[0], nd.axis[1], nd.axis[2]), hc = v + axis;
    const double lc = glm::length(hc);
    if (!(lc > 1e-9)) return false;
    if (uncutOnly && a2 * len2 >= 1.001 * double(peak.alphaLimit2)) {
      uncut = true;
      return false;
    }
    const double rhoH = double(halfAngle_[at]) / std::sqrt(len2);
    if (!uncutOnly && rhoH * kNarrow > kWidest) return false;
    // Narrow against alpha alone and alpha rules the cut out: the answer below, without the acos.
    if (!uncutOnly && a2 * len2 >= 1.001 * double(peak.alphaLimit2) && rhoH * kNarrow <= std::min(alpha, kWidest)) {
      uncut = true;
      return true;
    }
    const double thetaMin = std::max(0.0, std::acos(std::clamp(glm::dot(n, hc) / lc, -1.0, 1.0)) - rhoH);
    const double s = std::sin(thetaMin);
    uncut = a2 * len2 >= 1.001 * double(peak.alphaLimit2) || thetaMin >= 0.5 * conv::kPiD || s * s * len2 >= 1.001 * double(peak.coneK2);
    return uncut && rhoH * kNarrow <= std::min(std::max(alpha, 0.5 * thetaMin), kWidest);
  };
  const bool noHorizonCut = peak.straddle < 0.0f;
  // The node's sum by the kernels' expansion about its solid angle's centroid c, in (n.l, v.l).
  // x^T Q y for the symmetric Q (entries xx, yy, zz, xy, xz, yz) is the dot product of Q's entries
  // with these, for (x, y) = (n, n), (n, v) and (v, v): once a pixel, not once a node.
  const double nn6[6] = {n.x * n.x, n.y * n.y, n.z * n.z, 2.0 * n.x * n.y, 2.0 * n.x * n.z, 2.0 * n.y * n.z};
  const double nv6[6] = {n.x * v.x, n.y * v.y, n.z * v.z, n.x * v.y + n.y * v.x, n.x * v.z + n.z * v.x, n.y * v.z + n.z * v.y};
  const double vv6[6] = {v.x * v.x, v.y * v.y, v.z * v.z, 2.0 * v.x * v.y, 2.0 * v.x * v.z, 2.0 * v.y * v.z};
  auto expand = [&](uint32_t at) {
    const Central& k = central_[at];
    Jet k1, k5;
    kernelJets(n.x * k.c[0] + n.y * k.c[1] + n.z * k.c[2], v.x * k.c[0] + v.y * k.c[1] + v.z * k.c[2], nv, alpha, k1, k5);
    glm::dvec3 r;
    for (int ch = 0; ch < 3; ++ch) {
      const float *q = k.q[ch], *m = k.m[ch];
      const double dA = n.x * m[0] + n.y * m[1] + n.z * m[2], dB = v.x * m[0] + v.y * m[1] + v.z * m[2];
      double dAA = 0.0, dAB = 0.0, dBB = 0.0;
      for (int i = 0; i < 6; ++i) dAA += nn6[i] * q[i], dAB += nv6[i] * q[i], dBB += vv6[i] * q[i];
      // F0 k1 + (1 - F0) k5, summed against the node's moments.
      const double g = f0[ch], h = 1.0 - g;
      r[ch] = (g * k1.v + h * k5.v) * double(k.f[ch]) + (g * k1.a + h * k5.a) * dA + (g * k1.b + h * k5.b) * dB +
              0.5 * (g * k1.aa + h * k5.aa) * dAA + (g * k1.ab + h * k5.ab) * dAB + 0.5 * (g * k1.bb + h * k5.bb) * dBB;
    }
    return r;
  };
  auto l1 = [](glm::dvec3 x) { return std::abs(x.x) + std::abs(x.y) + std::abs(x.z); };
  // The texels [first, first + count) of the tree's order as the brute force sums them: centre
  // sums in float (vectorised, the texels it cuts masked off), then each texel it cuts as it cuts it.
  const CentreConsts consts{float(n.x), float(n.y), float(n.z), float(v.x), float(v.y), float(v.z), float(nv), float(a2), peak.coneK2,
                            peak.alphaLimit2, peak.straddle};
  const float *X = x_.data(), *Y = y_.data(), *Z = z_.data(), *LR = tree_.r.data(), *LG = tree_.g.data(), *LB = tree_.b.data();
  // A node none of whose texels the brute force cuts (its cone bounds rule out the peak's cut,
  // the horizon's cut band does not apply, no texel opposite v), leaf by leaf: each leaf wholly
  // above the horizon (by a margin over float's rounding of n.l) and narrow enough by its
  // expansion (leafExpansions), the rest, in runs of neighbouring leaves, by uncutSums.
  constexpr double kLitMargin = 1e-5;
  const double narrow = kLeafNarrow * std::sqrt(std::sqrt(double(q)));
  const glm::dvec3 nxv = glm::cross(n, v);
  LeafConsts lc{float(n.x), float(n.y), float(n.z), float(v.x), float(v.y), float(v.z), float(nv), float(alpha), float(a2),
                float(std::sqrt(nv * nv * (1.0 - a2) + a2)), float(narrow), float(kWidest), float(kLitMargin), {}, {}, {}, {}, {}};
  for (int i = 0; i < 3; ++i) lc.f0[i] = float(f0[i]), lc.nxv[i] = float(nxv[i]);
  for (int i = 0; i < 6; ++i) lc.nn6[i] = float(nn6[i]), lc.nv6[i] = float(nv6[i]), lc.vv6[i] = float(vv6[i]);
  LeafArrays la{leaves_.cx.data(), leaves_.cy.data(), leaves_.cz.data(), leaves_.extent.data(), {}, {}, {}};
  for (int i = 0; i < 3; ++i) la.f[i] = leaves_.f[i].data();
  for (int i = 0; i < 9; ++i) la.m[i] = leaves_.m[i].data();
  for (int i = 0; i < 18; ++i) la.q[i] = leaves_.q[i].data();
  // Short runs (most hold 17 to 64 texels, where uncutSums' set-up and reductions cost about as
  // much as its loop) are copied together and summed in one call.
  constexpr uint32_t kGather = 1024, kShortRun = 256;  // 24 KiB: the copies stay in L1
  const std::unique_ptr<float[]> gather(new float[6 * size_t(kGather)]);  // not zeroed: only what is copied is read
  float *GX = gather.get(), *GY = GX + kGather, *GZ = GY + kGather, *GR = GZ + kGather, *GG = GR + kGather, *GB = GG + kGather;
  uint32_t gathered = 0;
  auto uncutRun = [&](uint32_t first, uint32_t texels, glm::dvec3& radiance, glm::dvec3& e) {
    float acc[9];
    uncutSums(consts, X + first, Y + first, Z + first, LR + first, LG + first, LB + first, int(texels), acc);
    radiance += f0 * glm::dvec3(acc[0], acc[1], acc[2]) + (glm::dvec3(1.0) - f0) * glm::dvec3(acc[3], acc[4], acc[5]);
    e += glm::dvec3(acc[6], acc[7], acc[8]);
  };
  auto flushGathered = [&](glm::dvec3& radiance, glm::dvec3& e) {
    if (gathered == 0) return;
    float acc[9];
    uncutSums(consts, GX, GY, GZ, GR, GG, GB, int(gathered), acc);
    radiance += f0 * glm::dvec3(acc[0], acc[1], acc[2]) + (glm::dvec3(1.0) - f0) * glm::dvec3(acc[3], acc[4], acc[5]);
    e += glm::dvec3(acc[6], acc[7], acc[8]);
    gathered = 0;
  };
  // The leaves [l0, l0 + count): as many neighbouring nodes' at once as fit a batch.
  auto leafSums = [&](uint32_t l0, uint32_t count, glm::dvec3& radiance, glm::dvec3& e) {
    int taken[kDirect];
    float acc[9];
    leafExpansions(lc, la, int(l0), int(count), taken, acc);
    radiance += glm::dvec3(acc[0], acc[1], acc[2]), e += glm::dvec3(acc[3], acc[4], acc[5]);
    // The rest in runs of neighbouring leaves, those wholly below the horizon left out (half of a
    // node the horizon crosses: the most texels uncutSums read on lessons 27 and 28).
    for (uint32_t l = 0; l < count;) {
      if (taken[l]) {
        ++l;
        continue;
      }
      uint32_t end = l + 1;
      while (end < count && !taken[end]) ++end;
      const uint32_t first = leaves_.first[l0 + l], texels = leaves_.first[l0 + end - 1] + leaves_.count[l0 + end - 1] - first;
      if (texels >= kShortRun) {
        uncutRun(first, texels, radiance, e);
      } else {
        if (gathered + texels > kGather) flushGathered(radiance, e);
        std::copy(X + first, X + first + texels, GX + gathered), std::copy(Y + first, Y + first + texels, GY + gathered);
        std::copy(Z + first, Z + first + texels, GZ + gathered), std::copy(LR + first, LR + first + texels, GR + gathered);
        std::copy(LG + first, LG + first + texels, GG + gathered), std::copy(LB + first, LB + first + texels, GB + gathered);
        gathered += texels;
      }
      l = end;
    }
    flushGathered(radiance, e);
  };
  // Nodes that leafDirect takes are mostly neighbours in the tree's order (the traversal is depth
  // first), and most hold few leaves, where a call's set-up and reductions cost more than its
  // loop: their leaves are summed together (in pass 1 nothing reads the sums before its end).
  uint32_t pendFirst = 0, pendCount = 0;
  auto flushLeaves = [&](glm::dvec3& radiance, glm::dvec3& e) {
    if (pendCount > 0) leafSums(pendFirst, pendCount, radiance, e);
    pendCount = 0;
  };
  auto leafDirect = [&](uint32_t at, glm::dvec3& radiance, glm::dvec3& e) {
    const uint32_t l0 = firstLeaf_[at], count = leafCount_[at];
    // The stack takes child + 1 before child: a node's leaves mostly end where the pending ones begin.
    const bool before = l0 + count == pendFirst, after = pendFirst + pendCount == l0;
    if (pendCount > 0 && (!(before || after) || pendCount + count > kDirect)) flushLeaves(radiance, e);
    if (pendCount == 0 || before) pendFirst = l0;
    pendCount += count;
  };
  // The cut texels as addCutTexel cuts them, their cells summed in batches (cellSums).
  static_assert(kCellBatch >= kTableGrid * kTableGrid, "a texel's grid fits a batch");
  CellBatch cells;
  double cellAcc[9] = {};
  const CellConsts cc{n.x, n.y, n.z, v.x, v.y, v.z, nv, a2, std::sqrt(nv * nv * (1.0 - a2) + a2), nxv.x, nxv.y, nxv.z};
  auto cutTexel = [&](size_t i) {
    auto add = [&](glm::dvec3 l, double omega, glm::dvec2 at) {
      if (!(glm::dot(n, l) > 0.0)) return;
      const glm::dvec3 L = src_.radianceAt(i, at);
      if (cells.n == kCellBatch) cellSums(cc, cells, cellAcc), cells.n = 0;
      const int k = cells.n++;
      cells.x[k] = l.x, cells.y[k] = l.y, cells.z[k] = l.z, cells.w[k] = omega, cells.r[k] = L.x, cells.g[k] = L.y, cells.b[k] = L.z;
    };
    const glm::dvec3 l0(src_.dx[i], src_.dy[i], src_.dz[i]), h0 = v + l0;
    const double h0len = glm::length(h0);
    const int m = peak.straddles(float(glm::dot(n, l0))) ? 0 : peak.grid(h0len > 1e-12 ? glm::dot(n, h0) / h0len : 1.0, h0len);
    if (m > 0 && m <= kTableGrid && src_.isEquirect()) {
      const int x = int(i % size_t(src_.width())), y = int(i / size_t(src_.width()));
      const double *cs = colTrig_[m].data() + 2 * (size_t(x) * m), *rs = rowTrig_[m].data() + 3 * (size_t(y) * m);
      glm::dvec3 L[kTableGrid * kTableGrid];
      src_.gridRadiance(i, m, L);
      if (cells.n + m * m > kCellBatch) cellSums(cc, cells, cellAcc), cells.n = 0;
      for (int b = 0; b < m; ++b)
        for (int a = 0; a < m; ++a) {
          const double lx = rs[3 * b] * cs[2 * a], ly = rs[3 * b + 1], lz = -rs[3 * b] * cs[2 * a + 1];
          if (!(n.x * lx + n.y * ly + n.z * lz > 0.0)) continue;
          const int k = cells.n++;
          const glm::dvec3& c = L[b * m + a];
          cells.x[k] = lx, cells.y[k] = ly, cells.z[k] = lz, cells.w[k] = rs[3 * b + 2], cells.r[k] = c.x, cells.g[k] = c.y, cells.b[k] = c.z;
        }
    } else if (m > 0) {
      src_.subdivide(i, m, add);
    } else {
      src_.refine(i, [&](glm::dvec3 l, double half) {
        const glm::dvec3 h = v + l;
        const double len = glm::length(h);
        return peak.split(glm::dot(n, l), len > 1e-12 ? glm::dot(n, h) / len : 1.0, len, half);
      }, add);
    }
  };
  auto direct = [&](uint32_t first, uint32_t count, glm::dvec3& radiance, glm::dvec3& e) {
    int cutFlag[kDirect];
    float acc[9];
    const int cuts = centreSums(consts, X + first, Y + first, Z + first, LR + first, LG + first, LB + first, int(count), cutFlag, acc);
    const float s1r = acc[0], s1g = acc[1], s1b = acc[2], s5r = acc[3], s5g = acc[4], s5b = acc[5], er = acc[6], eg = acc[7], eb = acc[8];
    radiance += f0 * glm::dvec3(s1r, s1g, s1b) + (glm::dvec3(1.0) - f0) * glm::dvec3(s5r, s5g, s5b);
    e += glm::dvec3(er, eg, eb);
    // A cut texel whose centre lies more than its half diagonal below the horizon adds nothing: skipped.
    // The flags are read 16 at a time (most blocks hold none) and no further than the last one.
    constexpr uint32_t kBlock = 16;
    int left = cuts;
    for (uint32_t j0 = 0; left > 0 && j0 < count; j0 += kBlock) {
      const uint32_t j1 = std::min(count, j0 + kBlock);
      int any = 0;
      for (uint32_t j = j0; j < j1; ++j) any |= cutFlag[j];
      if (any == 0) continue;
      for (uint32_t j = j0; j < j1; ++j) {
        if (!cutFlag[j]) continue;
        --left;
        if (n.x * X[first + j] + n.y * Y[first + j] + n.z * Z[first + j] > below) cutTexel(tree_.source[first + j]);
      }
    }
  };

  // The first pass (coarse: it reads no texel) sets the scale of the second one's floor.
  struct Entry {
    uint32_t at;
    bool known;
    glm::dvec3 sum;
  };
  std::vector<Entry> stack;
  stack.reserve(256);
  double scale = 0.0;
  for (int pass = 0; pass < 2; ++pass) {
    const double floorPerSr = tol * scale / (2.0 * conv::kPiD);
    glm::dvec3 radiance(0.0), e(0.0);
    stack.clear();
    stack.push_back({0, false, glm::dvec3(0.0)});
    while (!stack.empty()) {
      const Entry en = stack.back();
      stack.pop_back();
      const DirectionTree::Node& nd = nodes[en.at];
      double amin, amax, bmin, bmax;
      coneRange(nd, n, amin, amax);
      if (amax <= below) continue;
      coneRange(nd, v, bmin, bmax);
      bool uncut = false;
      if (pass == 1 && nd.count <= kDirect) {
        smooth(en.at, bmin, uncut, true);
        const bool above = amin > cut + kLitMargin;
        if (uncut && (above || noHorizonCut) && bmin > -1.0 + kLitMargin) leafDirect(en.at, radiance, e);
        else direct(nd.first, nd.count, radiance, e);
        continue;
      }
      if (amin > cut && smooth(en.at, bmin, uncut, false)) {
        const glm::dvec3 own = en.known ? en.sum : expand(en.at);
        if (pass == 0) {
          radiance += own;
          continue;
        }
        if (nd.child != 0) {
          const glm::dvec3 c0 = expand(nd.child), c1 = expand(nd.child + 1);
          if (l1(own - c0 - c1) <= tol * l1(c0 + c1) + floorPerSr * double(central_[en.at].omega)) {
            radiance += c0 + c1;
            const Central& k = central_[en.at];
            const double nc = n.x * k.c[0] + n.y * k.c[1] + n.z * k.c[2];
            for (int ch = 0; ch < 3; ++ch) e[ch] += k.f[ch] * nc + n.x * k.m[ch][0] + n.y * k.m[ch][1] + n.z * k.m[ch][2];
            continue;
          }
          stack.push_back({nd.child, true, c0});
          stack.push_back({nd.child + 1, true, c1});
          continue;
        }
      }
      if (nd.child == 0 || (pass == 0 && nd.count <= 4 * kDirect)) continue;  // pass 0 reads no texel and stops early: it only sets a scale
      stack.push_back({nd.child, false, glm::dvec3(0.0)});
      stack.push_back({nd.child + 1, false, glm::dvec3(0.0)});
    }
    flushLeaves(radiance, e);
    if (cells.n > 0) cellSums(cc, cells, cellAcc), cells.n = 0;
    radiance += f0 * glm::dvec3(cellAcc[0], cellAcc[1], cellAcc[2]) + (glm::dvec3(1.0) - f0) * glm::dvec3(cellAcc[3], cellAcc[4], cellAcc[5]);
    e += glm::dvec3(cellAcc[6], cellAcc[7], cellAcc[8]);
    std::fill(cellAcc, cellAcc + 9, 0.0);
    scale = radiance.x + radiance.y + radiance.z;
    out.radiance = radiance, out.irradiance = e;
  }
  return out;
}

}  // namespace shadelab::glossy
