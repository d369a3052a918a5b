#include "map_params.h"

namespace strata::voxel_map {

namespace {

using strata::ParamBinding;

// Sec. III and Fig. 3: the voxels an observation labels.
ParamBinding<MapperOptions> labellingKeys() {
  using M = MapperOptions;
  using L = LabelingOptions;
  using R = RayOptions;
  return ParamBinding<M>()
      .choice("backend", &M::backend, {{"own", Backend::Own}, {"octomap", Backend::Octomap}})
      .describe("Voxel storage: own (blocked hash grid, fast) or octomap (octomap::OcTree)")
      .group(&M::labeling, ParamBinding<L>()
                               .real("voxel", &L::voxel)
                               .unitIs("m")
                               .range(0.001, 10)
                               .describe("Voxel edge (paper Sec. III: 5 cm)"))
      .group(&M::rays, ParamBinding<R>()
                           .real("max_range", &R::maxRange)
                           .unitIs("m")
                           .range(0.01, 1000)
                           .describe("Use data within this horizontal distance of the robot "
                                     "(paper Sec. III: 3 m)"))
      .group(&M::labeling,
             ParamBinding<L>()
                 .real("occupied_sigmas", &L::occupiedSigmas)
                 .range(0, 10)
                 .describe("Half-size of the occupied uncertainty volume around a point, in "
                           "range/direction sigmas (Fig. 3; 0 = the point's voxel only)")
                 .real("occupied_fraction", &L::occupiedFraction)
                 .range(0, 1)
                 .describe("A voxel crossed by several rays of one observation is occupied when "
                           "at least this fraction of them say so (0: any, OctoMap's rule; the "
                           "paper does not say)")
                 .integer("back_walk_stop", &L::backWalkStop)
                 .range(0, 1000)
                 .describe("0: walk every ray whole (exact labels). n: walk the free part of each "
                           "ray with a return from its point back towards the sensor and stop "
                           "after n voxels in a row that earlier rays of the observation made "
                           "free (faster, approximate; needs occupied_fraction 0)"))
      .group(&M::rays, ParamBinding<R>()
                           .boolean("far_points_free", &R::farPointsFree)
                           .describe("Points beyond max_range clear the voxels up to it (else "
                                     "they are dropped)"));
}

// Eqs. 1-2: the Bayesian update and its sensor models.
ParamBinding<MapperOptions> bayesKeys() {
  using M = MapperOptions;
  using S = SensorModel;
  const std::string ref = ", eqs. 1-2 (paper cites its ref. [8] without values)";
  const auto model = [&ref](const std::string& prefix, const std::string& name) {
    return ParamBinding<S>()
        .real(prefix + "_p_o_e", &S::pDetectGivenObstacle)
        .range(1e-6, 1 - 1e-6)
        .describe(name + " P(O|E)" + ref)
        .real(prefix + "_p_o_note", &S::pDetectGivenFree)
        .range(1e-6, 1 - 1e-6)
        .describe(name + " P(O|~E)" + ref);
  };
  return ParamBinding<M>()
      .real("prior", &M::prior)
      .range(1e-6, 1 - 1e-6)
      .describe("P(E) of a voxel never observed (eqs. 1-2)")
      .group(&M::stereo, model("stereo", "Stereo"))
      .group(&M::lrf, model("lrf", "LRF"))
      .real("obstacle_threshold", &M::obstacleThreshold)
      .range(1e-6, 1 - 1e-6)
      .describe("Obstacle voxels have P(E) above this (paper Sec. III-C: 0.8)")
      .real("free_threshold", &M::freeThreshold)
      .range(1e-6, 1 - 1e-6)
      .describe("Observed voxels below this count as free in the report and the .bt")
      .real("clamp_min", &M::clampMin)
      .range(1e-9, 0.5)
      .describe("P(E) never drops below this (numerical floor; the paper has no clamping)")
      .real("clamp_max", &M::clampMax)
      .range(0.5, 1 - 1e-9)
      .describe("P(E) never exceeds this (numerical ceiling; the paper has no clamping)");
}

// The sensors' uncertainties.
ParamBinding<RayOptions> sensorSigmaKeys() {
  using R = RayOptions;
  return ParamBinding<R>()
      .real("stereo_sigma_range", &R::stereoSigmaRange)
      .unitIs("m")
      .min(0)
      .describe("Stereo range sigma when an observation has no sigma_range layer and stdError <= 0")
      .angle("stereo_sigma_direction", &R::stereoSigmaDirection)
      .unitIs("deg")
      .range(0, 90)
      .describe("Stereo direction sigma when there is no sigma_direction_urad layer")
      .real("lrf_sigma_range", &R::lrfSigmaRange)
      .unitIs("m")
      .min(0)
      .describe("LRF range sigma (SICK: ~1 cm)")
      .angle("lrf_sigma_direction", &R::lrfSigmaDirection)
      .unitIs("deg")
      .range(0, 90)
      .describe("LRF direction sigma (a quarter of the 0.5 deg beam spacing)")
      .boolean("lrf_no_return_free", &R::lrfNoReturnFree)
      .describe("LRF beams without echo clear their ray up to max_range");
}

}  // namespace

const strata::ParamBinding<MapSettings>& mapBinding() {
  using S = MapSettings;
  static const auto b =
      ParamBinding<S>()
          .labels("stereo_labels", &S::stereoLabels)
          .describe("Labels of the stereo range observations (CObservation3DRangeScan)")
          .labels("lrf_labels", &S::lrfLabels)
          .describe("Labels of the LRF scans (CObservation2DRangeScan)")
          .group(&S::mapper, labellingKeys())
          .group(&S::mapper, bayesKeys())
          .group(&S::mapper,
                 ParamBinding<MapperOptions>().group(&MapperOptions::rays, sensorSigmaKeys()))
          .real("floor_z", &S::floorZ)
          .unitIs("m")
          .describe("World z of the floor: products give z - floor_z")
          .string("product", &S::product)
          .describe("Obstacle voxel centres published as <instance>.<product> (CSimplePointsMap)")
          .integer("publish_every", &S::publishEvery)
          .min(0)
          .describe("Also publish the product every n frames (0: at finalize only)")
          .outputName("basename", &S::basename)
          .describe("Output stem: <basename>.bt, .ot (with write_ot) and .3Dscene")
          .boolean("write_ot", &S::writeOt)
          .describe("Also write the full-probability OctoMap .ot")
          .real("color_top", &S::colorTop)
          .unitIs("m")
          .min(0.01)
          .describe("Height of the top of the .3Dscene colour scale");
  return b;
}

}  // namespace strata::voxel_map
