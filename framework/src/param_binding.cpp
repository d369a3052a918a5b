#include <strata/param_binding.h>

#include "text_util.h"

#include <mrpt/core/bits_math.h>

#include <sstream>

namespace strata::detail {

std::string formatParamReal(double value) { return formatNumber(value); }

std::string formatParamFloat(float value) {
  std::ostringstream s;
  s.precision(7);
  s << value;
  return s.str();
}

namespace {
// A pose component as the INI writes it: -0 (a pitch MRPT derives from an identity rotation) is 0.
std::string poseNumber(double v) { return formatNumber(v == 0 ? 0.0 : v); }
}  // namespace

std::string formatParamPose(const mrpt::poses::CPose2D& pose) {
  return poseNumber(pose.x()) + " " + poseNumber(pose.y()) + " " +
         poseNumber(mrpt::RAD2DEG(pose.phi()));
}

std::string formatParamPose(const mrpt::poses::CPose3D& pose) {
  return poseNumber(pose.x()) + " " + poseNumber(pose.y()) + " " + poseNumber(pose.z()) + " " +
         poseNumber(mrpt::RAD2DEG(pose.yaw())) + " " + poseNumber(mrpt::RAD2DEG(pose.pitch())) +
         " " + poseNumber(mrpt::RAD2DEG(pose.roll()));
}

std::optional<std::string> canonicalPose2D(const std::string& text) {
  const auto v = parse::reals(text, 3);
  if (!v) return std::nullopt;
  return formatParamPose(mrpt::poses::CPose2D((*v)[0], (*v)[1], mrpt::DEG2RAD((*v)[2])));
}

std::optional<std::string> canonicalPose3D(const std::string& text) {
  const auto v = parse::reals(text, 6);
  if (!v) return std::nullopt;
  return formatParamPose(mrpt::poses::CPose3D((*v)[0], (*v)[1], (*v)[2], mrpt::DEG2RAD((*v)[3]),
                                              mrpt::DEG2RAD((*v)[4]), mrpt::DEG2RAD((*v)[5])));
}

double degreesToRadians(double degrees) { return mrpt::DEG2RAD(degrees); }
double radiansToDegrees(double radians) { return mrpt::RAD2DEG(radians); }

void throwBindingError(const std::string& key, const std::string& what) {
  throw Error("parameter binding of '" + key + "': " + what);
}

void throwNarrowingError(const Params& params, const std::string& key, long long value,
                         long double lowest, long double highest) {
  std::ostringstream s;
  s.precision(20);
  s << value << " does not fit in the setting it fills (" << lowest << " .. " << highest << ")";
  throw ConfigError("", params.instance(), key, s.str());
}

}  // namespace strata::detail
