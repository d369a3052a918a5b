// The azimuth of a cloud's point, atan2(y, x) in single precision, computed without libm's call:
// every return of a rotating scan needs one (millions per recording), and glibc's atan2f was the
// largest single cost of the conversion.
#pragma once

#include <cmath>

namespace strata::rosmsg {

/// atan2(y, x) in (-pi, pi], rounded to float; within 3e-7 rad of the exact value (the test
/// checks it against std::atan2 in double), as close as std::atan2 on floats is (one ulp of pi,
/// 2.4e-7). Signs of zero as std::atan2: atan2(-0, -1) = -pi; atan2(0, 0) = 0.
/// The arctangent on [0, 1] is the polynomial of Abramowitz & Stegun 4.4.49 (error 2e-8),
/// evaluated in double; the octant follows from the signs and the larger of |x| and |y|.
inline float azimuthOf(float y, float x) {
  constexpr double kPi = 3.14159265358979323846;
  const double ax = std::fabs(static_cast<double>(x)), ay = std::fabs(static_cast<double>(y));
  const double hi = ax > ay ? ax : ay, lo = ax > ay ? ay : ax;
  const double t = hi > 0 ? lo / hi : 0.0;
  // Estrin's scheme: pairs of terms side by side, so that the chain of dependent operations is
  // half as long as Horner's (the loop over a cloud's points waited on it).
  const double s = t * t, s2 = s * s, s4 = s2 * s2;
  const double p01 = -0.3333314528 + 0.1999355085 * s, p23 = -0.1420889944 + 0.1065626393 * s;
  const double p45 = -0.0752896400 + 0.0429096138 * s, p67 = -0.0161657367 + 0.0028662257 * s;
  const double p = (p01 + p23 * s2) + (p45 + p67 * s2) * s4;
  double a = t + t * s * p;
  if (ay > ax) a = 0.5 * kPi - a;
  if (std::signbit(x)) a = kPi - a;
  return static_cast<float>(std::signbit(y) ? -a : a);
}

}  // namespace strata::rosmsg
