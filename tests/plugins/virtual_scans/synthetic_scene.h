// A few analytic primitives ray cast into organised 3D scans with the urban paper's sensor
// layout (a yawing vertical 2D scanner: columns = vertical raw scans at 1 deg, rows bottom up
// at 0.5 deg from -45 to +45 deg), for tests and the benchmark of virtual_scans. Every hit
// carries the class of the primitive so tests can score against ground truth.
#pragma once

#include "virtual_scans/range_image.h"

#include <mrpt/obs/CObservation3DRangeScan.h>

#include <cstdint>
#include <string>
#include <vector>

namespace strata::virtual_scans::synth {

enum Class : std::uint8_t {
  kNothing = 0,
  kGround = 1,
  kWall = 2,
  kBox = 3,
  kBar = 4,
  kCanopy = 5,
  kTrunk = 6,
  kBike = 7,
};

struct V3 {
  double x = 0, y = 0, z = 0;
};

/// The scene: a ground (plane z = groundZ0 + slope * x, or none), boxes, vertical cylinders,
/// spheres (clusters of them make canopies and bikes), each with a class.
struct Scene {
  bool hasGround = true;
  double groundZ0 = 0.0;
  double groundSlopeX = 0.0;  ///< dz/dx of the ground plane
  struct Box {
    V3 lo, hi;
    Class cls;
  };
  struct Cylinder {
    double x, y, radius, z0, z1;
    Class cls;
  };
  struct Sphere {
    V3 c;
    double radius;
    Class cls;
  };
  struct Cluster {  ///< spheres with a bounding sphere, so rays test the cluster only near it
    V3 centre;
    double boundRadius;
    std::vector<Sphere> spheres;
  };
  std::vector<Box> boxes;
  std::vector<Cylinder> cylinders;
  std::vector<Cluster> clusters;

  void addBox(V3 lo, V3 hi, Class cls) { boxes.push_back({lo, hi, cls}); }
  /// `count` spheres of radius rMin..rMax uniformly inside the ellipsoid (centre, radii).
  void addScatter(V3 centre, V3 radii, int count, double rMin, double rMax, Class cls,
                  std::uint64_t seed);
  /// A bicycle-like tangle of thin spheres along tubes (wheels and frame), 1.8 m x 1.0 m.
  void addBike(double x, double y, double yaw, std::uint64_t seed);
};

struct SensorConfig {
  std::size_t cols = 360, rows = 181;
  double az0 = -M_PI;            ///< rad, azimuth of column 0 (sensor frame)
  double azStep = M_PI / 180.0;  ///< rad
  double el0 = -M_PI / 4;        ///< rad, elevation of row 0
  double elStep = M_PI / 360.0;  ///< rad
  double maxRange = 60.0;
  double noiseSigma = 0.0;  ///< m, Gaussian range noise
  std::uint64_t seed = 1;
  double height = 1.10;  ///< sensor height above the robot's foot point (m)
  double yaw = 0.0;      ///< sensor yaw on the robot (rad)
  double offsetX = 0.0, offsetY = 0.0;
};

/// Distance along the ray from `o` in direction `d` (unit) to the first hit, or -1; `cls` set.
double castRay(const Scene& scene, const V3& o, const V3& d, double maxRange, Class& cls);

/// Ray cast directly into a RangeImage (full turn when cols * azStep = 2 pi); labels per pixel
/// in the image's column-major order.
RangeImage renderImage(const Scene& scene, const SensorConfig& cfg,
                       std::vector<std::uint8_t>* labels = nullptr);

/// Ray cast into a CObservation3DRangeScan (rangeUnits 1 mm). `withPoints`: points3D with pixel
/// indices; `layout`: the spherical layout in cameraParams. `leftToRight`: scan_import's
/// column order (decreasing azimuth); `topDown`: row 0 = highest beam.
mrpt::obs::CObservation3DRangeScan::Ptr renderObservation(const Scene& scene,
                                                          const SensorConfig& cfg, bool withPoints,
                                                          bool layout, bool leftToRight = false,
                                                          bool topDown = false);

/// A small urban street: ground, two facades, a car-like box, a low wall, trees with trunks and
/// canopies, bikes, a crossbar on posts — about 65,000 rays, for the benchmark.
Scene urbanScene(std::uint64_t seed = 7);

}  // namespace strata::virtual_scans::synth
