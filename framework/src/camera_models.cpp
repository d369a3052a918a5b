#include <strata/camera_models.h>

#include <mrpt/poses/CPose3D.h>
#include <mrpt/poses/CPose3DQuat.h>

#include <cmath>
#include <sstream>

namespace strata {

namespace {
constexpr double kPi = 3.14159265358979323846;
double deg2rad(double d) { return d * kPi / 180.0; }
double rad2deg(double r) { return r * 180.0 / kPi; }
}  // namespace

mrpt::math::TPoint3D SphericalRangeImageLayout::direction(double row, double col) const {
  const double az = azimuth(col), el = elevation(row);
  return {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)};
}

void encodeLayout(const SphericalRangeImageLayout& l, mrpt::img::TCamera& cam) {
  cam.ncols = static_cast<std::uint32_t>(l.cols);
  cam.nrows = static_cast<std::uint32_t>(l.rows);
  cam.setIntrinsicParamsFromValues(1.0 / l.azimuthStep, 1.0 / l.elevationStep,
                                   -l.azimuth0 / l.azimuthStep, -l.elevation0 / l.elevationStep);
  cam.dist.fill(0.0);
  cam.cameraName = kSphericalRangeImageName;
}

std::optional<SphericalRangeImageLayout> decodeSphericalLayout(const mrpt::img::TCamera& cam) {
  if (cam.cameraName != kSphericalRangeImageName || !std::isfinite(cam.fx()) ||
      !std::isfinite(cam.fy()) || cam.fx() == 0 || cam.fy() == 0)
    return std::nullopt;
  SphericalRangeImageLayout l;
  l.cols = cam.ncols;
  l.rows = cam.nrows;
  l.azimuthStep = 1.0 / cam.fx();
  l.azimuth0 = -cam.cx() / cam.fx();
  l.elevationStep = 1.0 / cam.fy();
  l.elevation0 = -cam.cy() / cam.fy();
  return l;
}

double CylindricalPanorama::focal() const {
  return 0.5 * height / std::tan(0.5 * deg2rad(vfovDeg));
}

double CylindricalPanorama::azimuth(double u) const { return kPi - 2.0 * kPi * u / width; }

double CylindricalPanorama::column(double az) const {
  double u = (kPi - az) * width / (2.0 * kPi);
  u = std::fmod(u, static_cast<double>(width));
  if (u < 0) u += width;
  if (u >= width - 0.5) u -= width;
  return u;
}

mrpt::math::TPoint3D CylindricalPanorama::pixelToRay(double u, double v) const {
  const double az = azimuth(u);
  mrpt::math::TPoint3D r(std::cos(az), std::sin(az), (cy() - v) / focal());
  const double n = r.norm();
  return {r.x / n, r.y / n, r.z / n};
}

std::optional<std::pair<double, double>> CylindricalPanorama::pointToPixel(
    const mrpt::math::TPoint3D& p) const {
  const double rho = std::hypot(p.x, p.y);
  if (rho < 1e-9) return std::nullopt;
  return std::make_pair(column(std::atan2(p.y, p.x)), cy() - focal() * p.z / rho);
}

mrpt::math::TPoint3D OmniStereoRig::triangulate(double u, double vUpper, double d) const {
  const double rho = rhoFromDisparity(d);
  const double az = camera.azimuth(u);
  const double z = upperCenter().z + (camera.cy() - vUpper) * rho / camera.focal();
  return {rho * std::cos(az), rho * std::sin(az), z};
}

void encodePanorama(const CylindricalPanorama& c, mrpt::img::TCamera& cam, const char* name) {
  cam.ncols = static_cast<std::uint32_t>(c.width);
  cam.nrows = static_cast<std::uint32_t>(c.height);
  cam.setIntrinsicParamsFromValues(c.width / (2.0 * kPi), c.focal(), 0.5 * c.width, c.cy());
  cam.dist.fill(0.0);
  cam.focalLengthMeters = 0;
  cam.cameraName = name;
}

std::optional<CylindricalPanorama> decodePanorama(const mrpt::img::TCamera& cam, const char* name) {
  if (cam.cameraName != name || cam.nrows == 0 || cam.ncols == 0 || !(cam.fy() > 0))
    return std::nullopt;
  CylindricalPanorama c;
  c.width = static_cast<int>(cam.ncols);
  c.height = static_cast<int>(cam.nrows);
  c.vfovDeg = rad2deg(2.0 * std::atan(0.5 * cam.nrows / cam.fy()));
  return c;
}

void encodeRig(const OmniStereoRig& rig, mrpt::obs::CObservationStereoImages& obs) {
  encodePanorama(rig.camera, obs.leftCamera);
  encodePanorama(rig.camera, obs.rightCamera);
  obs.cameraPose =
      mrpt::poses::CPose3DQuat(mrpt::poses::CPose3D(0, 0, rig.upperCenter().z, 0, 0, 0));
  obs.rightCameraPose =
      mrpt::poses::CPose3DQuat(mrpt::poses::CPose3D(0, 0, -rig.baseline, 0, 0, 0));
}

std::optional<OmniStereoRig> decodeRig(const mrpt::obs::CObservationStereoImages& obs) {
  const auto upper = decodePanorama(obs.leftCamera);
  if (!upper || !decodePanorama(obs.rightCamera)) return std::nullopt;
  OmniStereoRig rig;
  rig.camera = *upper;
  rig.baseline = -obs.rightCameraPose.z();
  rig.height = obs.cameraPose.z() - rig.baseline;
  if (!(rig.baseline > 0)) return std::nullopt;
  return rig;
}

std::string rigJson(const OmniStereoRig& rig, const std::string& label) {
  std::ostringstream o;
  o.precision(10);
  o << "{\n"
    << "  \"sensor_label\": \"" << label << "\",\n"
    << "  \"model\": \"cylindrical_panorama\",\n"
    << "  \"width\": " << rig.camera.width << ",\n"
    << "  \"height\": " << rig.camera.height << ",\n"
    << "  \"vertical_fov_deg\": " << rig.camera.vfovDeg << ",\n"
    << "  \"focal_rows\": " << rig.camera.focal() << ",\n"
    << "  \"cy\": " << rig.camera.cy() << ",\n"
    << "  \"baseline_m\": " << rig.baseline << ",\n"
    << "  \"lower_camera_height_m\": " << rig.height << ",\n"
    << "  \"upper_camera_height_m\": " << rig.height + rig.baseline << ",\n"
    << "  \"left_image\": \"upper camera\",\n"
    << "  \"right_image\": \"lower camera\",\n"
    << "  \"azimuth_of_column\": \"pi - 2*pi*u/width (u = 0 backward, width/2 forward)\",\n"
    << "  \"row_of_point\": \"cy - focal_rows * z / rho\",\n"
    << "  \"disparity\": \"v_upper - v_lower = focal_rows * baseline_m / rho\"\n"
    << "}\n";
  return o.str();
}

}  // namespace strata
