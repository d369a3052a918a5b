#include "labeling.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define STRATA_VM_AVX2 1
#endif

namespace strata::voxel_map {

namespace {

constexpr std::size_t kWalkChunk = 4096;  // walks queued before a flush (fits in L2)

std::int32_t floorBlock(std::int32_t k) {
  return k & ~(ObservationLabels::kBlock - 1);  // two's complement: floor to a multiple of 8
}
std::int32_t ceilBlock(std::int32_t k) { return floorBlock(k + ObservationLabels::kBlock - 1); }

/// One step's voxel: a saturating count of the rays crossing it, or (kMark, where only "any ray"
/// matters: occupied_fraction 0) a plain store of the label, with no load and no dependency
/// between lanes stepping through the same voxel.
template <bool kMark>
inline void bump(std::uint8_t* count, std::int64_t i, std::uint8_t value) {
  if constexpr (kMark) {
    count[i] = value;
  } else {
    std::uint8_t& c = count[i];
    c = static_cast<std::uint8_t>(c + (c != 255));
  }
}

/// The scalar DDA loop of one queued walk (ObservationLabels::traverse()'s loop, ending on the
/// end voxel's index instead of its key: the same test inside the box).
template <bool kMark>
void walkScalar(double tx, double ty, double tz, double dx, double dy, double dz, double len,
                std::int64_t idx, std::int64_t end, std::int64_t mx, std::int64_t my,
                std::int64_t mz, std::uint8_t* count, std::uint8_t value) {
  for (;;) {
    if (tx < ty) {
      if (tx < tz) {
        idx += mx, tx += dx;
      } else {
        idx += mz, tz += dz;
      }
    } else if (ty < tz) {
      idx += my, ty += dy;
    } else {
      idx += mz, tz += dz;
    }
    if (idx == end) break;
    if (std::min(std::min(tx, ty), tz) > len) break;
    bump<kMark>(count, idx, value);
  }
}

template <bool kMark>
void walkScalar(const ObservationLabels::Walks& w, std::size_t i, std::uint8_t* count,
                std::uint8_t value) {
  walkScalar<kMark>(w.tx[i], w.ty[i], w.tz[i], w.dx[i], w.dy[i], w.dz[i], w.len[i], w.idx[i],
                    w.end[i], w.mx[i], w.my[i], w.mz[i], count, value);
}

/// A back walk (LabelingOptions::backWalkStop): walkScalar's steps, each voxel marked free (the
/// labels hold only free marks while the free walks run); `stop` voxels in a row that were
/// labelled before end it. `seen`: such voxels just before the start.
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
#endif

/// Scratch boxes differ in size between observations: grow by half again when one does not fit
/// so that a new largest box rarely reallocates (a fresh allocation pays a page fault per 4 KB
/// when first written, several ms per MB on a virtual machine).
void growScratch(std::vector<std::uint8_t>& v, std::size_t size) {
  if (size <= v.capacity()) return;
  std::vector<std::uint8_t>().swap(v);
  v.reserve(size + size / 2);
}

Vec3f along(const Vec3f& o, const Vec3f& d, float t) {
  return {o.x + t * d.x, o.y + t * d.y, o.z + t * d.z};
}
Vec3f plus(const Vec3f& a, const Vec3f& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }

}  // namespace

/// One ray broken into its free part [origin, freeEnd) and occupied part [occBegin, occEnd]
/// (Fig. 3), with the lateral half-size of the uncertainty volume.
struct ObservationLabels::RayParts {
  Vec3f freeEnd, occBegin, occEnd, u, v;
  bool free = false, occupied = false;
  bool point = false;  ///< occupied part = the end voxel (occBegin = occEnd = freeEnd)
  float lateral = 0;
};

ObservationLabels::ObservationLabels() = default;
ObservationLabels::~ObservationLabels() = default;
ObservationLabels::ObservationLabels(ObservationLabels&&) noexcept = default;
ObservationLabels& ObservationLabels::operator=(ObservationLabels&&) noexcept = default;

namespace {

using Parts = ObservationLabels::RayParts;

Parts split(const MeasuredRay& r, double k, double voxel) {
  Parts p;
  const float dx = r.end.x - r.origin.x, dy = r.end.y - r.origin.y, dz = r.end.z - r.origin.z;
  const float sq = dx * dx + dy * dy + dz * dz;  // range > 0 exactly when sq > 0
  p.freeEnd = r.end;
  p.free = sq > 0;
  if (!r.hit) return p;
  p.occupied = true;
  const float half = static_cast<float>(k * r.sigmaRange);
  if (!(half > 0) || !(sq > 0)) {  // point model: the end voxel only (OctoMap's)
    p.occBegin = p.occEnd = r.end;
    p.point = true;
    return p;
  }
  const float range = static_cast<float>(std::sqrt(static_cast<double>(sq)));
  const Vec3f d{dx / range, dy / range, dz / range};
  const float t0 = std::max(0.0f, range - half);
  p.freeEnd = p.occBegin = along(r.origin, d, t0);
  p.free = t0 > 0;
  p.occEnd = along(r.origin, d, range + half);
  p.lateral = static_cast<float>(k * r.sigmaDirection * range);
  if (p.lateral > 0.5 * voxel) {
    // two unit vectors perpendicular to d
    Vec3f a = std::fabs(d.z) < 0.9f ? Vec3f{0, 0, 1} : Vec3f{1, 0, 0};
    Vec3f u{d.y * a.z - d.z * a.y, d.z * a.x - d.x * a.z, d.x * a.y - d.y * a.x};
    const float nu = std::sqrt(u.x * u.x + u.y * u.y + u.z * u.z);
    u = {u.x / nu, u.y / nu, u.z / nu};
    p.u = u;
    p.v = {d.y * u.z - d.z * u.y, d.z * u.x - d.x * u.z, d.x * u.y - d.y * u.x};
  } else {
    p.lateral = 0;
  }
  return p;
}

}  // namespace

#ifdef STRATA_VM_AVX2
namespace {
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
}  // namespace
#endif

#ifdef STRATA_VM_AVX2
namespace {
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
}  // namespace
#endif

void ObservationLabels::Walks::reserve(std::size_t capacity) {
  if (idx.size() >= capacity) return;
  for (auto* v : {&tx, &ty, &tz, &dx, &dy, &dz, &len}) v->resize(capacity);
  for (auto* v : {&idx, &end, &mx, &my, &mz}) v->resize(capacity);
}

void ObservationLabels::Segments::clear() {
  for (auto* v : {&ox, &oy, &oz, &ex, &ey, &ez}) v->clear();
}

void ObservationLabels::Segments::push(const Vec3f& from, const Vec3f& to) {
  ox.push_back(from.x), oy.push_back(from.y), oz.push_back(from.z);
  ex.push_back(to.x), ey.push_back(to.y), ez.push_back(to.z);
}

bool ObservationLabels::vectorized() const {
#ifdef STRATA_VM_AVX2
  return !reference_ && hasAvx2();
#else
  return false;
#endif
}

void ObservationLabels::label(const std::vector<MeasuredRay>& rays, const LabelingOptions& options,
                              std::size_t maxScratchVoxels) {
  if (options.backWalkStop > 0 && options.occupiedFraction > 0)
    throw std::invalid_argument(
        "back walks (back_walk_stop > 0) need occupied_fraction 0: they leave the free counts "
        "incomplete");
  backStop_ = std::max(0, options.backWalkStop);
  res_ = options.voxel;
  inv_ = 1.0 / res_;
  counts_ = {};
  counts_.rays = rays.size();
  const bool fast = vectorized();
  freeSegments_.clear();
  backSegments_.clear();
  occSegments_.clear();
  occPoints_.clear();
  // the segments of one ray: free part, occupied part and its four lateral copies (Fig. 3)
  // (with back walks, a hit ray's free part is walked from its end: walk(.., back = true))
  const bool backWalks = backStop_ > 0;
  auto segments = [backWalks](const MeasuredRay& r, const Parts& p, auto&& walk) {
    const bool back = backWalks && r.hit;
    if (p.free) walk(r.origin, p.freeEnd, kFree, false, back);
    if (!p.occupied) return;
    if (back && p.free && p.point) return;  // its back walk's start voxel, marked with those
    walk(p.occBegin, p.occEnd, kOccupied, true, false);
    if (p.lateral > 0) {
      const float l = p.lateral;
      const Vec3f offs[4] = {{l * p.u.x, l * p.u.y, l * p.u.z},
                             {-l * p.u.x, -l * p.u.y, -l * p.u.z},
                             {l * p.v.x, l * p.v.y, l * p.v.z},
                             {-l * p.v.x, -l * p.v.y, -l * p.v.z}};
      for (const auto& o : offs)
        walk(plus(p.occBegin, o), plus(p.occEnd, o), kOccupied, true, false);
    }
  };
  auto queue = [this](const Vec3f& from, const Vec3f& to, std::uint8_t label, bool, bool back) {
    if (back)
      backSegments_.push(to, from);  // from the point towards the sensor
    else if (label == kOccupied && from.x == to.x && from.y == to.y && from.z == to.z)
      occPoints_.push_back(to);  // the point model's end voxel: a mark, no walk
    else
      (label == kOccupied ? occSegments_ : freeSegments_).push(from, to);
  };
  // the box from the extreme coordinates (keyOf is monotonic: the same keys as per point)
  float lo[3] = {std::numeric_limits<float>::max(), std::numeric_limits<float>::max(),
                 std::numeric_limits<float>::max()};
  float hi[3] = {std::numeric_limits<float>::lowest(), std::numeric_limits<float>::lowest(),
                 std::numeric_limits<float>::lowest()};
  auto grow = [&](const Vec3f& p, float pad) {
    const float c[3] = {p.x, p.y, p.z};
    for (int i = 0; i < 3; ++i) {
      lo[i] = std::min(lo[i], c[i] - pad);
      hi[i] = std::max(hi[i], c[i] + pad);
    }
  };
  if (fast && !(options.occupiedSigmas > 0)) {
    // the point model's parts as split() and segments() make them, without their generality
    // (a third of the time of a back-walk observation otherwise)
    for (const auto& r : rays) {
      grow(r.origin, 0);
      grow(r.end, 0);
      const float dx = r.end.x - r.origin.x, dy = r.end.y - r.origin.y, dz = r.end.z - r.origin.z;
      if (dx * dx + dy * dy + dz * dz > 0) {  // split()'s test for a free part
        if (backWalks && r.hit) {
          backSegments_.push(r.end, r.origin);
          continue;  // its end voxel is marked with the back walks' starts
        }
        freeSegments_.push(r.origin, r.end);
      }
      if (r.hit) occPoints_.push_back(r.end);
    }
  } else {
    for (const auto& r : rays) {
      const Parts p = split(r, options.occupiedSigmas, res_);
      grow(r.origin, 0);
      grow(p.freeEnd, 0);
      if (p.occupied && !p.point) {
        grow(p.occBegin, p.lateral);
        grow(p.occEnd, p.lateral);
      }
      if (fast) segments(r, p, queue);
    }
  }
  if (rays.empty()) {
    n_ = {0, 0, 0};
    labels_.clear();
    dirty_.clear();
    return;
  }
  // at least one voxel of margin (a walk may overshoot an axis by one voxel through rounding),
  // aligned to the store's blocks
  double total = 1;
  for (int i = 0; i < 3; ++i) {
    k0_[i] = floorBlock(keyOf(lo[i], inv_) - 1);
    n_[i] = ceilBlock(keyOf(hi[i], inv_) + 2) - k0_[i];
    total *= n_[i];
  }
  if (total > static_cast<double>(maxScratchVoxels))
    throw std::invalid_argument(
        "the rays of one observation span " + std::to_string(static_cast<long long>(total)) +
        " voxels, more than the limit of " + std::to_string(maxScratchVoxels));
  // occupied_fraction 0 needs no counts (any occupied ray wins, else any free one): the
  // vector walks then store the labels themselves, free parts first
  marks_ = fast && !(options.occupiedFraction > 0);
  // one spare byte past the box: the AVX-512 walks' idle lanes write there
  const auto size = static_cast<std::size_t>(total) + 1;
  growScratch(labels_, size);
  if (marks_) {
    labels_.assign(size, kNoLabel);
  } else {
    labels_.resize(size);  // every entry of the box is written below
    growScratch(occ_, size);
    growScratch(free_, size);
    occ_.assign(size, 0);
    free_.assign(size, 0);
  }

  backStarts_.clear();
  if (backStop_ > 0) claimed_.assign((size + 63) / 64, 0);
  if (fast) {
    keepFirstBackWalks();
    flushSegments(freeSegments_, kFree, false);
    flushSegments(backSegments_, kFree, true, true);
    for (const std::size_t i : backStarts_) mark(i, kOccupied);  // the points (or volume starts)
    for (const Vec3f& p : occPoints_) {
      const std::int32_t k[3] = {keyOf(p.x, inv_), keyOf(p.y, inv_), keyOf(p.z, inv_)};
      mark(indexOf(k), kOccupied);
    }
    flushSegments(occSegments_, kOccupied, true);
  } else {
    // the order of the vector path: whole free parts, back walks (ray order), occupied parts
    for (const int pass : {0, 1, 2}) {
      auto walk = [this, pass](const Vec3f& from, const Vec3f& to, std::uint8_t label,
                               bool includeEnd, bool back) {
        if (pass == 0 && label == kFree && !back) traverse(from, to, label, includeEnd);
        if (pass == 1 && back) traverseBack(to, from);
        if (pass == 2 && label == kOccupied) traverse(from, to, label, includeEnd);
      };
      for (const auto& r : rays) segments(r, split(r, options.occupiedSigmas, res_), walk);
      if (pass == 1)
        for (const std::size_t i : backStarts_) mark(i, kOccupied);
    }
  }

  counts_.backWalks = backStarts_.size();
  const int bx = n_[0] / kBlock, by = n_[1] / kBlock, bz = n_[2] / kBlock;
  dirty_.assign(static_cast<std::size_t>(bx) * by * bz, 0);
  if (marks_) {  // the labels are final: note the blocks holding labels and count them
    constexpr std::uint64_t ones = 0x0101010101010101ull;
    std::size_t nFree = 0, nOcc = 0;
    const std::uint8_t* const in = labels_.data();
    for (int z = 0; z < n_[2]; ++z)
      for (int y = 0; y < n_[1]; ++y) {
        const std::size_t row = (static_cast<std::size_t>(z) * n_[1] + y) * n_[0];
        std::uint8_t* dirty =
            dirty_.data() + (static_cast<std::size_t>(z / kBlock) * by + y / kBlock) * bx;
        for (int b = 0; b < bx; ++b) {
          std::uint64_t w;
          std::memcpy(&w, in + row + static_cast<std::size_t>(b) * kBlock, 8);
          if (w == 0) continue;
          dirty[b] = 1;
          // bytes are 0, kFree = 1 or kOccupied = 2: the byte sums by one multiply each
          nFree += static_cast<std::size_t>(((w & ones) * ones) >> 56);
          nOcc += static_cast<std::size_t>((((w >> 1) & ones) * ones) >> 56);
        }
      }
    counts_.freeVoxels = nFree;
    counts_.occupiedVoxels = nOcc;
    return;
  }

  // labels from the counts (the occupied_fraction rule) by a table of every count pair, 8 voxels
  // at a time, noting the blocks holding labels
  const double f = options.occupiedFraction;
  if (f != ruleFraction_) {
    rule_.resize(1u << 16);
    for (unsigned occ = 0; occ < 256; ++occ)
      for (unsigned fre = 0; fre < 256; ++fre) {
        const bool occupied = occ > 0 && occ >= f * (occ + fre);
        rule_[occ << 8 | fre] = occ + fre == 0 ? kNoLabel : (occupied ? kOccupied : kFree);
      }
    ruleFraction_ = f;
  }
  std::size_t histogram[3] = {0, 0, 0};
  // locals: the byte stores below could alias the vectors' own pointers
  const std::uint8_t *const rule = rule_.data(), *const occ = occ_.data(),
                            *const fre = free_.data();
  std::uint8_t* const out = labels_.data();
  for (int z = 0; z < n_[2]; ++z)
    for (int y = 0; y < n_[1]; ++y) {
      const std::size_t row = (static_cast<std::size_t>(z) * n_[1] + y) * n_[0];
      std::uint8_t* dirty =
          dirty_.data() + (static_cast<std::size_t>(z / kBlock) * by + y / kBlock) * bx;
      for (int b = 0; b < bx; ++b) {
        const std::size_t i0 = row + static_cast<std::size_t>(b) * kBlock;
        std::uint64_t a, c;
        std::memcpy(&a, occ_.data() + i0, 8);
        std::memcpy(&c, free_.data() + i0, 8);
        if ((a | c) == 0) {
          std::memset(labels_.data() + i0, kNoLabel, 8);
          continue;
        }
        dirty[b] = 1;
        for (std::size_t i = i0; i < i0 + kBlock; ++i) {
          const std::uint8_t l = rule[static_cast<unsigned>(occ[i]) << 8 | fre[i]];
          out[i] = l;
          ++histogram[l];
        }
      }
    }
  counts_.freeVoxels = histogram[kFree];
  counts_.occupiedVoxels = histogram[kOccupied];
}

void ObservationLabels::keepFirstBackWalks() {
  Segments& q = backSegments_;
  const std::size_t n = q.size();
  backStarts_.resize(n);
  std::size_t kept = 0;
  // segment i starts in voxel idx: written in any case, kept when first (no branch: about half
  // are repeats, at random)
  auto keep = [&](std::size_t i, std::size_t idx) {
    backStarts_[kept] = idx;
    q.ox[kept] = q.ox[i], q.oy[kept] = q.oy[i], q.oz[kept] = q.oz[i];
    q.ex[kept] = q.ex[i], q.ey[kept] = q.ey[i], q.ez[kept] = q.ez[i];
    kept += claim(idx);
  };
  std::size_t i = 0;
#ifdef STRATA_VM_AVX2
  if (hasAvx2()) {  // the start voxels' indices four at a time
    const std::int32_t box[6] = {k0_[0], k0_[1], k0_[2], n_[0], n_[1], n_[2]};
    for (; i + 4 <= n; i += 4) {
      std::int32_t at[4];
      boxIndices4(q.ox.data() + i, q.oy.data() + i, q.oz.data() + i, inv_, box, at);
      for (int l = 0; l < 4; ++l) keep(i + l, static_cast<std::size_t>(at[l]));
    }
  }
#endif
  for (; i < n; ++i) {
    const std::int32_t k[3] = {keyOf(q.ox[i], inv_), keyOf(q.oy[i], inv_), keyOf(q.oz[i], inv_)};
    keep(i, indexOf(k));
  }
  backStarts_.resize(kept);
  for (auto* v : {&q.ox, &q.oy, &q.oz, &q.ex, &q.ey, &q.ez}) v->resize(kept);
}

void ObservationLabels::flush(Walks& w, std::uint8_t* target, std::uint8_t value, bool back) {
  if (w.size() == 0) return;
  if (back) {  // each walk stops on the voxels the earlier ones made free
#ifdef STRATA_VM_AVX2
    if (avx512_ && hasAvx512()) {
      walkAvx512Back(w, target, backStop_, static_cast<std::int64_t>(n_[0]) * n_[1] * n_[2]);
      w.clear();
      return;
    }
#endif
    for (std::size_t i = 0; i < w.size(); ++i) walkBack(w, i, target, backStop_);
    w.clear();
    return;
  }
  const bool markOnly = value != 0;
#ifdef STRATA_VM_AVX2
  if (avx512_ && hasAvx512()) {
    const std::int64_t spare = static_cast<std::int64_t>(n_[0]) * n_[1] * n_[2];  // the spare byte
    markOnly ? walkAvx512Marks(w, target, value, spare) : walkAvx512(w, target);
    w.clear();
    return;
  }
  if (hasAvx2()) {
    markOnly ? walkAvx2<true>(w, target, value) : walkAvx2<false>(w, target, 0);
    w.clear();
    return;
  }
#endif
  for (std::size_t i = 0; i < w.size(); ++i)
    markOnly ? walkScalar<true>(w, i, target, value) : walkScalar<false>(w, i, target, 0);
  w.clear();
}

namespace {

/// The start of a DDA walk as octomap::OcTreeBaseImpl::computeRayKeys sets it up (float
/// direction, double step bookkeeping), keys relative to nothing: the caller indexes them.
struct WalkStart {
  std::int32_t k[3], ke[3];
  bool single = false;  ///< from and to in the same voxel
  int step[3];
  double tMax[3], tDelta[3];
  double length;
};

WalkStart startWalk(const Vec3f& from, const Vec3f& to, double res, double inv) {
  WalkStart s;
  const float o[3] = {from.x, from.y, from.z};
  const float e[3] = {to.x, to.y, to.z};
  for (int i = 0; i < 3; ++i) {
    s.k[i] = keyOf(o[i], inv);
    s.ke[i] = keyOf(e[i], inv);
  }
  s.single = s.k[0] == s.ke[0] && s.k[1] == s.ke[1] && s.k[2] == s.ke[2];
  if (s.single) return s;
  float d[3] = {e[0] - o[0], e[1] - o[1], e[2] - o[2]};
  const float length =
      static_cast<float>(std::sqrt(static_cast<double>(d[0] * d[0] + d[1] * d[1] + d[2] * d[2])));
  for (float& c : d) c /= length;
  s.length = length;
  for (int i = 0; i < 3; ++i) {
    s.step[i] = d[i] > 0.0f ? 1 : (d[i] < 0.0f ? -1 : 0);
    if (s.step[i] != 0) {
      double border = (static_cast<double>(s.k[i]) + 0.5) * res;
      border += static_cast<float>(s.step[i] * res * 0.5);
      s.tMax[i] = (border - o[i]) / d[i];
      s.tDelta[i] = res / std::fabs(d[i]);
    } else {
      s.tMax[i] = s.tDelta[i] = std::numeric_limits<double>::max();
    }
  }
  return s;
}

}  // namespace

void ObservationLabels::prepare(const Vec3f& from, const Vec3f& to, std::uint8_t label,
                                bool includeEnd, bool back, Walks& w) {
  const WalkStart s = startWalk(from, to, res_, inv_);
  const std::size_t idx = indexOf(s.k);
  if (includeEnd) mark(indexOf(s.ke), label);  // the counts do not depend on the order
  if (s.single) return;
  if (!back) mark(idx, label);
  const std::int64_t stride[3] = {1, n_[0], static_cast<std::int64_t>(n_[0]) * n_[1]};
  const std::size_t j = w.n++;
  w.tx[j] = s.tMax[0], w.ty[j] = s.tMax[1], w.tz[j] = s.tMax[2];
  w.dx[j] = s.tDelta[0], w.dy[j] = s.tDelta[1], w.dz[j] = s.tDelta[2];
  w.len[j] = s.length;
  w.idx[j] = static_cast<std::int64_t>(idx);
  w.end[j] = static_cast<std::int64_t>(indexOf(s.ke));
  w.mx[j] = s.step[0] * stride[0];
  w.my[j] = s.step[1] * stride[1];
  w.mz[j] = s.step[2] * stride[2];
}

void ObservationLabels::flushSegments(Segments& q, std::uint8_t label, bool includeEnd, bool back) {
  walks_.reserve(kWalkChunk);
  for (std::size_t base = 0; base < q.size(); base += kWalkChunk)
    setupAndWalk(q, base, std::min(q.size(), base + kWalkChunk), label, includeEnd, back);
  q.clear();
}

void ObservationLabels::setupAndWalk(const Segments& q, std::size_t begin, std::size_t n,
                                     std::uint8_t label, bool includeEnd, bool back) {
  std::size_t i = begin;
  walks_.clear();
#ifdef STRATA_VM_AVX2
  if (avx512_ && hasAvx512()) {
    const std::int32_t box[6] = {k0_[0], k0_[1], k0_[2], n_[0], n_[1], n_[2]};
    for (; i + 8 <= n; i += 8) {
      std::int64_t idx[8], end[8];
      const unsigned queued = queueWalksAvx512(q, i, res_, inv_, box, walks_, idx, end);
      for (int l = 0; l < 8; ++l) {  // the marks of prepare(), in the same order
        if (includeEnd) mark(static_cast<std::size_t>(end[l]), label);
        if (!back && (queued >> l & 1)) mark(static_cast<std::size_t>(idx[l]), label);
      }
    }
  }
  if (hasAvx2()) {
    const std::int32_t box[6] = {k0_[0], k0_[1], k0_[2], n_[0], n_[1], n_[2]};
    for (; i + 4 <= n; i += 4) {
      alignas(32) double t[3][4], delta[3][4], len[4];
      alignas(16) std::int32_t k[3][4], ke[3][4], step[3][4];
      startWalksAvx2(q, i, res_, inv_, t, delta, len, k, ke, step);
      for (int l = 0; l < 4; ++l) {
        const std::int32_t a[3] = {k[0][l], k[1][l], k[2][l]};
        const std::int32_t b[3] = {ke[0][l], ke[1][l], ke[2][l]};
        const std::size_t idx = indexOf(a);
        const std::size_t endIndex = indexOf(b);
        if (includeEnd) mark(endIndex, label);
        if (a[0] == b[0] && a[1] == b[1] && a[2] == b[2]) continue;
        if (!back) mark(idx, label);
        const std::int64_t stride[3] = {1, box[3], static_cast<std::int64_t>(box[3]) * box[4]};
        const std::size_t j = walks_.n++;
        walks_.tx[j] = t[0][l], walks_.ty[j] = t[1][l], walks_.tz[j] = t[2][l];
        walks_.dx[j] = delta[0][l], walks_.dy[j] = delta[1][l], walks_.dz[j] = delta[2][l];
        walks_.len[j] = len[l];
        walks_.idx[j] = static_cast<std::int64_t>(idx);
        walks_.end[j] = static_cast<std::int64_t>(endIndex);
        walks_.mx[j] = step[0][l] * stride[0];
        walks_.my[j] = step[1][l] * stride[1];
        walks_.mz[j] = step[2][l] * stride[2];
      }
    }
  }
#endif
  for (; i < n; ++i)
    prepare({q.ox[i], q.oy[i], q.oz[i]}, {q.ex[i], q.ey[i], q.ez[i]}, label, includeEnd, back,
            walks_);
  if (marks_)
    flush(walks_, labels_.data(), label, back);
  else
    flush(walks_, (label == kOccupied ? occ_ : free_).data(), 0, back);
}

// The reference: the DDA of octomap::OcTreeBaseImpl::computeRayKeys (Amanatides & Woo), with
// its float direction and double step bookkeeping, marking voxels from the one containing
// `from` up to (excluding) the one containing `to`; `includeEnd` also marks that one.
void ObservationLabels::traverse(const Vec3f& from, const Vec3f& to, std::uint8_t label,
                                 bool includeEnd) {
  const WalkStart s = startWalk(from, to, res_, inv_);
  const std::int32_t* ke = s.ke;
  const std::size_t endIndex = indexOf(ke);
  if (s.single) {
    if (includeEnd) mark(endIndex, label);
    return;
  }
  std::uint8_t* const count = (label == kOccupied ? occ_ : free_).data();
  auto bump = [count](std::size_t i) {
    count[i] = static_cast<std::uint8_t>(count[i] + (count[i] != 255));
  };
  std::size_t idx = indexOf(s.k);
  bump(idx);
  const std::ptrdiff_t stride[3] = {1, n_[0], static_cast<std::ptrdiff_t>(n_[0]) * n_[1]};
  // Scalars in registers: stores through the byte pointer may alias anything in memory, so
  // nothing the loop reads lives there. After `remaining` steps the walk reaches the end voxel
  // unless rounding made it overshoot an axis; then, as in OctoMap, only the length stops it.
  double tx = s.tMax[0], ty = s.tMax[1], tz = s.tMax[2];
  const double dx = s.tDelta[0], dy = s.tDelta[1], dz = s.tDelta[2];
  const std::ptrdiff_t mx = s.step[0] * stride[0], my = s.step[1] * stride[1],
                       mz = s.step[2] * stride[2];
  const int sx = s.step[0], sy = s.step[1], sz = s.step[2];
  int kx = s.k[0], ky = s.k[1], kz = s.k[2];
  long remaining = std::labs(static_cast<long>(ke[0]) - kx) +
                   std::labs(static_cast<long>(ke[1]) - ky) +
                   std::labs(static_cast<long>(ke[2]) - kz);
  const double len = s.length;
  for (;;) {
    if (tx < ty) {
      if (tx < tz) {
        kx += sx, idx += mx, tx += dx;
      } else {
        kz += sz, idx += mz, tz += dz;
      }
    } else if (ty < tz) {
      ky += sy, idx += my, ty += dy;
    } else {
      kz += sz, idx += mz, tz += dz;
    }
    if (--remaining <= 0 && kx == ke[0] && ky == ke[1] && kz == ke[2]) break;
    if (std::min(std::min(tx, ty), tz) > len) break;
    bump(idx);
  }
  if (includeEnd) mark(endIndex, label);
}

void ObservationLabels::traverseBack(const Vec3f& from, const Vec3f& to) {
  const WalkStart s = startWalk(from, to, res_, inv_);
  const std::size_t idx = indexOf(s.k);
  if (!claim(idx)) return;
  backStarts_.push_back(idx);
  const std::size_t endIndex = indexOf(s.ke);
  mark(endIndex, kFree);
  if (s.single) return;
  const std::int64_t stride[3] = {1, n_[0], static_cast<std::int64_t>(n_[0]) * n_[1]};
  // the vector path's back walk (a free count of 1 is its free mark)
  walkBack(s.tMax[0], s.tMax[1], s.tMax[2], s.tDelta[0], s.tDelta[1], s.tDelta[2], s.length,
           static_cast<std::int64_t>(idx), static_cast<std::int64_t>(endIndex),
           s.step[0] * stride[0], s.step[1] * stride[1], s.step[2] * stride[2], free_.data(),
           backStop_, 0);
}

}  // namespace strata::voxel_map
