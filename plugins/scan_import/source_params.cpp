#include "source_params.h"

#include <strata/errors.h>

#include <filesystem>
#include <optional>
#include <system_error>
#include <utility>
#include <vector>

namespace strata::scan_import {

namespace {

using strata::ParamBinding;
using Frames = ScanFrameBuilder::Settings;

template <class E>
using Choices = std::vector<std::pair<std::string, E>>;

// The names of a core enum, from its own name function (one spelling of each).
template <class E, class Name>
Choices<E> named(std::initializer_list<E> values, Name name) {
  Choices<E> c;
  for (E v : values) c.emplace_back(name(v), v);
  return c;
}

// The texts and choices in which the two sources' common keys differ (their defaults differ in
// the settings' initializers).
struct CommonText {
  const char* output;
  Choices<OutputKind> outputs;
  const char* minRange;
  const char* organise;
  Choices<Organisation> organisations;
};

// The keys both sources declare the same way, in the documented order; S is UosSettings or
// CloudSettings (`sequence`, `frames`, `scannerCentre`).
template <class S>
ParamBinding<S> commonKeys(const CommonText& text) {
  using Seq = decltype(S::sequence);
  using O = ObservationOptions;
  using F = ReturnFilterOptions;
  using P = ProfileOptions;
  using G = GridOptions;
  const auto frames =
      ParamBinding<Frames>()
          .choice("output", &Frames::output, text.outputs)
          .describe(text.output)
          .group(&Frames::obs,
                 ParamBinding<O>()
                     .string("sensor_label", &O::label)
                     .describe("sensorLabel of the observations")
                     .pose3d("sensor_pose", &O::sensorPose)
                     .describe("pose of the file's point frame on the robot (x y z yaw pitch "
                               "roll, m and deg)")
                     .real("range_resolution", &O::rangeResolution)
                     .unitIs("m")
                     .range(0.0, 1.0)
                     .describe("metres per unit of the 16-bit range image (0: finest of "
                               "1/2/5/10/20/50/100 mm holding the scan's farthest return)"))
          .real("start_time", &Frames::startTime)
          .unitIs("s")
          .min(0.0)
          .describe(
              "timestamp of the first scan, UNIX seconds (the files carry no time; MRPT "
              "reads 0 as 'invalid')")
          .real("period", &Frames::period)
          .unitIs("s")
          .min(0.0)
          .describe("time between consecutive scans")
          .real("odometry_sigma_xyz", &Frames::sigmaXyz)
          .unitIs("m")
          .min(0.0)
          .describe("standard deviation per axis of each odometry increment (the files give none)")
          .real("odometry_sigma_angle", &Frames::sigmaAngleDeg)
          .unitIs("deg")
          .min(0.0)
          .describe("standard deviation per angle of each odometry increment");
  const auto profiles =
      ParamBinding<P>()
          .real("beam_step", &P::beamStepDeg)
          .unitIs("deg")
          .range(0.0, 10.0)
          .describe("estimated model: angle between the beams of a raw scan (0: estimated)")
          .real("profile_step", &P::profileStepDeg)
          .unitIs("deg")
          .range(0.0, 30.0)
          .describe("estimated model: rotation between consecutive raw scans (0: estimated)")
          .integer("max_motion_degree", &P::maxMotionDegree)
          .range(0, 6)
          .describe(
              "estimated model: highest polynomial degree of the rotation axis' motion "
              "during a scan (0: the scanner stood still)");
  return ParamBinding<S>()
      .group(&S::frames, frames)
      .group(&S::sequence,
             ParamBinding<Seq>()
                 .group(&Seq::filter, ParamBinding<F>()
                                          .real("min_range", &F::minRange)
                                          .unitIs("m")
                                          .min(0.0)
                                          .describe(text.minRange)
                                          .real("max_range", &F::maxRange)
                                          .unitIs("m")
                                          .min(0.0)
                                          .describe("returns at or beyond this are rejected (0: "
                                                    "no limit)"))
                 .choice("organise", &Seq::organisation, text.organisations)
                 .describe(text.organise)
                 .group(&Seq::profiles,
                        ParamBinding<P>()
                            .choice("profile_model", &P::model,
                                    {{"auto", ProfileModel::Auto},
                                     {"origin", ProfileModel::Origin},
                                     {"estimated", ProfileModel::Estimated}})
                            .describe("how raw-scan profiles are found: origin = planes through "
                                      "the file's origin, measured from it (3DTK's sample scans); "
                                      "estimated = the scanner's centre, axis and motion during "
                                      "the scan estimated from the points (Hannover campus "
                                      "scans); auto = origin, else estimated")))
      .string("scanner_centre", &S::scannerCentre)
      .describe(
          "estimated model: 'auto', or the scanner's centre as 'height offset' in metres "
          "(along the rotation axis from the file's origin, and off the axis towards the "
          "beams)")
      .group(&S::sequence,
             ParamBinding<Seq>()
                 .group(&Seq::profiles, profiles)
                 .group(&Seq::grid, ParamBinding<G>()
                                        .real("grid_azimuth_step", &G::azimuthStepDeg)
                                        .unitIs("deg")
                                        .range(0.01, 10.0)
                                        .describe("azimuth cell of the angular grid (organise = "
                                                  "grid, or auto without profiles)")
                                        .real("grid_elevation_step", &G::elevationStepDeg)
                                        .unitIs("deg")
                                        .range(0.01, 10.0)
                                        .describe("elevation cell of the angular grid")))
      .group(&S::frames, ParamBinding<Frames>()
                             .integer("previews", &Frames::previews)
                             .range(0, 1000)
                             .describe("draw the first N scans (top view and range image PNGs) "
                                       "into the run folder"));
}

const Choices<bool> kPoseAs = {{"odometry", false}, {"ground_truth", true}};

// scanner_centre: "auto", or "height offset" in metres into the estimated model.
void readScannerCentre(const Params& p, const std::string& cfg, const std::string& centre,
                       ProfileOptions& o) {
  if (centre == "auto") return;
  const auto v = parse::reals(centre, 2);
  if (!v)
    throw ConfigError(cfg, p.instance(), "scanner_centre",
                      "'" + centre + "' is neither 'auto' nor two numbers 'height offset' (m)");
  o.scannerHeight = (*v)[0];
  o.scannerOffset = (*v)[1];
}

void checkRanges(const Params& p, const std::string& cfg, const ReturnFilterOptions& f) {
  if (f.maxRange > 0 && f.maxRange <= f.minRange)
    throw ConfigError(cfg, p.instance(), "max_range",
                      "max_range = " + std::to_string(f.maxRange) +
                          " is not above min_range = " + std::to_string(f.minRange));
}

// no_return_range: a range in metres, 0 (found in each scan) or -1 (none).
void readNoReturnRange(const Params& p, const std::string& cfg, double range,
                       ReturnFilterOptions& f) {
  if (range < 0 && range != -1.0)
    throw ConfigError(cfg, p.instance(), "no_return_range", "use a range in metres, 0 or -1");
  f.noReturnRange = range > 0 ? range : 0.0;
  f.detectNoReturn = range == 0.0;
}

void checkIntensityColumn(const Params& p, const std::string& cfg, int column) {
  if (column > 0 && column < 4)
    throw ConfigError(cfg, p.instance(), "intensity_column",
                      "columns 1 to 3 are x y z; the first extra column is 4");
}

[[noreturn]] void throwNeedsRangeImage(const Params& p, const std::string& cfg) {
  throw ConfigError(cfg, p.instance(), "output",
                    p.getString("output") + " needs a range image, but organise = none");
}

}  // namespace

const ParamBinding<UosSettings>& uosBinding() {
  using S = UosSettings;
  using Q = UosSequenceOptions;
  using R = UosReadOptions;
  static const auto b =
      ParamBinding<S>()
          .group(&S::sequence,
                 ParamBinding<Q>()
                     .path("folder", &Q::folder)
                     .required()
                     .describe("folder of 3DTK uos scans: scanNNN.3d with scanNNN.pose (and "
                               ".frames)")
                     .integer("first_scan", &Q::firstScan)
                     .min(0)
                     .describe("smallest scan number read (NNN of scanNNN.3d)")
                     .integer("last_scan", &Q::lastScan)
                     .min(-1)
                     .describe("largest scan number read, inclusive (-1: the last)")
                     .group(&Q::read, ParamBinding<R>()
                                          .choice("unit", &R::unit,
                                                  named({LengthUnit::Centimetre, LengthUnit::Metre,
                                                         LengthUnit::Millimetre},
                                                        unitName))
                                          .describe("length unit of the .3d and .pose numbers "
                                                    "(3DTK: cm; the 3dtk_uos sample scans are "
                                                    "cm)")))
          .boolean("check_units", &S::checkUnits)
          .describe(
              "stop with a data error when a scan's median range is outside 0.1 to 150 m "
              "(a wrong unit)")
          .group(&S::sequence,
                 ParamBinding<Q>()
                     .group(&Q::read, ParamBinding<R>()
                                          .integer("intensity_column", &R::intensityColumn)
                                          .range(0, 64)
                                          .describe("1-based column of the .3d lines taken as "
                                                    "intensity (4 for uosr reflectance; 0: "
                                                    "none)"))
                     .choice("pose_file", &Q::poseFile,
                             {{"pose", PoseFile::Pose},
                              {"frames", PoseFile::Frames},
                              {"none", PoseFile::None}})
                     .describe("scan poses from scanNNN.pose (initial estimate), the last line of "
                               "scanNNN.frames (slam6D's registration) or none")
                     .boolean("require_pose", &Q::requirePose)
                     .describe("a missing pose file is a data error (else: no pose)")
                     .pose3d("pose_correction", &Q::poseCorrection)
                     .describe("the scans' point frame in the frame the pose files give (x y z "
                               "yaw pitch roll, m and deg), composed onto every pose read: the "
                               "Hannover1 .pose headings are 20.8 deg off the scans' forward "
                               "axis (docs/scan-import.md)"))
          .group(&S::frames,
                 ParamBinding<Frames>()
                     .choice("pose_as", &Frames::poseIsGroundTruth, kPoseAs)
                     .describe("where the poses go: odometry (absolute + increments; 3DTK's "
                               ".pose files are odometry or initial estimates) or ground_truth"))
          .real("no_return_range", &S::noReturnRange)
          .unitIs("m")
          .min(-1.0)
          .describe(
              "returns at or beyond this are no return (0: find the scanner's max-range "
              "value in each scan; -1: none)")
          .group(&S::sequence,
                 ParamBinding<Q>()
                     .integer("calibration_scans", &Q::calibrationScans)
                     .range(0, 100)
                     .describe("estimated profile model: scans sampled evenly over the folder "
                               "before the first frame to measure the scanner's centre and beam "
                               "step once (0: per scan only)"))
          .append(commonKeys<S>(
              {"observations per scan: range_scan = CObservation3DRangeScan (organised range "
               "image, rows bottom up, plus the exact points), point_cloud = "
               "CObservationPointCloud, both = the two (the cloud labelled <sensor_label>_cloud)",
               {{"range_scan", OutputKind::RangeScan},
                {"point_cloud", OutputKind::PointCloud},
                {"both", OutputKind::Both}},
               "returns nearer than this are rejected: the robot itself (the 3dtk_uos sample "
               "scans hold 1,751-1,933 returns within 0.25 m, on the robot's body; the floor is "
               "0.4 m below the scanner)",
               "range image: auto = the raw-scan profiles of the point order, else an angular "
               "grid; profiles = profiles or a data error; grid = always the angular grid; none = "
               "no range image",
               {{"auto", Organisation::Auto},
                {"profiles", Organisation::Profiles},
                {"grid", Organisation::Grid},
                {"none", Organisation::None}}}));
  return b;
}

const ParamBinding<CloudSettings>& cloudBinding() {
  using S = CloudSettings;
  using Q = CloudSequenceOptions;
  Choices<std::optional<CloudFormat>> formats = {{"auto", std::nullopt}};  // detected per file
  for (CloudFormat f : {CloudFormat::Xyz, CloudFormat::Pcd, CloudFormat::Ply})
    formats.emplace_back(cloudFormatName(f), f);
  static const auto b =
      ParamBinding<S>()
          .group(
              &S::sequence,
              ParamBinding<Q>()
                  .path("file", &Q::input)
                  .required()
                  .describe("a point file, a folder of them, or a pattern such as scans/*.pcd "
                            "(xyz text, OctoMap scan graph, PCD, PLY; .gz/.bz2 read "
                            "transparently)")
                  .choice("format", &Q::format, formats)
                  .describe("file format (auto: from the name, else from the first bytes)")
                  .choice("unit", &Q::unit,
                          named({LengthUnit::Metre, LengthUnit::Centimetre, LengthUnit::Millimetre},
                                unitName))
                  .describe("length unit of the coordinates")
                  .choice("axes", &Q::axes,
                          named({Axes::Mrpt, Axes::Tdtk, Axes::Optical}, axesName))
                  .describe("axes of the coordinates: mrpt (x forward, y left, z up), 3dtk (x "
                            "right, y up, z forward, left-handed) or optical (x right, y down, "
                            "z forward)")
                  .integer("intensity_column", &Q::intensityColumn)
                  .range(0, 64)
                  .describe("xyz text: 1-based column taken as intensity (>= 4; 0: none)")
                  .string("intensity_field", &Q::intensityField)
                  .describe("PCD field / PLY property taken as intensity when present (empty: "
                            "none)")
                  .integer("skip_lines", &Q::skipLines)
                  .min(0)
                  .describe("xyz text: header lines to ignore in each file"))
          .real("no_return_range", &S::noReturnRange)
          .unitIs("m")
          .min(-1.0)
          .describe(
              "returns at or beyond this are no return (0: detect a max-range value; -1: "
              "none; zeros are always no return)")
          .group(&S::frames, ParamBinding<Frames>()
                                 .choice("node_pose_as", &Frames::poseIsGroundTruth, kPoseAs)
                                 .describe("where the poses of OctoMap 'NODE' lines go"))
          .append(commonKeys<S>(
              {"observations per scan: auto = CObservation3DRangeScan when the scan has a range "
               "image, else CObservationPointCloud; range_scan; point_cloud; both (the cloud "
               "labelled <sensor_label>_cloud)",
               {{"auto", OutputKind::Auto},
                {"range_scan", OutputKind::RangeScan},
                {"point_cloud", OutputKind::PointCloud},
                {"both", OutputKind::Both}},
               "returns nearer than this are rejected (0: keep all)",
               "range image: file = only the file's own organisation (PCD with HEIGHT > 1); auto "
               "= that, else the raw-scan profiles of the point order, else an angular grid; "
               "profiles = profiles or a data error; grid = always the angular grid; none = no "
               "range image",
               {{"file", Organisation::File},
                {"auto", Organisation::Auto},
                {"profiles", Organisation::Profiles},
                {"grid", Organisation::Grid},
                {"none", Organisation::None}}}));
  return b;
}

UosSettings readUosSettings(const Params& p, const std::string& cfg) {
  UosSettings s = uosBinding().read(p);
  UosSequenceOptions& o = s.sequence;
  std::error_code ec;
  if (!std::filesystem::is_directory(o.folder, ec))
    throw ConfigError(cfg, p.instance(), "folder", "no such folder: " + o.folder);
  if (o.lastScan >= 0 && o.lastScan < o.firstScan)
    throw ConfigError(
        cfg, p.instance(), "last_scan",
        std::to_string(o.lastScan) + " is before first_scan = " + std::to_string(o.firstScan));
  checkIntensityColumn(p, cfg, o.read.intensityColumn);
  checkRanges(p, cfg, o.filter);
  readNoReturnRange(p, cfg, s.noReturnRange, o.filter);
  readScannerCentre(p, cfg, s.scannerCentre, o.profiles);
  if (!s.checkUnits) o.minMedianRange = o.maxMedianRange = 0;
  if (o.organisation == Organisation::None && s.frames.output != OutputKind::PointCloud)
    throwNeedsRangeImage(p, cfg);
  return s;
}

CloudSettings readCloudSettings(const Params& p, const std::string& cfg) {
  CloudSettings s = cloudBinding().read(p);
  CloudSequenceOptions& o = s.sequence;
  checkIntensityColumn(p, cfg, o.intensityColumn);
  checkRanges(p, cfg, o.filter);
  readNoReturnRange(p, cfg, s.noReturnRange, o.filter);
  readScannerCentre(p, cfg, s.scannerCentre, o.profiles);
  if (o.organisation == Organisation::None &&
      (s.frames.output == OutputKind::RangeScan || s.frames.output == OutputKind::Both))
    throwNeedsRangeImage(p, cfg);
  return s;
}

}  // namespace strata::scan_import
