/// @file panoramic_camera.h
/// The omnidirectional stereo camera model of the indoor paper (Sec. II-A) as the simulator
/// uses it: the SDK's cylindrical panorama and rig (strata/camera_models.h, which documents
/// the layout and how it is stored in CObservationStereoImages), under the simulator's names.
#pragma once

#include <strata/camera_models.h>

namespace strata::sim_world {

using CylindricalCamera = strata::CylindricalPanorama;
using strata::decodeRig;
using strata::encodeRig;
using strata::OmniStereoRig;
using strata::rigJson;

}  // namespace strata::sim_world
