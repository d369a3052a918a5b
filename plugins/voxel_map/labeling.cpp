#include "labeling.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

namespace strata::voxel_map {

namespace {

Vec3f along(const Vec3f& o, const Vec3f& d, float t) {
  return {o.x + t * d.x, o.y + t * d.y, o.z + t * d.z};
}
Vec3f plus(const Vec3f& a, const Vec3f& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }

/// One ray broken into its free part [origin, freeEnd) and occupied part [occBegin, occEnd]
/// (Fig. 3), with the lateral half-size of the uncertainty volume.
struct Parts {
  Vec3f freeEnd, occBegin, occEnd, u, v;
  bool free = false, occupied = false;
  float lateral = 0;
};

Parts split(const MeasuredRay& r, double k, double voxel) {
  Parts p;
  const float dx = r.end.x - r.origin.x, dy = r.end.y - r.origin.y, dz = r.end.z - r.origin.z;
  const float range =
      static_cast<float>(std::sqrt(static_cast<double>(dx * dx + dy * dy + dz * dz)));
  p.freeEnd = r.end;
  p.free = range > 0;
  if (!r.hit) return p;
  p.occupied = true;
  const float half = static_cast<float>(k * r.sigmaRange);
  if (!(half > 0) || !(range > 0)) {  // point model: the end voxel only (OctoMap's)
    p.occBegin = p.occEnd = r.end;
    return p;
  }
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

void ObservationLabels::label(const std::vector<MeasuredRay>& rays, const LabelingOptions& options,
                              std::size_t maxScratchVoxels) {
  res_ = options.voxel;
  inv_ = 1.0 / res_;
  counts_ = {};
  counts_.rays = rays.size();
  std::vector<Parts> parts;
  parts.reserve(rays.size());
  std::int32_t lo[3] = {std::numeric_limits<std::int32_t>::max(),
                        std::numeric_limits<std::int32_t>::max(),
                        std::numeric_limits<std::int32_t>::max()};
  std::int32_t hi[3] = {std::numeric_limits<std::int32_t>::min(),
                        std::numeric_limits<std::int32_t>::min(),
                        std::numeric_limits<std::int32_t>::min()};
  auto grow = [&](const Vec3f& p, float pad) {
    const float c[3] = {p.x, p.y, p.z};
    for (int i = 0; i < 3; ++i) {
      lo[i] = std::min(lo[i], keyOf(c[i] - pad, inv_));
      hi[i] = std::max(hi[i], keyOf(c[i] + pad, inv_));
    }
  };
  for (const auto& r : rays) {
    parts.push_back(split(r, options.occupiedSigmas, res_));
    const Parts& p = parts.back();
    grow(r.origin, 0);
    grow(p.freeEnd, 0);
    if (p.occupied) {
      grow(p.occBegin, p.lateral);
      grow(p.occEnd, p.lateral);
    }
  }
  if (rays.empty()) {
    n_ = {0, 0, 0};
    labels_.clear();
    return;
  }
  double total = 1;
  for (int i = 0; i < 3; ++i) {
    k0_[i] = lo[i] - 1;
    n_[i] = hi[i] - lo[i] + 3;
    total *= n_[i];
  }
  if (total > static_cast<double>(maxScratchVoxels))
    throw std::invalid_argument(
        "the rays of one observation span " + std::to_string(static_cast<long long>(total)) +
        " voxels, more than the limit of " + std::to_string(maxScratchVoxels));
  labels_.resize(static_cast<std::size_t>(total));  // every entry is written below
  occ_.assign(labels_.size(), 0);
  free_.assign(labels_.size(), 0);

  for (std::size_t i = 0; i < rays.size(); ++i) {
    const MeasuredRay& r = rays[i];
    const Parts& p = parts[i];
    if (p.free) traverse(r.origin, p.freeEnd, kFree, false);
    if (!p.occupied) continue;
    traverse(p.occBegin, p.occEnd, kOccupied, true);
    if (p.lateral > 0) {
      const float l = p.lateral;
      const Vec3f offs[4] = {{l * p.u.x, l * p.u.y, l * p.u.z},
                             {-l * p.u.x, -l * p.u.y, -l * p.u.z},
                             {l * p.v.x, l * p.v.y, l * p.v.z},
                             {-l * p.v.x, -l * p.v.y, -l * p.v.z}};
      for (const auto& o : offs) traverse(plus(p.occBegin, o), plus(p.occEnd, o), kOccupied, true);
    }
  }
  const double f = options.occupiedFraction;
  const std::size_t n = labels_.size();
  std::size_t i = 0;
  for (; i < n; ++i) {
    if ((i & 7) == 0 && i + 8 <= n) {  // skip untouched runs a word at a time
      std::uint64_t a, b;
      std::memcpy(&a, occ_.data() + i, 8);
      std::memcpy(&b, free_.data() + i, 8);
      if ((a | b) == 0) {
        std::memset(labels_.data() + i, kNoLabel, 8);
        i += 7;
        continue;
      }
    }
    const unsigned occ = occ_[i], fre = free_[i];
    if (occ + fre == 0) {
      labels_[i] = kNoLabel;
      continue;
    }
    const bool occupied = occ > 0 && occ >= f * (occ + fre);
    labels_[i] = occupied ? kOccupied : kFree;
    counts_.occupiedVoxels += occupied;
    counts_.freeVoxels += !occupied;
  }
}

// The DDA of octomap::OcTreeBaseImpl::computeRayKeys (Amanatides & Woo), with its float
// direction and double step bookkeeping, marking voxels from the one containing `from` up to
// (excluding) the one containing `to`; `includeEnd` also marks that one.
void ObservationLabels::traverse(const Vec3f& from, const Vec3f& to, std::uint8_t label,
                                 bool includeEnd) {
  const float o[3] = {from.x, from.y, from.z};
  const float e[3] = {to.x, to.y, to.z};
  std::int32_t k[3], ke[3];
  for (int i = 0; i < 3; ++i) {
    k[i] = keyOf(o[i], inv_);
    ke[i] = keyOf(e[i], inv_);
  }
  const std::size_t endIndex = indexOf(ke);
  if (k[0] == ke[0] && k[1] == ke[1] && k[2] == ke[2]) {
    if (includeEnd) mark(endIndex, label);
    return;
  }
  std::uint8_t* const count = (label == kOccupied ? occ_ : free_).data();
  auto bump = [count](std::size_t i) {
    count[i] = static_cast<std::uint8_t>(count[i] + (count[i] != 255));
  };
  std::size_t idx = indexOf(k);
  bump(idx);
  float d[3] = {e[0] - o[0], e[1] - o[1], e[2] - o[2]};
  const float length =
      static_cast<float>(std::sqrt(static_cast<double>(d[0] * d[0] + d[1] * d[1] + d[2] * d[2])));
  for (float& c : d) c /= length;
  const std::ptrdiff_t stride[3] = {1, n_[0], static_cast<std::ptrdiff_t>(n_[0]) * n_[1]};
  int step[3];
  std::ptrdiff_t move[3];
  double tMax[3], tDelta[3];
  for (int i = 0; i < 3; ++i) {
    step[i] = d[i] > 0.0f ? 1 : (d[i] < 0.0f ? -1 : 0);
    move[i] = step[i] * stride[i];
    if (step[i] != 0) {
      double border = (static_cast<double>(k[i]) + 0.5) * res_;
      border += static_cast<float>(step[i] * res_ * 0.5);
      tMax[i] = (border - o[i]) / d[i];
      tDelta[i] = res_ / std::fabs(d[i]);
    } else {
      tMax[i] = tDelta[i] = std::numeric_limits<double>::max();
    }
  }
  // Scalars in registers: stores through the byte pointer may alias anything in memory, so
  // nothing the loop reads lives there. After `remaining` steps the walk reaches the end voxel
  // unless rounding made it overshoot an axis; then, as in OctoMap, only the length stops it.
  double tx = tMax[0], ty = tMax[1], tz = tMax[2];
  const double dx = tDelta[0], dy = tDelta[1], dz = tDelta[2];
  const std::ptrdiff_t mx = move[0], my = move[1], mz = move[2];
  const int sx = step[0], sy = step[1], sz = step[2];
  int kx = k[0], ky = k[1], kz = k[2];
  long remaining = std::labs(static_cast<long>(ke[0]) - kx) +
                   std::labs(static_cast<long>(ke[1]) - ky) +
                   std::labs(static_cast<long>(ke[2]) - kz);
  const double len = length;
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

}  // namespace strata::voxel_map
