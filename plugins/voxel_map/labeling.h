/// @file labeling.h
/// Voxel attributes from one observation (indoor paper Sec. III-A, Fig. 3): every voxel a ray
/// of the observation crosses is *free* before the uncertainty volume around the observed
/// point, *occupied* inside it, and *unknown* behind it; rays without a measurement label
/// nothing. Each voxel gets one attribute per observation, so the Bayesian update (eqs. 1-2)
/// is applied once per voxel and observation. Where several rays of one observation cross a
/// voxel (Fig. 3 shows one pixel's region; near the sensor many pixels share a voxel) it is
/// occupied when at least `occupiedFraction` of those rays say occupied (0: any ray, OctoMap's
/// rule; the paper does not say).
///
/// Voxel keys are OctoMap's without its offset: voxel (i, j, k) is the cube
/// [i r, (i + 1) r) x [j r, (j + 1) r) x [k r, (k + 1) r) of the world frame, r = voxel size.
/// Rays are traversed like octomap::OcTree::computeRayKeys (Amanatides & Woo), in the same
/// float arithmetic, so a point model (no uncertainty volume) labels exactly the voxels
/// OcTree::insertPointCloud updates.
///
/// Speed (the labels do not depend on it; the loops are in walk_kernels.h): the rays' DDA walks
/// run eight at a time in AVX-512 lanes, four in AVX2 (the same double additions and
/// comparisons as the scalar walk, so bit-identical; the scalar walk is the reference and the
/// fallback without AVX2, `setReference(true)` forces it); with occupiedFraction 0 they store
/// the labels directly instead of counting rays (README: "How the integration is fast"); and
/// the scratch box is aligned to the store's 8 x 8 x 8 blocks so that a consumer visits only
/// the blocks holding labels (`forEachBlock`).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace strata::voxel_map {

struct Vec3f {
  float x = 0, y = 0, z = 0;
};

/// Integer voxel coordinates (see the file comment).
struct VoxelKey {
  std::int32_t x = 0, y = 0, z = 0;
  bool operator==(const VoxelKey& o) const { return x == o.x && y == o.y && z == o.z; }
};

enum Label : std::uint8_t { kNoLabel = 0, kFree = 1, kOccupied = 2 };

/// One measured ray in the world frame.
struct MeasuredRay {
  Vec3f origin;              ///< sensor centre (m)
  Vec3f end;                 ///< observed point, or the end of a ray without return (m)
  float sigmaRange = 0;      ///< 1-sigma range uncertainty along the ray (m)
  float sigmaDirection = 0;  ///< 1-sigma direction uncertainty (rad)
  bool hit = true;           ///< false: no return, free up to `end`, nothing occupied
};

/// How rays become labels.
struct LabelingOptions {
  double voxel = 0.05;          ///< voxel edge (m), paper Sec. III: 5 cm
  double occupiedSigmas = 0.5;  ///< half-size of the uncertainty volume in sigmas (Fig. 3)
  /// A voxel crossed by several rays of one observation is occupied when at least this fraction
  /// of them say so (0: any of them, as OctoMap's insertPointCloud).
  double occupiedFraction = 0.6;
  /// 0: every ray's free part is walked whole (the exact labels). n > 0: the free parts of rays
  /// with a return are walked backwards, from the observed point towards the sensor, and stop
  /// after n consecutive voxels that earlier rays of the observation already made free (near
  /// the sensor many rays share every voxel); a ray whose free part starts in the voxel where an
  /// earlier one's did (its end voxel) is not walked again, whatever its origin (one origin
  /// per observation, as the sensors give). Approximate (README: "Back walks"); needs
  /// occupiedFraction 0, since the free counts are no longer complete.
  int backWalkStop = 0;
};

/// Counters of one labelling pass.
struct LabelCounts {
  std::size_t rays = 0, freeVoxels = 0, occupiedVoxels = 0;
  std::size_t backWalks = 0;  ///< back walks (one per end voxel; 0 without back_walk_stop)
};

/// The labels of one observation over a dense scratch box around it (reused between calls).
class ObservationLabels {
 public:
  ObservationLabels();
  ~ObservationLabels();
  ObservationLabels(ObservationLabels&&) noexcept;
  ObservationLabels& operator=(ObservationLabels&&) noexcept;

  /// Label every voxel the rays cross (replacing the previous observation's labels).
  /// Throws std::invalid_argument when the rays span more than `maxScratchVoxels`.
  void label(const std::vector<MeasuredRay>& rays, const LabelingOptions& options,
             std::size_t maxScratchVoxels = 256u << 20);

  /// Call f(VoxelKey, Label) for every labelled voxel, z slowest, x fastest.
  template <class F>
  void forEach(F&& f) const {
    for (int z = 0; z < n_[2]; ++z)
      for (int y = 0; y < n_[1]; ++y) {
        const std::uint8_t* row =
            labels_.data() + (static_cast<std::size_t>(z) * n_[1] + y) * n_[0];
        for (int x = 0; x < n_[0]; ++x)
          if (row[x]) f(VoxelKey{k0_[0] + x, k0_[1] + y, k0_[2] + z}, static_cast<Label>(row[x]));
      }
  }
  /// The 8 x 8 x 8 blocks of the box holding at least one label (blocks aligned to multiples
  /// of 8 in every key): f(blockOrigin, const uint8_t* labels, rowStride, sliceStride) where the
  /// label of voxel blockOrigin + (x, y, z) is labels[x + y * rowStride + z * sliceStride].
  template <class F>
  void forEachBlock(F&& f) const {
    const std::size_t row = static_cast<std::size_t>(n_[0]);
    const std::size_t slice = row * n_[1];
    const int bx = n_[0] / kBlock, by = n_[1] / kBlock, bz = n_[2] / kBlock;
    for (int z = 0; z < bz; ++z)
      for (int y = 0; y < by; ++y)
        for (int x = 0; x < bx; ++x)
          if (dirty_[(static_cast<std::size_t>(z) * by + y) * bx + x])
            f(VoxelKey{k0_[0] + kBlock * x, k0_[1] + kBlock * y, k0_[2] + kBlock * z},
              labels_.data() + kBlock * (x + y * row + z * slice), row, slice);
  }
  /// Rows of the box: f(firstKeyOfRow, const uint8_t* labels, count); for fast consumers.
  template <class F>
  void forEachRow(F&& f) const {
    for (int z = 0; z < n_[2]; ++z)
      for (int y = 0; y < n_[1]; ++y)
        f(VoxelKey{k0_[0], k0_[1] + y, k0_[2] + z},
          labels_.data() + (static_cast<std::size_t>(z) * n_[1] + y) * n_[0], n_[0]);
  }
  const LabelCounts& counts() const { return counts_; }
  /// Bytes held by the scratch box.
  std::size_t scratchBytes() const {
    return labels_.capacity() + occ_.capacity() + free_.capacity() + dirty_.capacity();
  }
  /// true: walk every ray with the scalar reference DDA (for tests; same labels).
  void setReference(bool reference) { reference_ = reference; }
  /// Whether label() uses the AVX2 walk (the CPU has AVX2 and setReference(false)).
  bool vectorized() const;
  /// false: four AVX2 lanes even where the CPU has AVX-512 (for tests; same labels).
  void allowAvx512(bool allow) { avx512_ = allow; }

  static constexpr int kBlock = 8;  ///< box alignment (the own store's block side)

  /// Prepared DDA walks of one kind (free or occupied), structure of arrays for the lanes.
  struct Walks {
    std::vector<double> tx, ty, tz, dx, dy, dz, len;
    std::vector<std::int64_t> idx, end, mx, my, mz;
    std::size_t n = 0;  ///< walks held (the arrays are sized to a chunk once)
    std::size_t size() const { return n; }
    void clear() { n = 0; }
    void reserve(std::size_t capacity);
  };
  /// Segments to walk, queued before their set-up (structure of arrays).
  struct Segments {
    std::vector<float> ox, oy, oz, ex, ey, ez;
    void clear();
    std::size_t size() const { return ox.size(); }
    void push(const Vec3f& from, const Vec3f& to);
  };
  struct RayParts;  ///< one ray split into its parts (labeling.cpp)

 private:
  void traverse(const Vec3f& from, const Vec3f& to, std::uint8_t label, bool includeEnd);
  /// Back walks: keep the first queued walk from each voxel (later ones would retrace it).
  void keepFirstBackWalks();
  /// The reference back walk: free voxels from the one after `from`'s (the observed point's)
  /// towards `to`'s (the sensor's, marked), stopping after backStop_ voxels already free.
  void traverseBack(const Vec3f& from, const Vec3f& to);
  /// The set-up of traverse(): marks the first (unless `back`) and with includeEnd the last
  /// voxel and queues the remaining walk in `walks`.
  void prepare(const Vec3f& from, const Vec3f& to, std::uint8_t label, bool includeEnd, bool back,
               Walks& walks);
  /// Walk the queued walks: value 0 counts the rays per voxel in `target` (saturating), else
  /// stores `value` there (marks_); `back`: the back walks, one by one in queue order.
  void flush(Walks& walks, std::uint8_t* target, std::uint8_t value, bool back);
  /// Set up and walk the queued segments (AVX2), then clear them.
  void flushSegments(Segments& segments, std::uint8_t label, bool includeEnd, bool back = false);
  void setupAndWalk(const Segments& segments, std::size_t begin, std::size_t end,
                    std::uint8_t label, bool includeEnd, bool back);
  /// The stages of label(): the rays' bounding box (and, in the vector path, their segments
  /// queued); the scratch box over it; every walk; the labels of the box and their counts.
  struct Bounds;
  Bounds collectRays(const std::vector<MeasuredRay>& rays, const LabelingOptions& options,
                     bool fast);
  void allocateBox(const Bounds& bounds, const LabelingOptions& options, bool fast,
                   std::size_t maxScratchVoxels);
  void walkRays(const std::vector<MeasuredRay>& rays, const LabelingOptions& options, bool fast);
  void countMarkedLabels();
  void labelsFromCounts(double occupiedFraction);
  /// Queue one segment of the vector path (back walks from the point towards the sensor).
  void queueSegment(const Vec3f& from, const Vec3f& to, std::uint8_t label, bool back);
  std::size_t indexOf(const std::int32_t k[3]) const {
    return (static_cast<std::size_t>(k[2] - k0_[2]) * n_[1] + (k[1] - k0_[1])) * n_[0] +
           (k[0] - k0_[0]);
  }
  /// Back walks: true the first time voxel i starts one (claimed_), false after.
  bool claim(std::size_t i) {
    const std::uint64_t bit = std::uint64_t{1} << (i & 63);
    const bool first = !(claimed_[i >> 6] & bit);
    claimed_[i >> 6] |= bit;
    return first;
  }
  void mark(std::size_t i, std::uint8_t label) {
    if (marks_) {  // occupied wins: free marks never overwrite it
      labels_[i] = std::max(labels_[i], label);
      return;
    }
    std::uint8_t& c = (label == kOccupied ? occ_ : free_)[i];
    c = static_cast<std::uint8_t>(c + (c != 255));
  }

  double res_ = 0.05, inv_ = 20;
  std::array<std::int32_t, 3> k0_{}, n_{};
  std::vector<std::uint8_t> labels_, occ_, free_;  ///< labels; rays per voxel (saturating)
  std::vector<std::uint8_t> dirty_;                ///< per 8^3 block of the box: any label
  Walks walks_;
  Segments freeSegments_, backSegments_, occSegments_;  ///< backSegments_: point to sensor
  std::vector<Vec3f> occPoints_;                        ///< occupied parts of a single point
  std::vector<std::uint8_t> rule_;  ///< label of (occupied count << 8 | free count)
  double ruleFraction_ = -1;        ///< occupiedFraction rule_ was made for
  bool reference_ = false, avx512_ = true;
  std::vector<std::uint64_t> claimed_;   ///< back walks: a bit per voxel, a walk starts there
  std::vector<std::size_t> backStarts_;  ///< back walks: their start voxels (occupied)
  int backStop_ = 0;                     ///< LabelingOptions::backWalkStop of the current label()
  /// occupied_fraction 0 (any occupied ray wins) in the vector path: the walks store labels
  /// straight into labels_ (free walks first, then the occupied parts over them), no counts
  bool marks_ = false;
  LabelCounts counts_;
};

/// OctoMap's coordToKey without the offset: floor(c / r), computed as floor(c * (1 / r)).
/// (Truncation and a correction instead of std::floor, which is a library call on baseline
/// x86-64; the same value for every finite argument.)
inline std::int32_t keyOf(double c, double inverseVoxel) {
  const double v = inverseVoxel * c;
  if (!(std::fabs(v) < 1e18)) return static_cast<std::int32_t>(std::floor(v));
  const auto t = static_cast<std::int64_t>(v);
  return static_cast<std::int32_t>(t - (v < static_cast<double>(t)));
}

}  // namespace strata::voxel_map
