/// @file walk_kernels.h
/// The DDA walks behind ObservationLabels (labeling.cpp), internal to voxel_map's core: a walk
/// is queued as its set-up (ObservationLabels::Walks: the next boundary crossings, steps and
/// voxel index in the label box) and these loops step it, the scalar one as the reference and
/// the vector ones with the same double additions and comparisons (bit-identical labels; the
/// back walks excepted, see walkAvx512Back()).
#pragma once

#include "labeling.h"

#include <algorithm>
#include <cstdint>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define STRATA_VM_AVX2 1
#endif

namespace strata::voxel_map::walks {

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

/// A back walk (LabelingOptions::backWalkStop): walkScalar's steps, each voxel marked free;
/// `stop` voxels in a row that were labelled before end it. `seen`: such voxels just before
/// the start.
void walkBack(double tx, double ty, double tz, double dx, double dy, double dz, double len,
              std::int64_t idx, std::int64_t end, std::int64_t mx, std::int64_t my, std::int64_t mz,
              std::uint8_t* labels, int stop, int seen);
void walkBack(const ObservationLabels::Walks& w, std::size_t i, std::uint8_t* labels, int stop);

/// Whether the CPU has AVX2 / AVX-512F (always false where the vector walks are not built).
bool hasAvx2();
bool hasAvx512();

#ifdef STRATA_VM_AVX2
/// Every queued walk of `w` in four AVX2 lanes: kMark stores `value`, else counts (bump()).
template <bool kMark>
__attribute__((target("avx2"))) void walkAvx2(const ObservationLabels::Walks& w,
                                              std::uint8_t* count, std::uint8_t value);
/// The counting walks in eight AVX-512 lanes.
__attribute__((target("avx512f"))) void walkAvx512(const ObservationLabels::Walks& w,
                                                   std::uint8_t* count);
/// The marking walks (occupied_fraction 0) in eight AVX-512 lanes; idle lanes store to `spare`.
__attribute__((target("avx512f"))) void walkAvx512Marks(const ObservationLabels::Walks& w,
                                                        std::uint8_t* count, std::uint8_t value,
                                                        std::int64_t spare);
/// The back walks in two groups of eight AVX-512 lanes.
__attribute__((target("avx512f"))) void walkAvx512Back(const ObservationLabels::Walks& w,
                                                       std::uint8_t* labels, int stop,
                                                       std::int64_t spare);
/// Box indices of four points (x[i], y[i], z[i]) in the box {k0[3], n[3]}.
__attribute__((target("avx2"))) void boxIndices4(const float* x, const float* y, const float* z,
                                                 double inv, const std::int32_t box[6],
                                                 std::int32_t out[4]);
/// The set-up of four walks (segments i .. i + 3 of q) in AVX2.
__attribute__((target("avx2"))) void startWalksAvx2(const ObservationLabels::Segments& q,
                                                    std::size_t i, double res, double inv,
                                                    double t[3][4], double delta[3][4],
                                                    double len[4], std::int32_t k[3][4],
                                                    std::int32_t ke[3][4], std::int32_t step[3][4]);
/// The set-up of eight walks in AVX-512 and their queueing in `w`; returns the queued lanes.
__attribute__((target("avx512f,avx2"))) unsigned queueWalksAvx512(
    const ObservationLabels::Segments& q, std::size_t i, double res, double inv,
    const std::int32_t box[6], ObservationLabels::Walks& w, std::int64_t idx[8],
    std::int64_t end[8]);
#endif

}  // namespace strata::voxel_map::walks
