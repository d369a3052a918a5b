#include "frame_conversion.h"

#include <Eigen/Dense>

#include <cmath>

namespace strata::scan_import {

double metresPer(LengthUnit u) {
  switch (u) {
    case LengthUnit::Metre:
      return 1.0;
    case LengthUnit::Centimetre:
      return 0.01;
    case LengthUnit::Millimetre:
      return 0.001;
  }
  return 1.0;
}

const char* unitName(LengthUnit u) {
  switch (u) {
    case LengthUnit::Metre:
      return "m";
    case LengthUnit::Centimetre:
      return "cm";
    case LengthUnit::Millimetre:
      return "mm";
  }
  return "m";
}

const char* axesName(Axes a) {
  switch (a) {
    case Axes::Mrpt:
      return "mrpt";
    case Axes::Tdtk:
      return "3dtk";
    case Axes::Optical:
      return "optical";
  }
  return "mrpt";
}

mrpt::math::TPoint3D toMrpt(Axes axes, double x, double y, double z, double s) {
  switch (axes) {
    case Axes::Mrpt:
      return {s * x, s * y, s * z};
    case Axes::Tdtk:
      return {s * z, -s * x, s * y};
    case Axes::Optical:
      return {s * z, -s * x, -s * y};
  }
  return {s * x, s * y, s * z};
}

mrpt::math::CMatrixDouble33 tdtkToMrptAxes() {
  mrpt::math::CMatrixDouble33 c;
  c.setZero();
  c(0, 2) = 1;
  c(1, 0) = -1;
  c(2, 1) = 1;
  return c;
}

mrpt::math::CMatrixDouble33 tdtkRotation(double rx, double ry, double rz) {
  const double sx = std::sin(rx), cx = std::cos(rx);
  const double sy = std::sin(ry), cy = std::cos(ry);
  const double sz = std::sin(rz), cz = std::cos(rz);
  mrpt::math::CMatrixDouble33 r;
  r(0, 0) = cy * cz;
  r(0, 1) = -cy * sz;
  r(0, 2) = sy;
  r(1, 0) = sx * sy * cz + cx * sz;
  r(1, 1) = -sx * sy * sz + cx * cz;
  r(1, 2) = -sx * cy;
  r(2, 0) = -cx * sy * cz + sx * sz;
  r(2, 1) = cx * sy * sz + sx * cz;
  r(2, 2) = cx * cy;
  return r;
}

namespace {
mrpt::poses::CPose3D fromTdtk(const mrpt::math::CMatrixDouble33& r3, const double t3[3], double s) {
  const auto c = tdtkToMrptAxes();
  const mrpt::math::CMatrixDouble33 r(
      (c.asEigen() * r3.asEigen() * c.asEigen().transpose()).eval());
  mrpt::math::CVectorFixedDouble<3> t;
  for (int i = 0; i < 3; ++i) t[i] = s * (c(i, 0) * t3[0] + c(i, 1) * t3[1] + c(i, 2) * t3[2]);
  return mrpt::poses::CPose3D(r, t);
}
}  // namespace

mrpt::poses::CPose3D poseFromTdtk(const std::array<double, 3>& position,
                                  const std::array<double, 3>& anglesDeg, double s) {
  const double k = M_PI / 180.0;
  const auto r3 = tdtkRotation(anglesDeg[0] * k, anglesDeg[1] * k, anglesDeg[2] * k);
  return fromTdtk(r3, position.data(), s);
}

std::optional<mrpt::poses::CPose3D> poseFromTdtkMatrix(const std::array<double, 16>& m, double s) {
  mrpt::math::CMatrixDouble33 r3;
  for (int row = 0; row < 3; ++row)
    for (int col = 0; col < 3; ++col) r3(row, col) = m[col * 4 + row];  // column-major
  const Eigen::Matrix3d rtr = r3.asEigen().transpose() * r3.asEigen();
  for (int row = 0; row < 3; ++row)
    for (int col = 0; col < 3; ++col)
      if (std::abs(rtr(row, col) - (row == col ? 1.0 : 0.0)) > 1e-3) return std::nullopt;
  if (r3.asEigen().determinant() < 0) return std::nullopt;
  const double t3[3] = {m[12], m[13], m[14]};
  return fromTdtk(r3, t3, s);
}

}  // namespace strata::scan_import
