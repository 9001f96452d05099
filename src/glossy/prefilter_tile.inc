// The prefilter's tile filter for one instruction set (prefilter.cpp includes it once a build,
// each inside its own namespace with SHADELAB_TILE_LANES set: 4 for the baseline SSE2 or
// WebAssembly SIMD, 8 for AVX2, 16 for AVX-512, the wider ones under #pragma GCC target). A tile
// is kLanes neighbouring texels, one a lane; every lane does the same float operations in the
// same order in every build, so the builds give the same texels (no FMA contraction: the
// including region turns it off).
constexpr int kLanes = SHADELAB_TILE_LANES;
typedef float F __attribute__((vector_size(4 * kLanes)));
typedef int I __attribute__((vector_size(4 * kLanes)));

inline F splatF(float a) { return F{} + a; }
inline bool anyLane(I m) {
#if SHADELAB_TILE_LANES == 16
  return _mm512_test_epi32_mask((__m512i)m, (__m512i)m) != 0;
#elif SHADELAB_TILE_LANES == 8
  return !_mm256_testz_si256((__m256i)m, (__m256i)m);
#else
  return (m[0] | m[1] | m[2] | m[3]) != 0;
#endif
}

// p[2 i] and p[2 i + 1] at every lane's i: with a hardware gather, each pair as one 64-bit
// element (half the elements of two float gathers), then split into the two.
__attribute__((always_inline)) inline void gatherPairs(const float* p, I i, F& a, F& b) {
#if SHADELAB_TILE_LANES == 16
  // The masked gather, and shuffles for the halves: GCC 12's plain gather and cast read an
  // undefined register (-Wuninitialized).
  const __m512i zero = _mm512_setzero_si512();
  const __m512 lo = _mm512_castsi512_ps(_mm512_mask_i32gather_epi64(zero, 0xff, (__m256i)__builtin_shufflevector(i, i, 0, 1, 2, 3, 4, 5, 6, 7), p, 8));
  const __m512 hi = _mm512_castsi512_ps(_mm512_mask_i32gather_epi64(zero, 0xff, (__m256i)__builtin_shufflevector(i, i, 8, 9, 10, 11, 12, 13, 14, 15), p, 8));
  const __m512i even = _mm512_setr_epi32(0, 2, 4, 6, 8, 10, 12, 14, 16, 18, 20, 22, 24, 26, 28, 30);
  a = (F)_mm512_permutex2var_ps(lo, even, hi), b = (F)_mm512_permutex2var_ps(lo, _mm512_add_epi32(even, _mm512_set1_epi32(1)), hi);
#elif SHADELAB_TILE_LANES == 8
  const __m256i k = (__m256i)i;
  const __m256 lo = _mm256_castsi256_ps(_mm256_i32gather_epi64((const long long*)p, _mm256_castsi256_si128(k), 8));
  const __m256 hi = _mm256_castsi256_ps(_mm256_i32gather_epi64((const long long*)p, _mm256_extracti128_si256(k, 1), 8));
  // shuffle_ps works within 128-bit halves: lanes 0 1 4 5 | 2 3 6 7, put in order by 64-bit pairs.
  a = (F)_mm256_castpd_ps(_mm256_permute4x64_pd(_mm256_castps_pd(_mm256_shuffle_ps(lo, hi, _MM_SHUFFLE(2, 0, 2, 0))), _MM_SHUFFLE(3, 1, 2, 0)));
  b = (F)_mm256_castpd_ps(_mm256_permute4x64_pd(_mm256_castps_pd(_mm256_shuffle_ps(lo, hi, _MM_SHUFFLE(3, 1, 3, 1))), _MM_SHUFFLE(3, 1, 2, 0)));
#else
  const float *p0 = &p[2 * size_t(i[0])], *p1 = &p[2 * size_t(i[1])], *p2 = &p[2 * size_t(i[2])], *p3 = &p[2 * size_t(i[3])];
  a = F{p0[0], p1[0], p2[0], p3[0]}, b = F{p0[1], p1[1], p2[1], p3[1]};
#endif
}

// LobeWeights at every lane's x without a branch: u is clamped where the table is 0.
__attribute__((always_inline)) inline F weightAt(const LobeWeights& lw, F x) {
  const F u0 = x * lw.scale, top = splatF(float(LobeWeights::kSteps + 1));
  const I over = u0 > top;
  const F u = F((over & I(top)) | (~over & I(u0)));
  const I i = __builtin_convertvector(u, I);
  const F t = u - __builtin_convertvector(i, F);
  F a, b;
  gatherPairs(lw.w.data(), i, a, b);
  return a + t * b;
}

// Whether any lane's weight at x may be other than 0 (past the table's end it is exactly 0, so a
// block no lane reaches is skipped with the sums unchanged).
__attribute__((always_inline)) inline bool anyWeight(const LobeWeights& lw, F x) { return anyLane(x * lw.scale < float(LobeWeights::kSteps + 1)); }
__attribute__((always_inline)) inline bool anyWeight(const GgxWeights&, F) { return true; }

__attribute__((always_inline)) inline F weightAt(const GgxWeights& g, F x) {
  const F t = g.a2 + g.b * x, c = 1.0f - x;
  return F(I(c / (t * t)) & I(c > 0.0f));
}

// Running sums of the lanes: radiance times weight, and weight times solid angle.
struct Acc {
  F r{}, g{}, b{}, w{};
};

// One face of a table: its channels' rows (LevelTable), read through plain pointers so that the
// row loop keeps its sums in registers.
struct FaceBlocks {
  const float *x, *y, *z, *r, *g, *b, *o;
  int n;
  FaceBlocks(const LevelTable& t, int face)
      : x(t.ch[face][LevelTable::kX].data()), y(t.ch[face][LevelTable::kY].data()), z(t.ch[face][LevelTable::kZ].data()),
        r(t.ch[face][LevelTable::kR].data()), g(t.ch[face][LevelTable::kG].data()), b(t.ch[face][LevelTable::kB].data()),
        o(t.ch[face][LevelTable::kOmega].data()), n(t.n) {}
};

// Kautz et al. 2000, "A Unified Approach to Prefiltered Environment Maps": the kernel-weighted
// mean of the blocks, for a tile of axes at once (prefilter.cpp says which blocks it reads).
template <class W>
struct TileFilter {
  const Tier* tiers;
  const W& w;
  F ax, ay, az;

  // Block k for the lanes in `use`.
  __attribute__((always_inline)) void add(const FaceBlocks& c, size_t k, I use, Acc& acc) const {
    const F ex = ax - c.x[k], ey = ay - c.y[k], ez = az - c.z[k];
    const F x = 0.5f * (ex * ex + ey * ey + ez * ez);
    if (!anyWeight(w, x)) return;
    const F wt = F(I(weightAt(w, x)) & use);
    acc.r += wt * c.r[k], acc.g += wt * c.g[k], acc.b += wt * c.b[k];
    acc.w += wt * c.o[k];
  }
  // The lanes of `mask` for which block (i, j) of tier T > 0 is near the axis: its centre p on the
  // face plane within acos(cosIn), a.p >= cosIn |p|, squared (no root).
  __attribute__((always_inline)) I inner(int T, int g, int i, int j, I mask) const {
    const float cosIn = tiers[T].cosIn;
    if (cosIn > 1.0f) return I{};
    const int n = tiers[T].table->n;
    const FacePlaneF& f = facePlanesF()[size_t(g)];
    const float s = (2.0f * i + 1.0f) / n - 1.0f, tc = (2.0f * j + 1.0f) / n - 1.0f;
    const glm::vec3 p = f.n + s * f.u + tc * f.v;
    const F d = ax * p.x + ay * p.y + az * p.z;
    return mask & I(d > 0.0f) & I(d * d >= cosIn * cosIn * (1.0f + s * s + tc * tc));
  }
  // Blocks i0 .. i1 of row j of tier top <= 1 on face g, every lane: a block of tier 1 near a
  // lane's axis as its four blocks of tier 0 for that lane.
  __attribute__((always_inline)) void row(int top, int g, int j, int i0, int i1, Acc& acc) const {
    const I all = I{} - 1;
    const FaceBlocks t(*tiers[top].table, g);
    if (top == 0) {
      for (int i = i0; i <= i1; ++i) add(t, size_t(j) * t.n + i, all, acc);
      return;
    }
    const FaceBlocks f(*tiers[0].table, g);
    for (int i = i0; i <= i1; ++i) {
      const I in = inner(1, g, i, j, all);
      if (anyLane(in)) {
        Acc q;
        for (int b = 0; b < 2; ++b) {
          const size_t k = size_t(2 * j + b) * f.n + 2 * i;
          add(f, k, in, q), add(f, k + 1, in, q);
        }
        acc.r += q.r, acc.g += q.g, acc.b += q.b, acc.w += q.w;
        if (!anyLane(~in)) continue;  // every lane read its quarters: the block's weights would be 0
      }
      add(t, size_t(j) * t.n + i, ~in, acc);
    }
  }
  // Block (i, j) of tier T for the lanes in `mask`: whole where it is far from a lane's axis,
  // else as its four blocks of tier T - 1 (any number of tiers).
  void visit(int T, int g, int i, int j, I mask, Acc& acc) const {
    const LevelTable& t = *tiers[T].table;
    I use = mask;
    if (T > 0) {
      const I in = inner(T, g, i, j, mask);
      if (anyLane(in)) {
        use = mask & ~in;
        if (T == 1) {  // as row() sums them
          const FaceBlocks f(*tiers[0].table, g);
          Acc q;
          for (int b = 0; b < 2; ++b) {
            const size_t k = size_t(2 * j + b) * f.n + 2 * i;
            add(f, k, in, q), add(f, k + 1, in, q);
          }
          acc.r += q.r, acc.g += q.g, acc.b += q.b, acc.w += q.w;
        } else {
          for (int q = 0; q < 4; ++q) visit(T - 1, g, 2 * i + (q & 1), 2 * j + (q >> 1), in, acc);
        }
        if (!anyLane(use)) return;  // as in row()
      }
    }
    add(FaceBlocks(t, g), size_t(j) * t.n + i, use, acc);
  }
};

// The lanes' means: tiers[0 .. top], top the coarsest; seamFix false reads face ownFace alone.
template <class W>
__attribute__((always_inline)) inline void filterTileLanes(const Tier* tiers, int top, const W& w, const glm::dvec3* axis, int ownFace,
                                                           bool seamFix, glm::dvec3* out) {
  glm::dvec3 sum = axis[0];
  for (int q = 1; q < kLanes; ++q) sum += axis[q];
  const glm::dvec3 centre = glm::normalize(sum);
  double spread = 0.0;
  for (int q = 0; q < kLanes; ++q) spread = std::max(spread, std::acos(std::clamp(glm::dot(axis[q], centre), -1.0, 1.0)));
  const int n = tiers[top].table->n;
  const double wide = w.theta + 1.4143 / n + spread + 1e-6;
  const bool everywhere = wide >= 0.5 * conv::kPiD;
  const double c2 = everywhere ? 0.0 : std::pow(std::cos(wide), 2);
  // A face lies within acos(1 / sqrt 3) of its normal: one whose normal is further than that from
  // the widened cone holds none of its blocks, and its rows are not tried (a hair wider for rounding).
  const double faceReach = wide + std::acos(1.0 / std::sqrt(3.0)) + 1e-3;
  const double reachCos = faceReach >= conv::kPiD ? -2.0 : std::cos(faceReach);
  TileFilter<W> tf{tiers, w, F{}, F{}, F{}};
  for (int q = 0; q < kLanes; ++q) tf.ax[q] = float(axis[q].x), tf.ay[q] = float(axis[q].y), tf.az[q] = float(axis[q].z);
  // Per lane: r, g, b, w, summed a row at a time in double (a channel's lanes side by side, so
  // that a row's sums are added a vector at a time).
  double lr[kLanes] = {}, lg[kLanes] = {}, lb[kLanes] = {}, lw[kLanes] = {};
  for (int g = 0; g < 6; ++g) {
    if (!seamFix && g != ownFace) continue;
    const FacePlane& f = facePlanes()[size_t(g)];
    const double an = glm::dot(centre, f.n), au = glm::dot(centre, f.u), av = glm::dot(centre, f.v);
    if (!everywhere && an < reachCos) continue;
    int j0 = 0, j1 = n - 1;
    if (!everywhere && !coneRows(an, av, c2, n, j0, j1)) continue;
    for (int j = j0; j <= j1; ++j) {
      const double tc = 2.0 * (j + 0.5) / n - 1.0;
      int i0 = 0, i1 = n - 1;
      double lo, hi;
      if (!everywhere && (!coneChord(au, an + tc * av, 1.0 + tc * tc, c2, lo, hi) || !blockRange(lo, hi, n, i0, i1))) continue;
      Acc acc;  // two, so that the row's stays in registers (the other's address is taken)
      if (top <= 1) {
        tf.row(top, g, j, i0, i1, acc);
      } else {
        Acc deep;
        for (int i = i0; i <= i1; ++i) tf.visit(top, g, i, j, I{} - 1, deep);
        acc = deep;
      }
      for (int q = 0; q < kLanes; ++q) lr[q] += acc.r[q], lg[q] += acc.g[q], lb[q] += acc.b[q], lw[q] += acc.w[q];
    }
  }
  for (int q = 0; q < kLanes; ++q) out[q] = lw[q] > 0.0 ? glm::dvec3(lr[q], lg[q], lb[q]) / lw[q] : glm::dvec3(0.0);
}

// This build's entry points (TileKernels in prefilter.cpp): axis and out hold kLanes each.
__attribute__((noinline)) void tileLobe(const Tier* tiers, int top, const LobeWeights& w, const glm::dvec3* axis, int ownFace, bool seamFix,
                                        glm::dvec3* out) {
  filterTileLanes(tiers, top, w, axis, ownFace, seamFix, out);
}
__attribute__((noinline)) void tileGgx(const Tier* tiers, int top, const GgxWeights& w, const glm::dvec3* axis, int ownFace, bool seamFix,
                                       glm::dvec3* out) {
  filterTileLanes(tiers, top, w, axis, ownFace, seamFix, out);
}
