#include "initial_segments.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace strata::layered_contours {

namespace {

double wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }

struct Path {
  std::vector<Pose2> poses;
  std::vector<double> s;  ///< arc length at each pose

  explicit Path(const std::vector<Pose2>& t) {
    for (const auto& p : t) {
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.yaw))
        throw std::invalid_argument("a trajectory pose is not finite");
      const double d = poses.empty() ? 0.0 : std::hypot(p.x - poses.back().x, p.y - poses.back().y);
      if (!poses.empty() && d < 1e-9) {
        poses.back().yaw = p.yaw;  // turning in place: keep the latest heading
        continue;
      }
      poses.push_back(p);
      s.push_back(s.empty() ? 0.0 : s.back() + d);
    }
  }
  double length() const { return s.empty() ? 0.0 : s.back(); }
  Pose2 at(double arc) const {
    if (poses.size() == 1 || arc <= 0) return poses.front();
    if (arc >= s.back()) return poses.back();
    std::size_t i = 1;
    while (s[i] < arc) ++i;
    const double t = (arc - s[i - 1]) / (s[i] - s[i - 1]);
    const Pose2& a = poses[i - 1];
    const Pose2& b = poses[i];
    return Pose2{a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), a.yaw + t * wrap(b.yaw - a.yaw)};
  }
};

double dist(const Point2& a, const Point2& b) { return std::hypot(a.x - b.x, a.y - b.y); }

}  // namespace

bool lateralBoundary(const cv::Mat& free, const Raster& r, const Pose2& pose, int side,
                     double range, Point2& hit) {
  const double a = pose.yaw + side * M_PI / 2;
  const double dx = std::cos(a), dy = std::sin(a);
  const double step = r.cell / 4;
  // Cells before the ray first enters the free space (the robot's own footprint may be
  // unobserved) are skipped; the boundary is the first non-free cell after that.
  bool entered = false;
  for (double t = 0; t <= range; t += step) {
    const int ix = r.col(pose.x + t * dx), iy = r.row(pose.y + t * dy);
    if (!r.inside(ix, iy)) return false;  // the map ends: no boundary observed
    const bool isFree = free.at<unsigned char>(iy, ix) != 0;
    if (isFree) {
      entered = true;
    } else if (entered) {
      hit = Point2{r.cx(ix), r.cy(iy)};
      return true;
    }
  }
  return false;
}

std::array<Chain, 2> detectInitialSegments(const cv::Mat& free, const Raster& raster,
                                           const std::vector<Pose2>& trajectory,
                                           const InitialOptions& o) {
  if (!(o.interval > 0) || !(o.segmentLength > 0) || !(o.searchRange > 0) || !(o.step > 0))
    throw std::invalid_argument("interval, segment length, search range and step must be > 0");
  std::array<Chain, 2> chains;
  chains[0].side = +1;
  chains[1].side = -1;
  if (trajectory.empty()) return chains;
  const Path path(trajectory);

  // 1) Start point selection at the initial robot position.
  for (auto& c : chains) {
    Point2 p;
    if (lateralBoundary(free, raster, path.at(0), c.side, o.searchRange, p)) c.points.push_back(p);
  }

  // 2) Extend each chain along the boundary between arc lengths a and b: a new control point
  // as soon as the boundary point is segmentLength away from the chain's last one.
  auto search = [&](double a, double b, bool last) {
    for (auto& c : chains) {
      Point2 latest;
      bool pending = false;
      for (double s = a; s <= b + 1e-9; s += o.step) {
        Point2 p;
        if (!lateralBoundary(free, raster, path.at(s), c.side, o.searchRange, p)) continue;
        if (c.points.empty() || dist(p, c.points.back()) >= o.segmentLength) {
          c.points.push_back(p);
          pending = false;
        } else {
          latest = p;
          pending = true;
        }
      }
      // The run's end: close the chain at its last boundary point when it is far enough.
      if (last && pending && dist(latest, c.points.back()) >= o.segmentLength / 2)
        c.points.push_back(latest);
    }
  };
  const double length = path.length();
  // Position n is reached at n * interval; then the stretch from n - 2 to n - 1 is searched.
  int n = 2;
  for (; n * o.interval <= length + 1e-9; ++n)
    search((n - 2) * o.interval, (n - 1) * o.interval, false);
  if (o.searchTail) search((n - 2) * o.interval + (n > 2 ? o.step : 0.0), length, true);
  return chains;
}

std::vector<std::vector<cv::Point>> splitAtFreeSpaceGaps(const std::vector<cv::Point>& chain,
                                                         const cv::Mat& freeDistance,
                                                         double maxFreeFraction,
                                                         double clearancePx) {
  std::vector<std::vector<cv::Point>> out;
  std::vector<cv::Point> piece;
  auto flush = [&] {
    if (piece.size() >= 2) out.push_back(piece);
    piece.clear();
  };
  auto deepFree = [&](double x, double y) {
    const int c = static_cast<int>(std::lround(x)), r = static_cast<int>(std::lround(y));
    if (r < 0 || c < 0 || r >= freeDistance.rows || c >= freeDistance.cols) return false;
    return freeDistance.at<float>(r, c) > clearancePx;
  };
  for (std::size_t i = 0; i < chain.size(); ++i) {
    if (i > 0 && maxFreeFraction < 1) {
      const cv::Point a = chain[i - 1], b = chain[i];
      const int n = std::max(1, static_cast<int>(std::ceil(std::hypot(b.x - a.x, b.y - a.y))));
      int deep = 0;
      for (int k = 0; k <= n; ++k) {
        const double t = static_cast<double>(k) / n;
        deep += deepFree(a.x + t * (b.x - a.x), a.y + t * (b.y - a.y));
      }
      if (deep > maxFreeFraction * (n + 1)) flush();
    }
    piece.push_back(chain[i]);
  }
  flush();
  return out;
}

}  // namespace strata::layered_contours
