#include "sensor_params.h"

#include <cmath>

namespace strata::virtual_scans {

namespace {

using strata::ParamBinding;

// The plugin's degree conversion (x * (pi / 180)), kept bit for bit.
constexpr double kDeg = M_PI / 180.0;

/// A key in degrees filling a member in radians.
template <class S>
ParamBinding<S> degrees(const std::string& key, double S::*member) {
  return ParamBinding<S>().real(
      key, [member](const S& s) { return s.*member / kDeg; },
      [member](S& s, double v) { s.*member = v * kDeg; });
}

// Sec. II-A, eq. (1) and (2): segmentation and object/ground classification.
ParamBinding<PerceptionParams> segmentationKeys() {
  using P = PerceptionParams;
  using E = EdgeParams;
  using G = SegmentationParams;
  using C = ClassificationParams;
  return ParamBinding<P>()
      .group(&P::edges,
             ParamBinding<E>()
                 .real("d_rel_max", &E::relMax)
                 .range(1.0, 1000)
                 .describe("Eq. 1 D_rel,max: the gradient is continuous if 1/D_rel,max < (D_ij+1 "
                           "- D_ij)/(D_ij - D_ij-1) < D_rel,max")
                 .real("d_min", &E::dMin)
                 .unitIs("m")
                 .range(0, 100)
                 .describe("Eq. 1 D_min: noise threshold; also continuous if both |range "
                           "differences| are below it"))
      .group(&P::segmentation,
             ParamBinding<G>()
                 .integer("dilation_passes", &G::dilationPasses)
                 .range(0, 20)
                 .describe("Final dilation: passes in which an edge point bordering exactly one "
                           "segment joins it")
                 .integer("min_segment_size", &G::minSegmentSize)
                 .range(1, 1000000)
                 .describe("Segments with fewer points (after dilation) are dissolved into "
                           "rough-surface points")
                 .real("min_segment_area", &G::minSegmentArea)
                 .unitIs("m^2")
                 .range(0, 1e6)
                 .describe("Segments covering less (sum of the pixels' beam cross-sections D^2 "
                           "* solid angle) are dissolved too: a leaf near the sensor has many "
                           "points but a small area"))
      .group(&P::classification,
             ParamBinding<C>()
                 .real("h_min", &C::hMin)
                 .unitIs("m")
                 .range(0.001, 100)
                 .describe("Eq. 2 H_min: minimum height of an obstacle (P_ij,z - P_ik,z > H_min)")
                 .real("r_max", &C::rMax)
                 .unitIs("m")
                 .range(0.01, 1000)
                 .describe("Eq. 2 R_max: maximum search radius (|P_ij,r - P_ik,r| < R_max)")
                 .append(degrees("alpha", &C::alphaRad))
                 .unitIs("deg")
                 .range(0.01, 89.99)
                 .describe("Eq. 2 alpha: maximum angle misalignment (|dr/dz| < tan alpha); "
                           "ground steeper than 90 deg - alpha rising more than H_min is an "
                           "object"));
}

// Sec. II-B and II-C: the virtual landmark and obstacle scans.
ParamBinding<PerceptionParams> virtualScanKeys() {
  using P = PerceptionParams;
  using L = LandmarkParams;
  using F = LandmarkFilterParams;
  using O = ObstacleParams;
  return ParamBinding<P>()
      .group(&P::landmarks,
             ParamBinding<L>()
                 .real("landmark_object_fraction", &L::minObjectFraction)
                 .range(0, 1)
                 .describe("Only segments with at least this share of object points give foot "
                           "points (0: every segment; the ground segment has about 1 %)")
                 .integer("landmark_min_column_points", &L::minColumnPoints)
                 .range(1, 10000)
                 .describe("Object points a segment needs in a vertical raw scan to give that "
                           "scan a foot point"))
      .group(&P::landmarkFilter,
             ParamBinding<F>()
                 .integer("landmark_neighbour_rays", &F::neighbourRays)
                 .range(0, 100)
                 .describe("Separated-point filter: rays on each side searched for neighbours")
                 .integer("landmark_min_neighbours", &F::minNeighbours)
                 .range(0, 200)
                 .describe("Separated-point filter: neighbours needed to keep a landmark point "
                           "(0: no filter)")
                 .real("landmark_isolation_radius", &F::isolationRadius)
                 .unitIs("m")
                 .range(0, 1000)
                 .describe("Separated-point filter: a neighbour is within max(this, relative "
                           "radius * range)")
                 .real("landmark_isolation_radius_rel", &F::isolationRadiusRel)
                 .range(0, 10)
                 .describe("Separated-point filter: neighbour radius relative to the point's range")
                 .real("landmark_min_spacing", &F::minSpacing)
                 .unitIs("m")
                 .range(0, 100)
                 .describe("Dense-point filter: a landmark point nearer than this to the last one "
                           "kept is dropped"))
      .group(
          &P::obstacles,
          ParamBinding<O>()
              .real("robot_height", &O::robotHeight)
              .unitIs("m")
              .range(0.01, 100)
              .describe("Object points whose height over ground is below this are obstacles")
              .real("robot_ground_z", &O::groundZ)
              .unitIs("m")
              .range(-100, 100)
              .describe("Height of the robot's foot point (the ground under it) in the robot frame")
              .choice(
                  "ground_far_point", &O::farPoint,
                  {{"chained", GroundFarPoint::Chained}, {"farthest", GroundFarPoint::Farthest}})
              .describe("Far end of the linear ground: farthest ground point (the paper as "
                        "written) or the farthest one chained to the robot's foot point "
                        "through ground points")
              .append(degrees("ground_max_slope", &O::maxSlopeRad))
              .unitIs("deg")
              .range(0, 89.9)
              .describe("Chained ground: steepest slope between consecutive ground points "
                        "(plus H_min steps)"));
}

}  // namespace

const strata::ParamBinding<SensorSettings>& sensorBinding() {
  using S = SensorSettings;
  using A = AdapterOptions;
  using D = DebugImageOptions;
  static const auto b =
      ParamBinding<S>()
          .string("input_label", &S::inputLabel)
          .describe(
              "Sensor label of the organised 3D scan (CObservation3DRangeScan with a range "
              "image, or CObservationRotatingScan); empty: the first such observation")
          .choice("missing_input", &S::missingInput,
                  {{"skip", MissingInput::Skip}, {"error", MissingInput::Error}})
          .describe("A frame without the 3D scan: skip it, or stop with a data error")
          .string("landmark_label", &S::landmarkLabel)
          .describe("Sensor label of the virtual landmark scan added to the frame (for SLAM)")
          .string("obstacle_label", &S::obstacleLabel)
          .describe("Sensor label of the virtual obstacle scan added to the frame (for planning)")
          .append(degrees("ray_step", &S::rayStep))
          .unitIs("deg")
          .range(0.0, 10.0)
          .describe(
              "ray spacing of the 2D scans when the raw scans are not evenly spaced about one "
              "axis (a scan taken on the move): each point goes to its nearest ray (0: a quarter "
              "of the raw-scan step)")
          .group(&S::adapter,
                 ParamBinding<A>()
                     .real("min_range", &A::minRange)
                     .unitIs("m")
                     .range(0, 1000)
                     .describe("Returns nearer than this to the sensor are dropped (robot "
                               "self-hits)")
                     .real("max_range", &A::maxRange)
                     .unitIs("m")
                     .range(0, 10000)
                     .describe("Returns farther than this are dropped; 0: keep all"))
          .string("rotating_elevations", &S::rotatingElevations)
          .unitIs("deg")
          .describe(
              "CObservationRotatingScan only (MRPT 2.5 stores no ring angles): the elevation "
              "of each ring in row order, or two values 'lowest highest' for uniform rings")
          .group(&S::perception, segmentationKeys())
          .group(&S::perception, virtualScanKeys())
          .labels("debug_frames", &S::debugFrames)
          .describe(
              "Frame indices to draw (Figs. 2, 3, 5, 6 of the paper) in save(); 'all'; empty: "
              "none")
          .group(&S::debug, ParamBinding<D>()
                                .integer("debug_cell_pixels", &D::cellPixels)
                                .range(1, 16)
                                .describe("Pixels per range-image cell in the edge and segment "
                                          "pictures")
                                .real("debug_view_radius", &D::viewRadius)
                                .unitIs("m")
                                .range(1, 1000)
                                .describe("Radius around the robot drawn in the point-cloud "
                                          "pictures"));
  return b;
}

}  // namespace strata::virtual_scans
