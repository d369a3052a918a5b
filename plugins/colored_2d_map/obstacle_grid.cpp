#include "obstacle_grid.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace strata::colored_2d_map {

namespace {

struct Segment {
  Point from, to;
  bool hit = false;  ///< `to` is an obstacle point (its cell is not swept)
  bool sweep = true;
};

// The sweep segment of one ray in the map frame, and whether it ends at an obstacle point.
Segment raySegment(const NodeScans& n, const ObstacleRay& r, const GridParams& p) {
  Segment s;
  s.from = toMap(n.pose, n.obstacleOrigin);
  const double reach = r.hit() ? std::min<double>(r.range, p.maxRange) : p.maxRange;
  s.hit = r.hit() && r.range <= p.maxRange;
  s.sweep = r.hit() || p.sweepWithoutHit;
  const Point local(n.obstacleOrigin.x + reach * std::cos(r.angle),
                    n.obstacleOrigin.y + reach * std::sin(r.angle));
  s.to = toMap(n.pose, local);
  return s;
}

Point hitPoint(const NodeScans& n, const ObstacleRay& r) {
  return toMap(n.pose, Point(n.obstacleOrigin.x + r.range * std::cos(r.angle),
                             n.obstacleOrigin.y + r.range * std::sin(r.angle)));
}

}  // namespace

std::string GridParams::check() const {
  std::ostringstream why;
  if (!(resolution > 0) || !std::isfinite(resolution)) why << "the resolution must be > 0; ";
  if (!(maxRange >= 0) || !std::isfinite(maxRange)) why << "the maximum range must be >= 0; ";
  if (minHits < 1) why << "an obstacle needs at least one hit; ";
  if (minPasses < 1) why << "a drivable cell needs at least one ray pass; ";
  if (!(margin >= 0) || !std::isfinite(margin)) why << "the margin must be >= 0; ";
  if (!(maxCells >= 1)) why << "max cells must be >= 1; ";
  std::string s = why.str();
  if (s.size() >= 2) s.resize(s.size() - 2);
  return s;
}

void ObstacleGrid::cellOf(double x, double y, int& cx, int& cy) const {
  cx = static_cast<int>(std::floor(x / resolution)) - i0;
  cy = static_cast<int>(std::floor(y / resolution)) - j0;
}

void Box::add(double x, double y) {
  if (empty) {
    xMin = xMax = x;
    yMin = yMax = y;
    empty = false;
    return;
  }
  xMin = std::min(xMin, x);
  xMax = std::max(xMax, x);
  yMin = std::min(yMin, y);
  yMax = std::max(yMax, y);
}

void Box::add(const Box& b) {
  if (b.empty) return;
  add(b.xMin, b.yMin);
  add(b.xMax, b.yMax);
}

Box nodeReach(const NodeScans& n, const GridParams& p) {
  Box b;
  if (!n.hasPose) return b;
  const Point o = toMap(n.pose, n.obstacleOrigin);
  b.add(o.x, o.y);
  for (const auto& r : n.obstacleRays) {
    if (r.hit()) {
      const Point h = hitPoint(n, r);
      b.add(h.x, h.y);
    }
    const Segment s = raySegment(n, r, p);
    if (s.sweep) b.add(s.to.x, s.to.y);
  }
  // The node itself (a node without an obstacle scan still stands on the grid).
  b.add(n.pose.x, n.pose.y);
  return b;
}

namespace {
void cellRange(const Box& box, const GridParams& p, int& i0, int& j0, int& w, int& h) {
  i0 = static_cast<int>(std::floor((box.xMin - p.margin) / p.resolution));
  j0 = static_cast<int>(std::floor((box.yMin - p.margin) / p.resolution));
  const int i1 = static_cast<int>(std::floor((box.xMax + p.margin) / p.resolution)) + 1;
  const int j1 = static_cast<int>(std::floor((box.yMax + p.margin) / p.resolution)) + 1;
  w = i1 - i0;
  h = j1 - j0;
}
}  // namespace

double cellsFor(const Box& box, const GridParams& p) {
  if (box.empty) return 1;
  // In doubles first: a pose far off must not overflow the integer cell indices.
  const double w = std::floor((box.xMax + p.margin) / p.resolution) -
                   std::floor((box.xMin - p.margin) / p.resolution) + 1;
  const double h = std::floor((box.yMax + p.margin) / p.resolution) -
                   std::floor((box.yMin - p.margin) / p.resolution) + 1;
  return w * h;
}

ObstacleGrid buildObstacleGrid(const ColoredMap& map, const GridParams& p) {
  const std::string why = p.check();
  if (!why.empty()) throw std::invalid_argument("obstacle grid: " + why);
  Box box;
  for (const auto& n : map.nodes()) box.add(nodeReach(n, p));

  ObstacleGrid g;
  g.resolution = p.resolution;
  if (box.empty) {
    g.width = g.height = 1;
  } else {
    const double cells = cellsFor(box, p);
    const double side = std::max(box.xMax - box.xMin, box.yMax - box.yMin) / p.resolution;
    const auto maxCells = static_cast<double>(p.maxCells);
    if (cells > maxCells || !(side < 1e9)) {  // (a side must also fit the int cell indices)
      std::ostringstream msg;
      msg << "the obstacle grid over x " << box.xMin << " .. " << box.xMax << " m, y " << box.yMin
          << " .. " << box.yMax << " m would need " << cells << " cells, more than " << maxCells
          << ": is a pose far off?";
      throw std::length_error(msg.str());
    }
    cellRange(box, p, g.i0, g.j0, g.width, g.height);
  }
  const std::size_t n = static_cast<std::size_t>(g.width) * static_cast<std::size_t>(g.height);
  g.hits.assign(n, 0);
  g.passes.assign(n, 0);

  for (const auto& node : map.nodes()) {
    if (!node.hasPose) continue;
    for (const auto& r : node.obstacleRays) {
      if (r.hit()) {
        const Point h = hitPoint(node, r);
        int cx, cy;
        g.cellOf(h.x, h.y, cx, cy);
        if (g.inside(cx, cy)) ++g.hits[g.index(cx, cy)];
        ++g.hitPoints;
      }
      const Segment s = raySegment(node, r, p);
      if (!s.sweep) continue;
      ++g.sweptRays;
      const double u0 = s.from.x / p.resolution - g.i0, v0 = s.from.y / p.resolution - g.j0;
      const double u1 = s.to.x / p.resolution - g.i0, v1 = s.to.y / p.resolution - g.j0;
      const int ex = static_cast<int>(std::floor(u1)), ey = static_cast<int>(std::floor(v1));
      traverseCells(u0, v0, u1, v1, [&](int cx, int cy) {
        if (s.hit && cx == ex && cy == ey) return false;  // the obstacle point's own cell
        if (g.inside(cx, cy)) ++g.passes[g.index(cx, cy)];
        return true;
      });
    }
  }

  g.classes.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const CellClass c = g.hits[i] >= static_cast<std::uint32_t>(p.minHits) ? CellClass::Obstacle
                        : g.passes[i] >= static_cast<std::uint32_t>(p.minPasses)
                            ? CellClass::Drivable
                            : CellClass::Unknown;
    g.classes[i] = c;
    g.obstacleCells += c == CellClass::Obstacle;
    g.drivableCells += c == CellClass::Drivable;
    g.unknownCells += c == CellClass::Unknown;
  }
  return g;
}

std::shared_ptr<mrpt::maps::COccupancyGridMap2D> toOccupancyGrid(const ObstacleGrid& g) {
  auto map = std::make_shared<mrpt::maps::COccupancyGridMap2D>();
  // MRPT rounds the limits to whole cells of the resolution; ours already are.
  map->setSize(static_cast<float>(g.xMin()), static_cast<float>(g.xMax()),
               static_cast<float>(g.yMin()), static_cast<float>(g.yMax()),
               static_cast<float>(g.resolution), 0.5f);
  if (static_cast<int>(map->getSizeX()) != g.width || static_cast<int>(map->getSizeY()) != g.height)
    throw std::logic_error("MRPT resized the obstacle grid: " + std::to_string(map->getSizeX()) +
                           " x " + std::to_string(map->getSizeY()) + " cells instead of " +
                           std::to_string(g.width) + " x " + std::to_string(g.height));
  // MRPT cells hold p(free).
  for (int cy = 0; cy < g.height; ++cy)
    for (int cx = 0; cx < g.width; ++cx) {
      const CellClass c = g.at(cx, cy);
      map->setCell(cx, cy,
                   c == CellClass::Obstacle ? 0.0f : (c == CellClass::Drivable ? 1.0f : 0.5f));
    }
  return map;
}

}  // namespace strata::colored_2d_map
