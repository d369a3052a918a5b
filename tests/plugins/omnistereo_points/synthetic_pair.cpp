#include "synthetic_pair.h"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <random>

namespace synth {

namespace {

std::uint64_t mix(std::uint64_t x) {
  x ^= x >> 33;
  x *= 0xff51afd7ed558ccdULL;
  x ^= x >> 33;
  x *= 0xc4ceb9fe1a85ec53ULL;
  x ^= x >> 33;
  return x;
}

/// Value noise on a lattice of `cell` metres, bilinear, in [0, 1].
double valueNoise(double s, double z, double cell, std::uint64_t seed) {
  const double fs = s / cell, fz = z / cell;
  const double is = std::floor(fs), iz = std::floor(fz);
  const double ts = fs - is, tz = fz - iz;
  auto at = [&](double a, double b) {
    const auto h =
        mix(seed ^ mix(static_cast<std::uint64_t>(static_cast<std::int64_t>(a)) * 0x9E37ULL +
                       static_cast<std::uint64_t>(static_cast<std::int64_t>(b))));
    return static_cast<double>(h >> 11) / static_cast<double>(1ULL << 53);
  };
  const double a = at(is, iz) * (1 - ts) + at(is + 1, iz) * ts;
  const double b = at(is, iz + 1) * (1 - ts) + at(is + 1, iz + 1) * ts;
  return a * (1 - tz) + b * tz;
}

double texture(double s, double z, std::uint64_t seed) {
  return 0.6 * valueNoise(s, z, 0.06, seed) + 0.4 * valueNoise(s, z, 0.025, seed + 7);
}

cv::Mat render(const PairConfig& c, double centreZ, std::uint64_t texSeed, std::uint64_t noiseSeed,
               std::vector<float>* range, std::vector<float>* disparity) {
  const strata::CylindricalPanorama& cam = c.rig.camera;
  const int W = cam.width, H = cam.height;
  cv::Mat img(H, W, CV_8U);
  std::mt19937_64 rng(noiseSeed);
  std::normal_distribution<double> noise(0.0, c.noiseSigma);
  if (range) range->assign(static_cast<std::size_t>(W) * H, 0.f);
  if (disparity) disparity->assign(static_cast<std::size_t>(W) * H, 0.f);
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      const double az = cam.azimuth(u), R = c.radius(az);
      const double t = (cam.cy() - v) / cam.focal();
      // The pixel's footprint on the wall, averaged over 4 x 4 samples (no aliasing).
      double g = 128;
      if (c.textured) {
        double sum = 0;
        for (int a = 0; a < 4; ++a)
          for (int b = 0; b < 4; ++b) {
            const double sa = cam.azimuth(u + (a - 1.5) / 4.0);
            const double sr = c.radius(sa);
            const double sz = centreZ + sr * (cam.cy() - (v + (b - 1.5) / 4.0)) / cam.focal();
            sum += texture(sr * sa, sz, texSeed);
          }
        g = 30 + 190 * sum / 16.0;
      }
      if (c.noiseSigma > 0) g += noise(rng);
      img.at<std::uint8_t>(v, u) = cv::saturate_cast<std::uint8_t>(g);
      const std::size_t i = static_cast<std::size_t>(v) * W + u;
      if (range) (*range)[i] = static_cast<float>(R * std::sqrt(1 + t * t));
      if (disparity) (*disparity)[i] = static_cast<float>(c.rig.disparity(R));
    }
  return img;
}

}  // namespace

Pair makePair(const PairConfig& c) {
  Pair p;
  p.rig = c.rig;
  p.upper =
      render(c, c.rig.upperCenter().z, c.seed, c.seed * 3 + 1, &p.trueRange, &p.trueDisparity);
  p.lower = render(c, c.rig.lowerCenter().z, c.uncorrelated ? c.seed + 1000 : c.seed,
                   c.seed * 3 + 2, nullptr, nullptr);
  return p;
}

mrpt::obs::CObservationStereoImages::Ptr toObservation(const Pair& p, bool colour,
                                                       double timestamp) {
  auto obs = mrpt::obs::CObservationStereoImages::Create();
  obs->sensorLabel = "OMNISTEREO";
  obs->timestamp = mrpt::Clock::fromDouble(timestamp);
  for (int k = 0; k < 2; ++k) {
    const cv::Mat& g = k == 0 ? p.upper : p.lower;
    mrpt::img::CImage& img = k == 0 ? obs->imageLeft : obs->imageRight;
    if (colour) {
      cv::Mat bgr;
      cv::cvtColor(g, bgr, cv::COLOR_GRAY2BGR);
      img = mrpt::img::CImage(bgr, mrpt::img::DEEP_COPY);
    } else {
      img = mrpt::img::CImage(g, mrpt::img::DEEP_COPY);
    }
  }
  obs->hasImageRight = true;
  strata::encodeRig(p.rig, *obs);
  return obs;
}

}  // namespace synth
