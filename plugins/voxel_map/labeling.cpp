#include "labeling.h"

#include "walk_kernels.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

namespace strata::voxel_map {

using namespace walks;

namespace {

constexpr std::size_t kWalkChunk = 4096;  // walks queued before a flush (fits in L2)

std::int32_t floorBlock(std::int32_t k) {
  return k & ~(ObservationLabels::kBlock - 1);  // two's complement: floor to a multiple of 8
}
std::int32_t ceilBlock(std::int32_t k) { return floorBlock(k + ObservationLabels::kBlock - 1); }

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

namespace {

/// The segments of one ray: free part, occupied part and its four lateral copies (Fig. 3);
/// with back walks a hit ray's free part is walked from its end (walk(.., back = true)).
template <class Walk>
void forEachSegment(const MeasuredRay& r, const Parts& p, bool backWalks, Walk&& walk) {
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
    for (const auto& o : offs) walk(plus(p.occBegin, o), plus(p.occEnd, o), kOccupied, true, false);
  }
}

}  // namespace

/// The extreme coordinates of the rays' parts (keyOf is monotonic: the same keys as per point).
struct ObservationLabels::Bounds {
  float lo[3] = {std::numeric_limits<float>::max(), std::numeric_limits<float>::max(),
                 std::numeric_limits<float>::max()};
  float hi[3] = {std::numeric_limits<float>::lowest(), std::numeric_limits<float>::lowest(),
                 std::numeric_limits<float>::lowest()};
  void grow(const Vec3f& p, float pad) {
    const float c[3] = {p.x, p.y, p.z};
    for (int i = 0; i < 3; ++i) {
      lo[i] = std::min(lo[i], c[i] - pad);
      hi[i] = std::max(hi[i], c[i] + pad);
    }
  }
};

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
  const Bounds bounds = collectRays(rays, options, fast);
  if (rays.empty()) {
    n_ = {0, 0, 0};
    labels_.clear();
    dirty_.clear();
    return;
  }
  allocateBox(bounds, options, fast, maxScratchVoxels);
  walkRays(rays, options, fast);
  counts_.backWalks = backStarts_.size();
  if (marks_)
    countMarkedLabels();
  else
    labelsFromCounts(options.occupiedFraction);
}

void ObservationLabels::queueSegment(const Vec3f& from, const Vec3f& to, std::uint8_t label,
                                     bool back) {
  if (back)
    backSegments_.push(to, from);  // from the point towards the sensor
  else if (label == kOccupied && from.x == to.x && from.y == to.y && from.z == to.z)
    occPoints_.push_back(to);  // the point model's end voxel: a mark, no walk
  else
    (label == kOccupied ? occSegments_ : freeSegments_).push(from, to);
}

ObservationLabels::Bounds ObservationLabels::collectRays(const std::vector<MeasuredRay>& rays,
                                                         const LabelingOptions& options,
                                                         bool fast) {
  freeSegments_.clear();
  backSegments_.clear();
  occSegments_.clear();
  occPoints_.clear();
  const bool backWalks = backStop_ > 0;
  Bounds b;
  if (fast && !(options.occupiedSigmas > 0)) {
    // the point model's parts as split() and forEachSegment() make them, without their
    // generality (a third of the time of a back-walk observation otherwise)
    for (const auto& r : rays) {
      b.grow(r.origin, 0);
      b.grow(r.end, 0);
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
    return b;
  }
  auto queue = [this](const Vec3f& from, const Vec3f& to, std::uint8_t label, bool, bool back) {
    queueSegment(from, to, label, back);
  };
  for (const auto& r : rays) {
    const Parts p = split(r, options.occupiedSigmas, res_);
    b.grow(r.origin, 0);
    b.grow(p.freeEnd, 0);
    if (p.occupied && !p.point) {
      b.grow(p.occBegin, p.lateral);
      b.grow(p.occEnd, p.lateral);
    }
    if (fast) forEachSegment(r, p, backWalks, queue);
  }
  return b;
}

void ObservationLabels::allocateBox(const Bounds& bounds, const LabelingOptions& options, bool fast,
                                    std::size_t maxScratchVoxels) {
  // at least one voxel of margin (a walk may overshoot an axis by one voxel through rounding),
  // aligned to the store's blocks
  double total = 1;
  for (int i = 0; i < 3; ++i) {
    k0_[i] = floorBlock(keyOf(bounds.lo[i], inv_) - 1);
    n_[i] = ceilBlock(keyOf(bounds.hi[i], inv_) + 2) - k0_[i];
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
    labels_.resize(size);  // every entry of the box is written by labelsFromCounts()
    growScratch(occ_, size);
    growScratch(free_, size);
    occ_.assign(size, 0);
    free_.assign(size, 0);
  }
  backStarts_.clear();
  if (backStop_ > 0) claimed_.assign((size + 63) / 64, 0);
}

void ObservationLabels::walkRays(const std::vector<MeasuredRay>& rays,
                                 const LabelingOptions& options, bool fast) {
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
    return;
  }
  // the order of the vector path: whole free parts, back walks (ray order), occupied parts
  const bool backWalks = backStop_ > 0;
  for (const int pass : {0, 1, 2}) {
    auto walk = [this, pass](const Vec3f& from, const Vec3f& to, std::uint8_t label,
                             bool includeEnd, bool back) {
      if (pass == 0 && label == kFree && !back) traverse(from, to, label, includeEnd);
      if (pass == 1 && back) traverseBack(to, from);
      if (pass == 2 && label == kOccupied) traverse(from, to, label, includeEnd);
    };
    for (const auto& r : rays)
      forEachSegment(r, split(r, options.occupiedSigmas, res_), backWalks, walk);
    if (pass == 1)
      for (const std::size_t i : backStarts_) mark(i, kOccupied);
  }
}

namespace {

/// Clears the blocks' flags, then calls f(i0, flag) for every run of 8 voxels along x of the
/// box (i0: the index of its first voxel), with the flag of the 8^3 block holding it.
template <class F>
void forEachRunOfEight(const std::array<std::int32_t, 3>& n, std::vector<std::uint8_t>& flags,
                       F&& f) {
  constexpr int kBlock = ObservationLabels::kBlock;
  const int bx = n[0] / kBlock, by = n[1] / kBlock, bz = n[2] / kBlock;
  flags.assign(static_cast<std::size_t>(bx) * by * bz, 0);
  for (int z = 0; z < n[2]; ++z)
    for (int y = 0; y < n[1]; ++y) {
      const std::size_t row = (static_cast<std::size_t>(z) * n[1] + y) * n[0];
      std::uint8_t* flag =
          flags.data() + (static_cast<std::size_t>(z / kBlock) * by + y / kBlock) * bx;
      for (int b = 0; b < bx; ++b) f(row + static_cast<std::size_t>(b) * kBlock, flag[b]);
    }
}

}  // namespace

void ObservationLabels::countMarkedLabels() {
  // the labels are final: note the blocks holding labels and count them
  constexpr std::uint64_t ones = 0x0101010101010101ull;
  std::size_t nFree = 0, nOcc = 0;
  const std::uint8_t* const in = labels_.data();
  forEachRunOfEight(n_, dirty_, [&](std::size_t i0, std::uint8_t& dirty) {
    std::uint64_t w;
    std::memcpy(&w, in + i0, 8);
    if (w == 0) return;
    dirty = 1;
    // bytes are 0, kFree = 1 or kOccupied = 2: the byte sums by one multiply each
    nFree += static_cast<std::size_t>(((w & ones) * ones) >> 56);
    nOcc += static_cast<std::size_t>((((w >> 1) & ones) * ones) >> 56);
  });
  counts_.freeVoxels = nFree;
  counts_.occupiedVoxels = nOcc;
}

void ObservationLabels::labelsFromCounts(double f) {
  // labels from the counts (the occupied_fraction rule) by a table of every count pair, 8 voxels
  // at a time, noting the blocks holding labels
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
  forEachRunOfEight(n_, dirty_, [&](std::size_t i0, std::uint8_t& dirty) {
    std::uint64_t a, c;
    std::memcpy(&a, occ + i0, 8);
    std::memcpy(&c, fre + i0, 8);
    if ((a | c) == 0) {
      std::memset(out + i0, kNoLabel, 8);
      return;
    }
    dirty = 1;
    for (std::size_t i = i0; i < i0 + kBlock; ++i) {
      const std::uint8_t l = rule[static_cast<unsigned>(occ[i]) << 8 | fre[i]];
      out[i] = l;
      ++histogram[l];
    }
  });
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
