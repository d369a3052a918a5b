#include "correlative_matcher.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <stdexcept>

namespace strata::network_slam {

using mrpt::poses::CPose2D;

namespace {

/// A float grid of nx * ny cells; cell (i, j) covers [ox + i res, ox + (i + 1) res) in x.
struct Grid {
  int nx = 0, ny = 0;
  std::vector<float> v;
  float at(int i, int j) const {
    return (i < 0 || j < 0 || i >= nx || j >= ny)
               ? 0.0f
               : v[static_cast<std::size_t>(j) * static_cast<std::size_t>(nx) +
                   static_cast<std::size_t>(i)];
  }
};

/// out[i] = max(in[i - D + 1 .. i]) for i in [0, n + D - 1), with in = 0 outside [0, n): the
/// window doubled each pass (log2 D passes).
void windowMax(const std::vector<float>& in, int D, std::vector<float>& out,
               std::vector<float>& tmp) {
  const std::size_t m = in.size() + static_cast<std::size_t>(D) - 1;
  out.assign(m, 0.0f);
  std::copy(in.begin(), in.end(), out.begin());
  std::size_t w = 1;
  const auto d = static_cast<std::size_t>(D);
  while (2 * w <= d) {
    tmp = out;
    for (std::size_t i = w; i < m; ++i) out[i] = std::max(tmp[i], tmp[i - w]);
    w *= 2;
  }
  if (w < d) {
    tmp = out;
    for (std::size_t i = d - w; i < m; ++i) out[i] = std::max(tmp[i], tmp[i - (d - w)]);
  }
}

/// Likelihood field of nx * ny cells of `res` m from (x0, y0): max over the samples of
/// exp(-d² / 2σ²) (Olson 2009, Sec. III: the rasterised cost of a point falling near a reference
/// surface), stamped with a kernel of 3σ.
Grid likelihoodField(const std::vector<Eigen::Vector2d>& reference, double x0, double y0, int nx,
                     int ny, double res, double sigma) {
  Grid field;
  field.nx = nx;
  field.ny = ny;
  field.v.assign(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny), 0.0f);
  const int kr = static_cast<int>(std::ceil(3.0 * sigma / res));
  std::vector<float> stamp;
  for (int dj = -kr; dj <= kr; ++dj)
    for (int di = -kr; di <= kr; ++di) {
      const double d2 = res * res * static_cast<double>(di * di + dj * dj);
      stamp.push_back(static_cast<float>(std::exp(-0.5 * d2 / (sigma * sigma))));
    }
  int lastI = INT32_MIN, lastJ = INT32_MIN;
  for (const auto& q : reference) {
    const int ci = static_cast<int>(std::floor((q.x() - x0) / res));
    const int cj = static_cast<int>(std::floor((q.y() - y0) / res));
    if (ci == lastI && cj == lastJ) continue;
    lastI = ci;
    lastJ = cj;
    if (ci < -kr || cj < -kr || ci >= nx + kr || cj >= ny + kr) continue;
    for (int dj = -kr; dj <= kr; ++dj) {
      const int j = cj + dj;
      if (j < 0 || j >= ny) continue;
      float* row = &field.v[static_cast<std::size_t>(j) * static_cast<std::size_t>(nx)];
      const float* srow = &stamp[static_cast<std::size_t>((dj + kr) * (2 * kr + 1))];
      for (int di = -kr; di <= kr; ++di) {
        const int i = ci + di;
        if (i < 0 || i >= nx) continue;
        row[i] = std::max(row[i], srow[di + kr]);
      }
    }
  }
  return field;
}

/// The low-resolution field of blocks of D x D cells: cell j holds the max of fine cells
/// j - (D - 1) .. j in x and y (so that coarse(i + D - 1) bounds fine i .. i + D - 1).
Grid maxPooled(const Grid& field, int D) {
  Grid coarse;
  coarse.nx = field.nx + D - 1;
  coarse.ny = field.ny + D - 1;
  coarse.v.assign(static_cast<std::size_t>(coarse.nx) * static_cast<std::size_t>(coarse.ny), 0.0f);
  std::vector<float> line, pooled, tmp;
  const auto nx = static_cast<std::size_t>(coarse.nx);
  for (int j = 0; j < field.ny; ++j) {
    const auto row = static_cast<std::size_t>(j);
    line.assign(
        field.v.begin() + static_cast<long>(row * static_cast<std::size_t>(field.nx)),
        field.v.begin() + static_cast<long>((row + 1) * static_cast<std::size_t>(field.nx)));
    windowMax(line, D, pooled, tmp);
    std::copy(pooled.begin(), pooled.end(), coarse.v.begin() + static_cast<long>(row * nx));
  }
  line.resize(static_cast<std::size_t>(field.ny));
  for (std::size_t i = 0; i < nx; ++i) {
    for (std::size_t j = 0; j < line.size(); ++j) line[j] = coarse.v[j * nx + i];
    windowMax(line, D, pooled, tmp);
    for (std::size_t j = 0; j < pooled.size(); ++j) coarse.v[j * nx + i] = pooled[j];
  }
  return coarse;
}

struct Block {
  float bound;
  int angle, kx, ky;
};

}  // namespace

CorrelativeMatcher::CorrelativeMatcher(const CorrelativeOptions& o) : options_(o) {
  if (!(o.resolution > 0) || !(o.sigma > 0) || !(o.angleStep > 0))
    throw std::invalid_argument(
        "correlative matcher: the resolution, sigma and angle step must be > 0");
  if (o.searchXY < 0 || o.searchAngle < 0)
    throw std::invalid_argument("correlative matcher: the search window must be >= 0");
  if (o.coarseStep < o.resolution)
    throw std::invalid_argument(
        "correlative matcher: the coarse step must be at least the resolution");
  if (o.searchXY / o.resolution > 4000)
    throw std::invalid_argument(
        "correlative matcher: more than 4000 translation steps per axis (search window / "
        "resolution)");
  if (o.maxBlocks == 0)
    throw std::invalid_argument("correlative matcher: at least one block must be evaluated");
}

void sampleScan(const Scan2D& scan, const CPose2D& pose, double step,
                std::vector<Eigen::Vector2d>& out) {
  const double c = std::cos(pose.phi()), s = std::sin(pose.phi());
  const auto move = [&](const Eigen::Vector2d& p) {
    return Eigen::Vector2d(pose.x() + c * p.x() - s * p.y(), pose.y() + s * p.x() + c * p.y());
  };
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const Eigen::Vector2d a = move(scan.points[i]);
    out.push_back(a);
    if (i + 1 >= scan.size() || !scan.joined[i] || !(step > 0)) continue;
    const Eigen::Vector2d b = move(scan.points[i + 1]);
    const double len = (b - a).norm();
    const int n = static_cast<int>(len / step);
    for (int k = 1; k < n; ++k) out.push_back(a + (b - a) * (static_cast<double>(k) * step / len));
  }
}

namespace {

/// The new scan's points used: near enough, thinned to pointSpacing.
std::vector<Eigen::Vector2d> thinnedPoints(const Scan2D& scan, const CorrelativeOptions& o) {
  std::vector<Eigen::Vector2d> pts;
  for (const auto& p : scan.points) {
    const double r = p.norm();
    if (r > o.maxRange) continue;
    if (!pts.empty() && (p - pts.back()).norm() < o.pointSpacing) continue;
    pts.push_back(p);
  }
  return pts;
}

/// The new points turned by every heading tried (-A..A steps) and moved to the guess, with
/// their extent.
struct TurnedPoints {
  int A = 0;
  std::size_t n = 0;
  std::vector<double> moved;  ///< (x, y) of point i at heading a: [((a + A) * n + i) * 2]
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
};

TurnedPoints turnedPoints(const std::vector<Eigen::Vector2d>& pts, const CPose2D& guess,
                          const CorrelativeOptions& o) {
  TurnedPoints t;
  t.A = static_cast<int>(std::floor(o.searchAngle / o.angleStep + 1e-9));
  t.n = pts.size();
  const int A = t.A;
  const std::size_t n = t.n;
  t.moved.resize(static_cast<std::size_t>(2 * A + 1) * n * 2);
  for (int a = -A; a <= A; ++a) {
    const double th = guess.phi() + a * o.angleStep;
    const double c = std::cos(th), s = std::sin(th);
    double* out = &t.moved[static_cast<std::size_t>(a + A) * n * 2];
    for (std::size_t i = 0; i < n; ++i) {
      out[2 * i] = guess.x() + c * pts[i].x() - s * pts[i].y();
      out[2 * i + 1] = guess.y() + s * pts[i].x() + c * pts[i].y();
      t.x0 = std::min(t.x0, out[2 * i]);
      t.x1 = std::max(t.x1, out[2 * i]);
      t.y0 = std::min(t.y0, out[2 * i + 1]);
      t.y1 = std::max(t.y1, out[2 * i + 1]);
    }
  }
  return t;
}

/// The likelihood field where a moved point can fall (clipped to where it is non-zero), its
/// coarse max-pooled copy, and the moved points' cells: translations -W..W cells, in K x K
/// blocks of D x D.
struct SearchGrid {
  Grid field, coarse;
  double x0 = 0, y0 = 0;
  int W = 0, D = 1, K = 0;
  std::vector<int> cells;  ///< as TurnedPoints::moved, in cells of the field
};

std::optional<SearchGrid> searchGrid(const std::vector<Eigen::Vector2d>& reference,
                                     const TurnedPoints& t, const CorrelativeOptions& o) {
  const double res = o.resolution;
  const double kernel = 3.0 * o.sigma;
  const double reach = o.searchXY + o.coarseStep + res;
  double x0 = t.x0 - reach, x1 = t.x1 + reach;
  double y0 = t.y0 - reach, y1 = t.y1 + reach;
  double rx0 = 1e300, rx1 = -1e300, ry0 = 1e300, ry1 = -1e300;
  for (const auto& q : reference) {
    rx0 = std::min(rx0, q.x());
    rx1 = std::max(rx1, q.x());
    ry0 = std::min(ry0, q.y());
    ry1 = std::max(ry1, q.y());
  }
  x0 = std::max(x0, rx0 - kernel);
  x1 = std::min(x1, rx1 + kernel);
  y0 = std::max(y0, ry0 - kernel);
  y1 = std::min(y1, ry1 + kernel);
  if (!(x1 > x0) || !(y1 > y0)) return std::nullopt;
  SearchGrid g;
  g.x0 = x0;
  g.y0 = y0;
  g.field = likelihoodField(reference, x0, y0, static_cast<int>(std::ceil((x1 - x0) / res)) + 1,
                            static_cast<int>(std::ceil((y1 - y0) / res)) + 1, res, o.sigma);
  g.W = static_cast<int>(std::lround(o.searchXY / res));
  g.D = std::max(1, static_cast<int>(std::lround(o.coarseStep / res)));
  g.K = (2 * g.W + 1 + g.D - 1) / g.D;
  g.coarse = maxPooled(g.field, g.D);
  g.cells.resize(t.moved.size());
  for (std::size_t i = 0; i < t.moved.size(); i += 2) {
    g.cells[i] = static_cast<int>(std::floor((t.moved[i] - x0) / res));
    g.cells[i + 1] = static_cast<int>(std::floor((t.moved[i + 1] - y0) / res));
  }
  return g;
}

/// Upper bounds of every block, highest first (Olson 2009, Sec. IV.A: the low-resolution cost
/// is the max of the high-resolution costs it covers, so its score bounds every pose in the
/// block).
std::vector<Block> blockBounds(const SearchGrid& g, const TurnedPoints& t) {
  const int A = t.A, K = g.K, D = g.D, W = g.W;
  const std::size_t n = t.n;
  const float invN = 1.0f / static_cast<float>(n);
  std::vector<Block> blocks;
  blocks.reserve(static_cast<std::size_t>((2 * A + 1) * K * K));
  std::vector<float> acc(static_cast<std::size_t>(K * K));
  for (int a = -A; a <= A; ++a) {
    std::fill(acc.begin(), acc.end(), 0.0f);
    const int* pc = &g.cells[static_cast<std::size_t>(a + A) * n * 2];
    for (std::size_t i = 0; i < n; ++i)
      for (int ky = 0; ky < K; ++ky) {
        const int cy = pc[2 * i + 1] - W + ky * D + D - 1;
        for (int kx = 0; kx < K; ++kx)
          acc[static_cast<std::size_t>(ky * K + kx)] +=
              g.coarse.at(pc[2 * i] - W + kx * D + D - 1, cy);
      }
    for (int ky = 0; ky < K; ++ky)
      for (int kx = 0; kx < K; ++kx)
        blocks.push_back({acc[static_cast<std::size_t>(ky * K + kx)] * invN, a, kx, ky});
  }
  std::sort(blocks.begin(), blocks.end(),
            [](const Block& l, const Block& r) { return l.bound > r.bound; });
  return blocks;
}

/// The mean field value under the points at heading step a moved by (dx, dy) cells.
float scoreOf(const SearchGrid& g, const TurnedPoints& t, int a, int dx, int dy) {
  const int* pc = &g.cells[static_cast<std::size_t>(a + t.A) * t.n * 2];
  float sum = 0;
  for (std::size_t i = 0; i < t.n; ++i) sum += g.field.at(pc[2 * i] + dx, pc[2 * i + 1] + dy);
  return sum * (1.0f / static_cast<float>(t.n));
}

struct Peak {
  float score;
  int a, dx, dy;
};

/// Best first: evaluate blocks at the fine resolution until none left can reach
/// boundRatio * best (Olson 2009, Sec. IV.B); each evaluated block's best pose.
std::vector<Peak> searchBlocks(const std::vector<Block>& blocks, const SearchGrid& g,
                               const TurnedPoints& t, const CorrelativeOptions& o, bool& complete) {
  const int W = g.W, D = g.D;
  std::vector<Peak> peaks;
  float best = -1.0f;
  complete = true;
  for (const Block& b : blocks) {
    if (best >= 0 && b.bound < static_cast<float>(o.boundRatio) * best) break;
    if (peaks.size() >= o.maxBlocks) {
      complete = false;
      break;
    }
    Peak local{-1.0f, b.angle, 0, 0};
    const int dx0 = -W + b.kx * D, dy0 = -W + b.ky * D;
    for (int dy = dy0; dy < dy0 + D && dy <= W; ++dy)
      for (int dx = dx0; dx < dx0 + D && dx <= W; ++dx) {
        const float sum = scoreOf(g, t, b.angle, dx, dy);
        if (sum > local.score) local = {sum, b.angle, dx, dy};
      }
    peaks.push_back(local);
    best = std::max(best, local.score);
  }
  return peaks;
}

/// The competing peak: the best local maximum (no higher neighbour in x, y or heading) far
/// enough from the best pose, if any. A block's best on the slope of the main
/// peak (along a corridor) has a higher neighbour in the next block and is not a peak.
std::optional<float> competingPeak(std::vector<Peak> peaks, const Peak& best, const SearchGrid& g,
                                   const TurnedPoints& t, const CorrelativeOptions& o) {
  const int A = t.A, W = g.W;
  const auto scoreAt = [&](int a, int dx, int dy) {
    if (a < -A || a > A || dx < -W || dx > W || dy < -W || dy > W) return -1.0f;
    return scoreOf(g, t, a, dx, dy);
  };
  std::sort(peaks.begin(), peaks.end(),
            [](const Peak& l, const Peak& r) { return l.score > r.score; });
  const double res = o.resolution;
  const double sep2 = (o.peakSeparation / res) * (o.peakSeparation / res);
  for (const Peak& p : peaks) {
    const double ddx = p.dx - best.dx, ddy = p.dy - best.dy;
    if (ddx * ddx + ddy * ddy < sep2) continue;
    bool localMax = true;
    for (int da = -1; da <= 1 && localMax; ++da)
      for (int ey = -1; ey <= 1 && localMax; ++ey)
        for (int ex = -1; ex <= 1 && localMax; ++ex)
          if ((da || ey || ex) && scoreAt(p.a + da, p.dx + ex, p.dy + ey) > p.score)
            localMax = false;
    if (localMax) return p.score;
  }
  return std::nullopt;
}

}  // namespace

CorrelativeResult CorrelativeMatcher::match(const std::vector<Eigen::Vector2d>& reference,
                                            const Scan2D& scan, const CPose2D& guess) const {
  const CorrelativeOptions& o = options_;
  CorrelativeResult result;
  const std::vector<Eigen::Vector2d> pts = thinnedPoints(scan, o);
  result.points = pts.size();
  if (pts.size() < 3 || reference.empty()) return result;
  const TurnedPoints turned = turnedPoints(pts, guess, o);
  const std::optional<SearchGrid> grid = searchGrid(reference, turned, o);
  if (!grid) return result;
  const std::vector<Peak> peaks =
      searchBlocks(blockBounds(*grid, turned), *grid, turned, o, result.complete);
  result.blocks = peaks.size();
  // the first of the highest (as the search found them)
  Peak best{-1.0f, 0, 0, 0};
  for (const Peak& p : peaks)
    if (p.score > best.score) best = p;
  if (best.score < 0) return result;
  const double res = o.resolution;
  // The poses the search cannot tell apart from the best (each evaluated block's best).
  for (const Peak& p : peaks)
    if (p.score >= static_cast<float>(o.boundRatio) * best.score)
      result.plausible.emplace_back((p.dx - best.dx) * res, (p.dy - best.dy) * res,
                                    (p.a - best.a) * o.angleStep);
  if (const auto second = competingPeak(peaks, best, *grid, turned, o))
    result.secondScore = *second;
  const int W = grid->W, A = turned.A;
  result.ok = true;
  result.score = best.score;
  result.atWindowEdge = (W > 0 && (std::abs(best.dx) >= W || std::abs(best.dy) >= W)) ||
                        (A > 0 && std::abs(best.a) >= A);
  // The moved points were floored to cells: the pose is the guess moved by whole cells.
  result.pose = CPose2D(guess.x() + best.dx * res, guess.y() + best.dy * res,
                        guess.phi() + best.a * o.angleStep);
  return result;
}

}  // namespace strata::network_slam
