/// @file frame_conversion.h
/// Units and axis conventions of scan files, and the exact change of frame from 3DTK's
/// (slam6D's) left-handed, y-up frame to MRPT's right-handed, z-up frame.
///
/// 3DTK axes: x to the right, y up, z forward (left-handed). MRPT axes: x forward, y to the
/// left, z up (right-handed). With s = metres per file unit (0.01 for 3DTK's centimetres),
///
///     p_mrpt = s C p_3dtk,   C = [[0, 0, 1], [-1, 0, 0], [0, 1, 0]],   det C = -1,
///
/// i.e. x = s z3, y = -s x3, z = s y3. A 3DTK pose maps scan points to the world,
/// p3w = R3 p3 + t3, with R3 = Rx(rx) Ry(ry) Rz(rz) built from the `.pose` Euler angles
/// (degrees in the file) as in 3DTK's EulerToMatrix4. Then
///
///     p_w = (C R3 C^T) p + s C t3,
///
/// so the MRPT pose has rotation R = C R3 C^T (a proper rotation: det C appears twice) and
/// translation s C t3. Because C is improper, conjugating a rotation by C reverses its sense:
/// C Rx(a) C^T = Ry(a), C Ry(b) C^T = Rz(-b), C Rz(c) C^T = Rx(-c) (MRPT axes), hence
/// R = Ry(rx) Rz(-ry) Rx(-rz): for small angles yaw = -ry, pitch = rx, roll = -rz. A positive
/// 3DTK ry turns the forward axis towards the right (clockwise seen from above), which is a
/// negative MRPT yaw.
#pragma once

#include <mrpt/math/CMatrixFixed.h>
#include <mrpt/math/TPoint3D.h>
#include <mrpt/poses/CPose3D.h>

#include <array>
#include <optional>
#include <string>

namespace strata::scan_import {

/// Length unit of the numbers in a file.
enum class LengthUnit { Metre, Centimetre, Millimetre };
double metresPer(LengthUnit u);
const char* unitName(LengthUnit u);  ///< "m", "cm", "mm"

/// Axis convention of the coordinates in a file.
enum class Axes {
  Mrpt,     ///< right-handed, x forward, y left, z up (MRPT, ROS REP-103 body frames)
  Tdtk,     ///< left-handed, x right, y up, z forward (3DTK / slam6D, uos files)
  Optical,  ///< right-handed, x right, y down, z forward (camera optical frames, RGB-D PCDs)
};
const char* axesName(Axes a);  ///< "mrpt", "3dtk", "optical"

/// A point of a file, in file units and axes, converted to MRPT axes in metres.
mrpt::math::TPoint3D toMrpt(Axes axes, double x, double y, double z, double metresPerUnit);

/// The matrix C of the notes above: p_mrpt = C p_3dtk (before scaling).
mrpt::math::CMatrixDouble33 tdtkToMrptAxes();

/// 3DTK's rotation matrix from its Euler angles in radians: R3 = Rx(rx) Ry(ry) Rz(rz), in 3DTK
/// axes (the row-major form of the column-major matrix EulerToMatrix4 writes).
mrpt::math::CMatrixDouble33 tdtkRotation(double rx, double ry, double rz);

/// The scan -> world pose of a 3DTK `.pose` file (position in file units, angles in degrees),
/// in MRPT axes and metres.
mrpt::poses::CPose3D poseFromTdtk(const std::array<double, 3>& position,
                                  const std::array<double, 3>& anglesDeg, double metresPerUnit);

/// The scan -> world pose of a 3DTK 4x4 matrix as written in `.frames` files (16 numbers,
/// column-major as OpenGL, translation in file units). The rotation part must be orthonormal
/// to 1e-3; returns nullopt otherwise.
std::optional<mrpt::poses::CPose3D> poseFromTdtkMatrix(const std::array<double, 16>& m,
                                                       double metresPerUnit);

}  // namespace strata::scan_import
