/// @file walk_kernels.cpp
/// The DDA walks of labeling.cpp: the back walk one by one, and the vector versions (AVX2,
/// AVX-512) of the walks and of their set-up. See walk_kernels.h.
#include "walk_kernels.h"

#include <algorithm>
#include <cstdlib>
#include <limits>

namespace strata::voxel_map::walks {

void walkBack(double tx, double ty, double tz, double dx, double dy, double dz, double len,
              std::int64_t idx, std::int64_t end, std::int64_t mx, std::int64_t my, std::int64_t mz,
              std::uint8_t* labels, int stop, int seen) {
  for (;;) {  // the axis choice of walkScalar without branches (they mispredict here)
    const bool x = tx < ty && tx < tz, y = !(tx < ty) && ty < tz, z = !x && !y;
    idx += x ? mx : (y ? my : mz);
    tx += x ? dx : 0.0;
    ty += y ? dy : 0.0;
    tz += z ? dz : 0.0;
    if (idx == end) break;
    if (std::min(std::min(tx, ty), tz) > len) break;
    const std::uint8_t l = labels[idx];
    labels[idx] = kFree;  // (the labels hold only free marks while the free walks run)
    seen = l ? seen + 1 : 0;
    if (seen >= stop) break;
  }
}

void walkBack(const ObservationLabels::Walks& w, std::size_t i, std::uint8_t* labels, int stop) {
  walkBack(w.tx[i], w.ty[i], w.tz[i], w.dx[i], w.dy[i], w.dz[i], w.len[i], w.idx[i], w.end[i],
           w.mx[i], w.my[i], w.mz[i], labels, stop, 0);
}

#ifdef STRATA_VM_AVX2
bool hasAvx2() {
  static const bool yes = __builtin_cpu_supports("avx2");
  return yes;
}

/// The same walks four at a time: each lane runs walkScalar()'s steps with the same double
/// additions and comparisons (blends instead of branches); a finished lane takes the next walk.
template <bool kMark>
__attribute__((target("avx2"))) void walkAvx2(const ObservationLabels::Walks& w,
                                              std::uint8_t* count, std::uint8_t value) {
  const std::size_t n = w.size();
  if (n < 4) {
    for (std::size_t i = 0; i < n; ++i) walkScalar<kMark>(w, i, count, value);
    return;
  }
  alignas(32) double tx[4], ty[4], tz[4], dx[4], dy[4], dz[4], len[4];
  alignas(32) std::int64_t idx[4], end[4], mx[4], my[4], mz[4];
  auto fill = [&](int l, std::size_t i) {
    tx[l] = w.tx[i], ty[l] = w.ty[i], tz[l] = w.tz[i];
    dx[l] = w.dx[i], dy[l] = w.dy[i], dz[l] = w.dz[i], len[l] = w.len[i];
    idx[l] = w.idx[i], end[l] = w.end[i], mx[l] = w.mx[i], my[l] = w.my[i], mz[l] = w.mz[i];
  };
  std::size_t next = 0;
  for (int l = 0; l < 4; ++l) fill(l, next++);
#define STRATA_VM_LOAD()                                                                 \
  vtx = _mm256_load_pd(tx), vty = _mm256_load_pd(ty), vtz = _mm256_load_pd(tz),          \
  vdx = _mm256_load_pd(dx), vdy = _mm256_load_pd(dy), vdz = _mm256_load_pd(dz),          \
  vlen = _mm256_load_pd(len), vidx = _mm256_load_si256(reinterpret_cast<__m256i*>(idx)), \
  vend = _mm256_load_si256(reinterpret_cast<__m256i*>(end)),                             \
  vmx = _mm256_load_si256(reinterpret_cast<__m256i*>(mx)),                               \
  vmy = _mm256_load_si256(reinterpret_cast<__m256i*>(my)),                               \
  vmz = _mm256_load_si256(reinterpret_cast<__m256i*>(mz))
  __m256d vtx, vty, vtz, vdx, vdy, vdz, vlen;
  __m256i vidx, vend, vmx, vmy, vmz;
  STRATA_VM_LOAD();
  const __m256d ones = _mm256_castsi256_pd(_mm256_set1_epi64x(-1));
  for (;;) {
    const __m256d cxy = _mm256_cmp_pd(vtx, vty, _CMP_LT_OQ);
    const __m256d cxz = _mm256_cmp_pd(vtx, vtz, _CMP_LT_OQ);
    const __m256d cyz = _mm256_cmp_pd(vty, vtz, _CMP_LT_OQ);
    const __m256d sx = _mm256_and_pd(cxy, cxz);     // tx < ty && tx < tz
    const __m256d sy = _mm256_andnot_pd(cxy, cyz);  // !(tx < ty) && ty < tz
    const __m256d sz = _mm256_andnot_pd(_mm256_or_pd(sx, sy), ones);
    vtx = _mm256_blendv_pd(vtx, _mm256_add_pd(vtx, vdx), sx);
    vty = _mm256_blendv_pd(vty, _mm256_add_pd(vty, vdy), sy);
    vtz = _mm256_blendv_pd(vtz, _mm256_add_pd(vtz, vdz), sz);
    const __m256i mv =
        _mm256_or_si256(_mm256_or_si256(_mm256_and_si256(vmx, _mm256_castpd_si256(sx)),
                                        _mm256_and_si256(vmy, _mm256_castpd_si256(sy))),
                        _mm256_and_si256(vmz, _mm256_castpd_si256(sz)));
    vidx = _mm256_add_epi64(vidx, mv);
    const __m256d atEnd = _mm256_castsi256_pd(_mm256_cmpeq_epi64(vidx, vend));
    const __m256d tMin = _mm256_min_pd(_mm256_min_pd(vtx, vty), vtz);
    const __m256d beyond = _mm256_cmp_pd(tMin, vlen, _CMP_GT_OQ);
    const int done = _mm256_movemask_pd(_mm256_or_pd(atEnd, beyond));
    _mm256_store_si256(reinterpret_cast<__m256i*>(idx), vidx);
    if (done == 0) {
      for (int l = 0; l < 4; ++l) bump<kMark>(count, idx[l], value);
      continue;
    }
    _mm256_store_pd(tx, vtx), _mm256_store_pd(ty, vty), _mm256_store_pd(tz, vtz);
    bool exhausted = false;
    int walking = 0;  // lanes holding an unfinished walk (stepped or freshly filled)
    for (int l = 0; l < 4; ++l) {
      if (done & (1 << l)) {
        if (next < n) {
          fill(l, next++);
          walking |= 1 << l;
        } else {
          exhausted = true;
        }
      } else {
        bump<kMark>(count, idx[l], value);
        walking |= 1 << l;
      }
    }
    if (exhausted) {  // the queue is empty: finish the other lanes one by one
      for (int l = 0; l < 4; ++l)
        if (walking & (1 << l))
          walkScalar<kMark>(tx[l], ty[l], tz[l], dx[l], dy[l], dz[l], len[l], idx[l], end[l], mx[l],
                            my[l], mz[l], count, value);
      return;
    }
    STRATA_VM_LOAD();
  }
#undef STRATA_VM_LOAD
}
template void walkAvx2<true>(const ObservationLabels::Walks&, std::uint8_t*, std::uint8_t);
template void walkAvx2<false>(const ObservationLabels::Walks&, std::uint8_t*, std::uint8_t);

bool hasAvx512() {
  static const bool yes = __builtin_cpu_supports("avx512f");
  return yes;
}

/// indexOf(keyOf(point)) of the four points (x[i], y[i], z[i]) in the box {k0, n} (keyOf as
/// floor(inv * double(c)), the same values; the box holds every point, so 32 bits suffice).
__attribute__((target("avx2"))) void boxIndices4(const float* x, const float* y, const float* z,
                                                 double inv, const std::int32_t box[6],
                                                 std::int32_t out[4]) {
  const __m256d vinv = _mm256_set1_pd(inv);
  __m128i k[3];
  const float* c[3] = {x, y, z};
  for (int a = 0; a < 3; ++a) {
    const __m256d v = _mm256_floor_pd(_mm256_mul_pd(vinv, _mm256_cvtps_pd(_mm_loadu_ps(c[a]))));
    k[a] = _mm_sub_epi32(_mm256_cvttpd_epi32(v), _mm_set1_epi32(box[a]));
  }
  const __m128i kx = k[0], ky = k[1], kz = k[2];
  const __m128i row = _mm_add_epi32(_mm_mullo_epi32(kz, _mm_set1_epi32(box[4])), ky);
  _mm_storeu_si128(reinterpret_cast<__m128i*>(out),
                   _mm_add_epi32(_mm_mullo_epi32(row, _mm_set1_epi32(box[3])), kx));
}

#define STRATA_VM_AVX512 __attribute__((target("avx512f"), always_inline)) inline

/// Eight walks in AVX-512 lanes: each lane runs walkScalar()'s steps with the same double
/// additions and comparisons (masks instead of branches).
struct Lanes8 {
  __m512d tx, ty, tz, dx, dy, dz, len;
  __m512i idx, end, mx, my, mz;

  /// Walks first .. first + 7 of `w`.
  STRATA_VM_AVX512 explicit Lanes8(const ObservationLabels::Walks& w, std::size_t first = 0)
      : tx(_mm512_loadu_pd(w.tx.data() + first)),
        ty(_mm512_loadu_pd(w.ty.data() + first)),
        tz(_mm512_loadu_pd(w.tz.data() + first)),
        dx(_mm512_loadu_pd(w.dx.data() + first)),
        dy(_mm512_loadu_pd(w.dy.data() + first)),
        dz(_mm512_loadu_pd(w.dz.data() + first)),
        len(_mm512_loadu_pd(w.len.data() + first)),
        idx(_mm512_loadu_si512(w.idx.data() + first)),
        end(_mm512_loadu_si512(w.end.data() + first)),
        mx(_mm512_loadu_si512(w.mx.data() + first)),
        my(_mm512_loadu_si512(w.my.data() + first)),
        mz(_mm512_loadu_si512(w.mz.data() + first)) {}

  /// One DDA step of every lane; returns the lanes whose walk is over (end voxel reached, or the
  /// next boundary beyond the length), whose new idx must not be labelled.
  STRATA_VM_AVX512 __mmask8 step() {
    const __mmask8 cxy = _mm512_cmp_pd_mask(tx, ty, _CMP_LT_OQ);
    const __mmask8 cxz = _mm512_cmp_pd_mask(tx, tz, _CMP_LT_OQ);
    const __mmask8 cyz = _mm512_cmp_pd_mask(ty, tz, _CMP_LT_OQ);
    const __mmask8 sx = cxy & cxz;                          // tx < ty && tx < tz
    const __mmask8 sy = static_cast<__mmask8>(~cxy & cyz);  // !(tx < ty) && ty < tz
    const __mmask8 sz = static_cast<__mmask8>(~(sx | sy));
    tx = _mm512_mask_add_pd(tx, sx, tx, dx);
    ty = _mm512_mask_add_pd(ty, sy, ty, dy);
    tz = _mm512_mask_add_pd(tz, sz, tz, dz);
    // the move of each lane's chosen axis, then one add (a short chain through idx)
    idx = _mm512_add_epi64(idx, _mm512_mask_mov_epi64(_mm512_mask_mov_epi64(mz, sx, mx), sy, my));
    const __mmask8 atEnd = _mm512_cmpeq_epi64_mask(idx, end);
    const __m512d tMin = _mm512_maskz_min_pd(0xff, _mm512_maskz_min_pd(0xff, tx, ty), tz);
    return static_cast<__mmask8>(atEnd | _mm512_cmp_pd_mask(tMin, len, _CMP_GT_OQ));
  }

  /// Lane `m` (one bit) takes walk i of `w` by masked broadcasts.
  STRATA_VM_AVX512 void refill(const ObservationLabels::Walks& w, std::size_t i, __mmask8 m) {
    tx = _mm512_mask_mov_pd(tx, m, _mm512_set1_pd(w.tx[i]));
    ty = _mm512_mask_mov_pd(ty, m, _mm512_set1_pd(w.ty[i]));
    tz = _mm512_mask_mov_pd(tz, m, _mm512_set1_pd(w.tz[i]));
    dx = _mm512_mask_mov_pd(dx, m, _mm512_set1_pd(w.dx[i]));
    dy = _mm512_mask_mov_pd(dy, m, _mm512_set1_pd(w.dy[i]));
    dz = _mm512_mask_mov_pd(dz, m, _mm512_set1_pd(w.dz[i]));
    len = _mm512_mask_mov_pd(len, m, _mm512_set1_pd(w.len[i]));
    idx = _mm512_mask_mov_epi64(idx, m, _mm512_set1_epi64(w.idx[i]));
    end = _mm512_mask_mov_epi64(end, m, _mm512_set1_epi64(w.end[i]));
    mx = _mm512_mask_mov_epi64(mx, m, _mm512_set1_epi64(w.mx[i]));
    my = _mm512_mask_mov_epi64(my, m, _mm512_set1_epi64(w.my[i]));
    mz = _mm512_mask_mov_epi64(mz, m, _mm512_set1_epi64(w.mz[i]));
  }

  /// The queue is empty: f(lane, tx, ty, tz, dx, dy, dz, len, idx, end, mx, my, mz) for each
  /// lane in `walking`, to finish it one by one with a scalar walk.
  template <class F>
  STRATA_VM_AVX512 void forEachLane(unsigned walking, F&& f) const {
    alignas(64) double t[3][8], d[3][8], l[8];
    alignas(64) std::int64_t at[8], e[8], m[3][8];
    _mm512_store_pd(t[0], tx), _mm512_store_pd(t[1], ty), _mm512_store_pd(t[2], tz);
    _mm512_store_pd(d[0], dx), _mm512_store_pd(d[1], dy), _mm512_store_pd(d[2], dz);
    _mm512_store_pd(l, len), _mm512_store_si512(at, idx), _mm512_store_si512(e, end);
    _mm512_store_si512(m[0], mx), _mm512_store_si512(m[1], my), _mm512_store_si512(m[2], mz);
    for (int k = 0; k < 8; ++k)
      if (walking & (1u << k))
        f(k, t[0][k], t[1][k], t[2][k], d[0][k], d[1][k], d[2][k], l[k], at[k], e[k], m[0][k],
          m[1][k], m[2][k]);
  }
  template <bool kMark>
  STRATA_VM_AVX512 void finish(unsigned walking, std::uint8_t* count, std::uint8_t value) const {
    forEachLane(walking, [&](int, auto... walk) { walkScalar<kMark>(walk..., count, value); });
  }
};

/// The counting walks in eight AVX-512 lanes; a finished lane is refilled at once.
__attribute__((target("avx512f"))) void walkAvx512(const ObservationLabels::Walks& w,
                                                   std::uint8_t* count) {
  constexpr bool kCount = false;
  const std::size_t n = w.size();
  if (n < 8) {
    for (std::size_t i = 0; i < n; ++i) walkScalar<kCount>(w, i, count, 0);
    return;
  }
  Lanes8 v(w);
  std::size_t next = 8;
  alignas(64) std::int64_t idx[8];
  for (;;) {
    const __mmask8 done = v.step();
    _mm512_store_si512(idx, v.idx);
    if (done == 0) {
      if (_mm512_cmpeq_epi64_mask(v.idx, _mm512_set1_epi64(idx[0])) == 0xff) {
        std::uint8_t& c = count[idx[0]];  // eight increments of one voxel, saturating
        c = static_cast<std::uint8_t>(c > 247 ? 255 : c + 8);
        continue;
      }
      for (int l = 0; l < 8; ++l) bump<kCount>(count, idx[l], 0);
      continue;
    }
    for (unsigned m = static_cast<std::uint8_t>(~done); m; m &= m - 1)
      bump<kCount>(count, idx[__builtin_ctz(m)], 0);
    unsigned walking = static_cast<std::uint8_t>(~done);
    bool exhausted = false;
    for (unsigned bits = done; bits; bits &= bits - 1) {
      const int l = __builtin_ctz(bits);
      if (next == n) {
        exhausted = true;
        continue;
      }
      v.refill(w, next++, static_cast<__mmask8>(1 << l));
      walking |= 1u << l;
    }
    if (exhausted) {
      v.finish<kCount>(walking, count, 0);
      return;
    }
  }
}

/// walkAvx512() for walks that only mark (occupied_fraction 0): a finished lane idles (its steps
/// store to `spare`, a byte past the box that nobody reads) until four lanes have finished, then
/// they are refilled together, so the loop branches once per few walks rather than once per walk
/// (a mispredicted branch costs more than a few idle lane steps: 15 % faster on the office; the
/// counting walks are slower so, their eight-increments-of-one-voxel shortcut needs all lanes).
__attribute__((target("avx512f"))) void walkAvx512Marks(const ObservationLabels::Walks& w,
                                                        std::uint8_t* count, std::uint8_t value,
                                                        std::int64_t spare) {
  constexpr bool kMark = true;
  constexpr int kRefillAt = 4;
  const std::size_t n = w.size();
  if (n < 8) {
    for (std::size_t i = 0; i < n; ++i) walkScalar<kMark>(w, i, count, value);
    return;
  }
  Lanes8 v(w);
  const __m512i vspare = _mm512_set1_epi64(spare);
  std::size_t next = 8;
  __mmask8 idle = 0;  // lanes whose walk finished
  alignas(64) std::int64_t idx[8];
  for (;;) {
    idle |= v.step();
    _mm512_store_si512(idx, _mm512_mask_mov_epi64(v.idx, idle, vspare));
    for (int l = 0; l < 8; ++l) count[idx[l]] = value;
    if (__builtin_popcount(idle) < kRefillAt) continue;
    bool exhausted = false;
    for (unsigned bits = idle; bits; bits &= bits - 1) {
      const int l = __builtin_ctz(bits);
      if (next == n) {
        exhausted = true;
        break;
      }
      const __mmask8 m = static_cast<__mmask8>(1 << l);
      v.refill(w, next++, m);
      idle = static_cast<__mmask8>(idle & ~m);
    }
    if (exhausted) {
      v.finish<kMark>(static_cast<std::uint8_t>(~idle), count, value);
      return;
    }
  }
}
/// Eight back walks (walkBack()) in AVX-512 lanes, each with its count of labelled voxels in a
/// row; a finished lane idles (stores to `spare`) until two have finished, as in
/// walkAvx512Marks() (which waits for four; the back walks are short: two measured 10-15 %
/// faster here than four or one).
struct BackLanes8 {
  Lanes8 v;
  __m512i seen;
  __mmask8 idle = 0;  // lanes whose walk finished

  STRATA_VM_AVX512 BackLanes8(const ObservationLabels::Walks& w, std::size_t first)
      : v(w, first), seen(_mm512_setzero_si512()) {}

  /// One step of every lane: mark the voxels free, note which were labelled before.
  STRATA_VM_AVX512 void step(std::uint8_t* labels, __m512i stop, __m512i spare) {
    idle |= v.step();
    alignas(64) std::int64_t idx[8];
    _mm512_store_si512(idx, _mm512_mask_mov_epi64(v.idx, idle, spare));
    unsigned labelled = 0;
    for (int l = 0; l < 8; ++l) {
      labelled |= static_cast<unsigned>(labels[idx[l]] != 0) << l;
      labels[idx[l]] = kFree;  // (only free marks while the free walks run)
    }
    seen = _mm512_maskz_add_epi64(static_cast<__mmask8>(labelled), seen, _mm512_set1_epi64(1));
    idle |= _mm512_cmpge_epi64_mask(seen, stop);
  }

  /// Two or more lanes idle: refill them from w[next..]; false when the queue ran out.
  STRATA_VM_AVX512 bool refill(const ObservationLabels::Walks& w, std::size_t& next) {
    if (__builtin_popcount(idle) < 2) return true;
    for (unsigned bits = idle; bits; bits &= bits - 1) {
      if (next == w.size()) return false;
      const __mmask8 m = static_cast<__mmask8>(1u << __builtin_ctz(bits));
      v.refill(w, next++, m);
      seen = _mm512_mask_mov_epi64(seen, m, _mm512_setzero_si512());
      idle = static_cast<__mmask8>(idle & ~m);
    }
    return true;
  }

  /// The lanes still walking, one by one from where each is.
  STRATA_VM_AVX512 void finish(std::uint8_t* labels, int stop) const {
    alignas(64) std::int64_t sn[8];
    _mm512_store_si512(sn, seen);
    v.forEachLane(static_cast<std::uint8_t>(~idle), [&](int k, auto... walk) {
      walkBack(walk..., labels, stop, static_cast<int>(sn[k]));
    });
  }
};

/// The back walks in two groups of eight AVX-512 lanes stepped in turn (one group's loads and
/// stores wait on its step; the other's step fills the wait). The lanes step together, so a
/// walk also stops on voxels that the walks beside it in the queue marked a step earlier: the
/// labels differ a little from the one-by-one walks' (they do not depend on the CPU otherwise).
__attribute__((target("avx512f"))) void walkAvx512Back(const ObservationLabels::Walks& w,
                                                       std::uint8_t* labels, int stop,
                                                       std::int64_t spare) {
  const std::size_t n = w.size();
  if (n < 16) {
    for (std::size_t i = 0; i < n; ++i) walkBack(w, i, labels, stop);
    return;
  }
  BackLanes8 a(w, 0), b(w, 8);
  const __m512i vstop = _mm512_set1_epi64(stop), vspare = _mm512_set1_epi64(spare);
  std::size_t next = 16;
  for (;;) {
    a.step(labels, vstop, vspare);
    b.step(labels, vstop, vspare);
    if (!a.refill(w, next) || !b.refill(w, next)) break;
  }
  a.finish(labels, stop);
  b.finish(labels, stop);
}
#undef STRATA_VM_AVX512

/// startWalk() for segments i .. i + 3 in lanes: the same float and double operations in the
/// same order (no FMA), std::floor as roundpd.
__attribute__((target("avx2"))) void startWalksAvx2(const ObservationLabels::Segments& q,
                                                    std::size_t i, double res, double inv,
                                                    double t[3][4], double delta[3][4],
                                                    double len[4], std::int32_t k[3][4],
                                                    std::int32_t ke[3][4],
                                                    std::int32_t step[3][4]) {
  const float* o[3] = {q.ox.data() + i, q.oy.data() + i, q.oz.data() + i};
  const float* e[3] = {q.ex.data() + i, q.ey.data() + i, q.ez.data() + i};
  const __m256d vinv = _mm256_set1_pd(inv), vres = _mm256_set1_pd(res);
  __m128 of[3], d[3];
  for (int a = 0; a < 3; ++a) {
    of[a] = _mm_loadu_ps(o[a]);
    const __m128 ef = _mm_loadu_ps(e[a]);
    const __m256d kd = _mm256_floor_pd(_mm256_mul_pd(vinv, _mm256_cvtps_pd(of[a])));
    const __m256d ked = _mm256_floor_pd(_mm256_mul_pd(vinv, _mm256_cvtps_pd(ef)));
    _mm_store_si128(reinterpret_cast<__m128i*>(k[a]), _mm256_cvttpd_epi32(kd));
    _mm_store_si128(reinterpret_cast<__m128i*>(ke[a]), _mm256_cvttpd_epi32(ked));
    d[a] = _mm_sub_ps(ef, of[a]);
  }
  const __m128 sq = _mm_add_ps(_mm_add_ps(_mm_mul_ps(d[0], d[0]), _mm_mul_ps(d[1], d[1])),
                               _mm_mul_ps(d[2], d[2]));
  const __m128 length = _mm256_cvtpd_ps(_mm256_sqrt_pd(_mm256_cvtps_pd(sq)));
  _mm256_store_pd(len, _mm256_cvtps_pd(length));
  const __m256d big = _mm256_set1_pd(std::numeric_limits<double>::max());
  const __m256d half = _mm256_set1_pd(0.5);
  for (int a = 0; a < 3; ++a) {
    const __m128 da = _mm_div_ps(d[a], length);
    const __m128 pos = _mm_cmpgt_ps(da, _mm_setzero_ps());
    const __m128 neg = _mm_cmplt_ps(da, _mm_setzero_ps());
    // +1 / -1 / 0 as int32: the masks are -1 where true
    const __m128i st = _mm_sub_epi32(_mm_castps_si128(neg), _mm_castps_si128(pos));
    _mm_store_si128(reinterpret_cast<__m128i*>(step[a]), st);
    const __m256d sd = _mm256_cvtepi32_pd(st);
    const __m256d kd = _mm256_cvtepi32_pd(_mm_load_si128(reinterpret_cast<__m128i*>(k[a])));
    __m256d border = _mm256_mul_pd(_mm256_add_pd(kd, half), vres);
    // border += static_cast<float>(step * res * 0.5)
    border = _mm256_add_pd(
        border, _mm256_cvtps_pd(_mm256_cvtpd_ps(_mm256_mul_pd(_mm256_mul_pd(sd, vres), half))));
    const __m256d dd = _mm256_cvtps_pd(da);
    const __m256d tm = _mm256_div_pd(_mm256_sub_pd(border, _mm256_cvtps_pd(of[a])), dd);
    const __m128 absd = _mm_andnot_ps(_mm_set1_ps(-0.0f), da);
    const __m256d td = _mm256_div_pd(vres, _mm256_cvtps_pd(absd));
    const __m256d mask = _mm256_castsi256_pd(
        _mm256_cvtepi32_epi64(_mm_castps_si128(_mm_or_ps(pos, neg))));  // step != 0
    _mm256_store_pd(t[a], _mm256_blendv_pd(big, tm, mask));
    _mm256_store_pd(delta[a], _mm256_blendv_pd(big, td, mask));
  }
}

/// indexOf() of eight keys (one __m256i per axis) in the box {k0, n}.
/// (queueWalksAvx512 uses the maskz_ forms with all lanes: GCC 12 warns about the undefined
/// pass-through of the plain ones.)
__attribute__((target("avx2"))) inline __m256i boxIndex8(const __m256i (&key)[3],
                                                         const std::int32_t box[6]) {
  __m256i r = _mm256_sub_epi32(key[2], _mm256_set1_epi32(box[2]));
  r = _mm256_add_epi32(_mm256_mullo_epi32(r, _mm256_set1_epi32(box[4])),
                       _mm256_sub_epi32(key[1], _mm256_set1_epi32(box[1])));
  return _mm256_add_epi32(_mm256_mullo_epi32(r, _mm256_set1_epi32(box[3])),
                          _mm256_sub_epi32(key[0], _mm256_set1_epi32(box[0])));
}

/// startWalksAvx2() for segments i .. i + 7 in eight lanes (the same float and double operations
/// in the same order) and their queueing: the walks of the lanes whose ends lie in different
/// voxels are appended to `w` in order (compress stores). Writes the lanes' start and end voxel
/// indices in the box {k0, n} to idx and end; returns the mask of the queued lanes.
__attribute__((target("avx512f,avx2"))) unsigned queueWalksAvx512(
    const ObservationLabels::Segments& q, std::size_t i, double res, double inv,
    const std::int32_t box[6], ObservationLabels::Walks& w, std::int64_t idx[8],
    std::int64_t end[8]) {
  const float* o[3] = {q.ox.data() + i, q.oy.data() + i, q.oz.data() + i};
  const float* e[3] = {q.ex.data() + i, q.ey.data() + i, q.ez.data() + i};
  const __m512d vinv = _mm512_set1_pd(inv), vres = _mm512_set1_pd(res);
  __m256 of[3], d[3];
  __m256i k[3], ke[3];
  for (int a = 0; a < 3; ++a) {
    of[a] = _mm256_loadu_ps(o[a]);
    const __m256 ef = _mm256_loadu_ps(e[a]);
    constexpr int kFloor = _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC;
    k[a] = _mm512_maskz_cvttpd_epi32(
        0xff, _mm512_maskz_roundscale_pd(
                  0xff, _mm512_mul_pd(vinv, _mm512_maskz_cvtps_pd(0xff, of[a])), kFloor));
    ke[a] = _mm512_maskz_cvttpd_epi32(
        0xff, _mm512_maskz_roundscale_pd(0xff, _mm512_mul_pd(vinv, _mm512_maskz_cvtps_pd(0xff, ef)),
                                         kFloor));
    d[a] = _mm256_sub_ps(ef, of[a]);
  }
  const __m256 sq =
      _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(d[0], d[0]), _mm256_mul_ps(d[1], d[1])),
                    _mm256_mul_ps(d[2], d[2]));
  const __m256 length =
      _mm512_maskz_cvtpd_ps(0xff, _mm512_maskz_sqrt_pd(0xff, _mm512_maskz_cvtps_pd(0xff, sq)));
  const __m512d big = _mm512_set1_pd(std::numeric_limits<double>::max());
  const __m512d half = _mm512_set1_pd(0.5);
  __m512d t[3], delta[3];
  __m256i step[3];
  for (int a = 0; a < 3; ++a) {
    const __m256 da = _mm256_div_ps(d[a], length);
    const __m256 pos = _mm256_cmp_ps(da, _mm256_setzero_ps(), _CMP_GT_OQ);
    const __m256 neg = _mm256_cmp_ps(da, _mm256_setzero_ps(), _CMP_LT_OQ);
    step[a] = _mm256_sub_epi32(_mm256_castps_si256(neg), _mm256_castps_si256(pos));
    const __m512d sd = _mm512_maskz_cvtepi32_pd(0xff, step[a]);
    __m512d border = _mm512_mul_pd(_mm512_add_pd(_mm512_maskz_cvtepi32_pd(0xff, k[a]), half), vres);
    border = _mm512_add_pd(
        border,
        _mm512_maskz_cvtps_pd(
            0xff, _mm512_maskz_cvtpd_ps(0xff, _mm512_mul_pd(_mm512_mul_pd(sd, vres), half))));
    const __m512d tm = _mm512_div_pd(_mm512_sub_pd(border, _mm512_maskz_cvtps_pd(0xff, of[a])),
                                     _mm512_maskz_cvtps_pd(0xff, da));
    const __m256 absd = _mm256_andnot_ps(_mm256_set1_ps(-0.0f), da);
    const __m512d td = _mm512_div_pd(vres, _mm512_maskz_cvtps_pd(0xff, absd));
    const __mmask8 moving = static_cast<__mmask8>(_mm256_movemask_ps(_mm256_or_ps(pos, neg)));
    t[a] = _mm512_mask_blend_pd(moving, big, tm);
    delta[a] = _mm512_mask_blend_pd(moving, big, td);
  }
  // box indices (32 bits suffice: the box holds at most maxScratchVoxels) and strides
  const __m512i vidx = _mm512_maskz_cvtepi32_epi64(0xff, boxIndex8(k, box)),
                vend = _mm512_maskz_cvtepi32_epi64(0xff, boxIndex8(ke, box));
  _mm512_storeu_si512(idx, vidx);
  _mm512_storeu_si512(end, vend);
  const __m256i same = _mm256_and_si256(
      _mm256_and_si256(_mm256_cmpeq_epi32(k[0], ke[0]), _mm256_cmpeq_epi32(k[1], ke[1])),
      _mm256_cmpeq_epi32(k[2], ke[2]));
  const __mmask8 keep =
      static_cast<__mmask8>(~_mm256_movemask_ps(_mm256_castsi256_ps(same)) & 0xff);
  const std::size_t j = w.n;
  _mm512_mask_compressstoreu_pd(w.tx.data() + j, keep, t[0]);
  _mm512_mask_compressstoreu_pd(w.ty.data() + j, keep, t[1]);
  _mm512_mask_compressstoreu_pd(w.tz.data() + j, keep, t[2]);
  _mm512_mask_compressstoreu_pd(w.dx.data() + j, keep, delta[0]);
  _mm512_mask_compressstoreu_pd(w.dy.data() + j, keep, delta[1]);
  _mm512_mask_compressstoreu_pd(w.dz.data() + j, keep, delta[2]);
  _mm512_mask_compressstoreu_pd(w.len.data() + j, keep, _mm512_maskz_cvtps_pd(0xff, length));
  _mm512_mask_compressstoreu_epi64(w.idx.data() + j, keep, vidx);
  _mm512_mask_compressstoreu_epi64(w.end.data() + j, keep, vend);
  const std::int32_t strideY = box[3], strideZ = box[3] * box[4];
  _mm512_mask_compressstoreu_epi64(w.mx.data() + j, keep,
                                   _mm512_maskz_cvtepi32_epi64(0xff, step[0]));
  _mm512_mask_compressstoreu_epi64(
      w.my.data() + j, keep,
      _mm512_maskz_cvtepi32_epi64(0xff, _mm256_mullo_epi32(step[1], _mm256_set1_epi32(strideY))));
  _mm512_mask_compressstoreu_epi64(
      w.mz.data() + j, keep,
      _mm512_maskz_cvtepi32_epi64(0xff, _mm256_mullo_epi32(step[2], _mm256_set1_epi32(strideZ))));
  w.n += static_cast<std::size_t>(__builtin_popcount(keep));
  return keep;
}
#else
bool hasAvx2() { return false; }
bool hasAvx512() { return false; }
#endif

}  // namespace strata::voxel_map::walks
