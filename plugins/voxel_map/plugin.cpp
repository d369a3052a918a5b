#include "plugin.h"

#include "map_params.h"

#include "map_io.h"

#include <strata/errors.h>
#include <strata/outputs.h>
#include <strata/registry.h>

#include <mrpt/core/bits_math.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace strata::voxel_map {

ParamSchema VoxelMapPlugin::schema() {
  ParamSchema s;
  mapBinding().declare(s);
  return s;
}

void VoxelMapPlugin::configure(const Params& p) {
  const std::string& file = context().configFile;
  const std::string& section = p.instance();
  const MapSettings settings = mapBinding().read(p);
  stereoLabels_.insert(settings.stereoLabels.begin(), settings.stereoLabels.end());
  lrfLabels_.insert(settings.lrfLabels.begin(), settings.lrfLabels.end());
  for (const auto& l : stereoLabels_)
    if (lrfLabels_.count(l))
      throw ConfigError(file, section, "lrf_labels",
                        "label '" + l + "' is also a stereo label; each sensor needs its own");
  const std::string& product = settings.product;
  if (product.empty() || product.find_first_of(" \t") != std::string::npos)
    throw ConfigError(file, section, "product", "must be a name without spaces, e.g. obstacles");
  productName_ = context().instance + "." + product;
  basename_ = settings.basename;
  if (basename_.empty() || basename_.find('/') != std::string::npos)
    throw ConfigError(file, section, "basename", "must be a plain file stem, e.g. obstacle_map");

  options_ = settings.mapper;
  floorZ_ = settings.floorZ;
  colorTop_ = settings.colorTop;
  writeOt_ = settings.writeOt;
  publishEvery_ = settings.publishEvery;
  try {
    options_.validate();
  } catch (const std::invalid_argument& e) {
    // the message starts with the key it is about
    const std::string what = e.what();
    const std::string key = what.substr(0, what.find_first_of(" :/"));
    throw ConfigError(file, section, key, what);
  }
  mapper_ = std::make_unique<VoxelMapper>(options_);
}

std::vector<ProductDecl> VoxelMapPlugin::provides() const {
  return {ProductDecl::of<mrpt::maps::CSimplePointsMap>(productName_, "CSimplePointsMap")};
}

void VoxelMapPlugin::process(const Frame& frame, const Trajectory& trajectory) {
  ++frames_;
  if (seenRevision_ && *seenRevision_ != trajectory.revision() && revisions_++ == 0)
    context().log.warn(
        "the trajectory was revised during the run; the voxel map keeps the poses each frame "
        "was integrated at");
  seenRevision_ = trajectory.revision();
  if (!frame.pose) {
    ++framesWithoutPose_;
    return;
  }
  const auto& pose = *frame.pose;
  for (double v : {pose.x(), pose.y(), pose.z(), pose.yaw(), pose.pitch(), pose.roll()})
    if (!std::isfinite(v))
      throw DataError(frame.sourceRecord, frame.index,
                      "the robot pose of this frame is not finite (NaN or infinite)");
  bool any = false;
  const auto t0 = std::chrono::steady_clock::now();
  for (const auto& o : frame.observations) {
    if (!o) continue;
    try {
      if (stereoLabels_.count(o->sensorLabel)) {
        if (auto s = std::dynamic_pointer_cast<mrpt::obs::CObservation3DRangeScan>(o)) {
          mapper_->insertStereo(*s, pose);
          any = true;
        }
      } else if (lrfLabels_.count(o->sensorLabel)) {
        if (auto s = std::dynamic_pointer_cast<mrpt::obs::CObservation2DRangeScan>(o)) {
          mapper_->insertLrf(*s, pose);
          any = true;
        }
      }
    } catch (const ObservationError& e) {
      throw DataError(frame.sourceRecord, frame.index,
                      "observation '" + o->sensorLabel + "': " + e.what());
    } catch (const std::invalid_argument& e) {
      throw DataError(frame.sourceRecord, frame.index,
                      "observation '" + o->sensorLabel + "': " + e.what());
    } catch (const std::out_of_range& e) {
      throw DataError(frame.sourceRecord, frame.index,
                      "observation '" + o->sensorLabel + "': " + e.what());
    }
  }
  integrateSeconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!any) ++framesWithoutData_;
  if (publishEvery_ > 0 && frames_ % static_cast<std::size_t>(publishEvery_) == 0) publish();
}

void VoxelMapPlugin::publish() {
  auto pts = std::make_shared<mrpt::maps::CSimplePointsMap>();
  const auto keys = mapper_->obstacles();
  pts->reserve(keys.size());
  for (const auto& k : keys) {
    const auto c = mapper_->centre(k);
    pts->insertPointFast(static_cast<float>(c.x), static_cast<float>(c.y),
                         static_cast<float>(c.z - floorZ_));
  }
  obstacles_ = pts;
  context().products->put(productName_, obstacles_, context().instance);
}

void VoxelMapPlugin::finalize() { publish(); }

void VoxelMapPlugin::save() {
  if (!obstacles_) publish();
  const std::string dir = context().outputDir;
  auto write = [&](const std::string& name, auto&& fn) {
    const std::string path = joinPath(dir, name);
    writeAtomically(path, [&](const std::string& tmp) {
      try {
        fn(tmp);
      } catch (const std::runtime_error& e) {
        throw OutputError(path, e.what());
      }
    });
  };
  write(basename_ + ".bt", [&](const std::string& t) { writeBt(*mapper_, t); });
  if (writeOt_) write(basename_ + ".ot", [&](const std::string& t) { writeOt(*mapper_, t); });
  write(basename_ + ".3Dscene",
        [&](const std::string& t) { write3DScene(*mapper_, t, floorZ_, colorTop_); });
}

Report VoxelMapPlugin::report() const {
  Report r;
  const auto& st = mapper_->stats();
  const auto c = mapper_->counts();
  r.texts["product"] = productName_;
  r.texts["backend"] = mapper_->store().name();
  r.numbers["frames"] = static_cast<double>(frames_);
  r.numbers["frames_without_pose"] = static_cast<double>(framesWithoutPose_);
  r.numbers["frames_without_data"] = static_cast<double>(framesWithoutData_);
  r.numbers["stereo_observations"] = static_cast<double>(st.stereoObservations);
  r.numbers["lrf_observations"] = static_cast<double>(st.lrfObservations);
  r.numbers["stereo_points_measured"] = static_cast<double>(st.stereo.measured);
  r.numbers["stereo_points_no_match"] = static_cast<double>(st.stereo.noReturn);
  r.numbers["stereo_points_beyond_range"] = static_cast<double>(st.stereo.beyondRange);
  r.numbers["lrf_beams_measured"] = static_cast<double>(st.lrf.measured);
  r.numbers["lrf_beams_no_return"] = static_cast<double>(st.lrf.noReturn);
  r.numbers["lrf_beams_beyond_range"] = static_cast<double>(st.lrf.beyondRange);
  r.numbers["voxels_known"] = static_cast<double>(c.known);
  r.numbers["voxels_free"] = static_cast<double>(c.free);
  r.numbers["voxels_undecided"] = static_cast<double>(c.undecided);
  r.numbers["obstacle_voxels"] = static_cast<double>(c.obstacle);
  r.numbers["store_bytes"] = static_cast<double>(mapper_->store().memoryBytes());
  r.numbers["bytes_per_known_voxel"] =
      c.known ? static_cast<double>(mapper_->store().memoryBytes()) / c.known : 0.0;
  r.numbers["integrate_seconds"] = integrateSeconds_;
  r.numbers["label_seconds"] = st.labelSeconds;
  r.numbers["update_seconds"] = st.updateSeconds;
  r.numbers["trajectory_revisions_ignored"] = static_cast<double>(revisions_);
  return r;
}

}  // namespace strata::voxel_map

STRATA_EXPORT_PLUGINS(strata::pluginEntry<strata::voxel_map::VoxelMapPlugin>(
    "voxel_map", "1.0.0",
    "Bayesian 3D obstacle voxel map from omnistereo points and LRF (indoor paper Sec. III)"))
