// Tests of the occupancy_grid_2d core (GridBuilder, writers) and its plugin glue, against
// analytically known rooms and scans simulated on known grids.
#include "occupancy_grid_2d/grid_builder.h"
#include "occupancy_grid_2d/plugin.h"

#include <strata/errors.h>
#include <strata/frame.h>
#include <strata/outputs.h>
#include <strata/products.h>
#include <strata/testing.h>

#include <mrpt/img/CImage.h>
#include <mrpt/io/CFileGZInputStream.h>
#include <mrpt/maps/CSimplePointsMap.h>
#include <mrpt/obs/CObservationOdometry.h>
#include <mrpt/serialization/CArchive.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>

using namespace strata::occupancy_grid_2d;
using mrpt::maps::COccupancyGridMap2D;
using mrpt::obs::CObservation2DRangeScan;
using mrpt::poses::CPose3D;

namespace {

// ---- an analytic world: a rectangular room with a square pillar -------------------------

struct Box {
  double x0, y0, x1, y1;
};

struct Room {
  Box walls{-4.93, -3.96, 5.07, 4.04};  // inner faces of the walls (off the cell boundaries)
  Box pillar{0.52, 0.57, 1.48, 1.43};   // a solid obstacle inside

  // Distance along the ray (ox, oy) + t (dx, dy) to the first surface, or +inf.
  double cast(double ox, double oy, double dx, double dy) const {
    double best = std::numeric_limits<double>::infinity();
    auto hitX = [&](double x, double ylo, double yhi) {
      if (std::abs(dx) < 1e-15) return;
      const double t = (x - ox) / dx;
      const double y = oy + t * dy;
      if (t > 1e-9 && y >= ylo && y <= yhi) best = std::min(best, t);
    };
    auto hitY = [&](double y, double xlo, double xhi) {
      if (std::abs(dy) < 1e-15) return;
      const double t = (y - oy) / dy;
      const double x = ox + t * dx;
      if (t > 1e-9 && x >= xlo && x <= xhi) best = std::min(best, t);
    };
    hitX(walls.x0, walls.y0, walls.y1);
    hitX(walls.x1, walls.y0, walls.y1);
    hitY(walls.y0, walls.x0, walls.x1);
    hitY(walls.y1, walls.x0, walls.x1);
    hitX(pillar.x0, pillar.y0, pillar.y1);
    hitX(pillar.x1, pillar.y0, pillar.y1);
    hitY(pillar.y0, pillar.x0, pillar.x1);
    hitY(pillar.y1, pillar.x0, pillar.x1);
    return best;
  }
};

// A scan of the room with rays in the documented geometry (getScanAngle()).
CObservation2DRangeScan roomScan(const Room& room, const CPose3D& robot, const CPose3D& sensor,
                                 std::size_t n, double aperture, bool rightToLeft = true,
                                 float maxRange = 30) {
  CObservation2DRangeScan s;
  s.sensorLabel = "LASER";
  s.aperture = static_cast<float>(aperture);
  s.rightToLeft = rightToLeft;
  s.maxRange = maxRange;
  s.sensorPose = sensor;
  s.resizeScan(n);
  const CPose3D world = robot + sensor;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = world.yaw() + s.getScanAngle(i);
    const double r = room.cast(world.x(), world.y(), std::cos(a), std::sin(a));
    const bool valid = r <= maxRange;
    s.setScanRange(i, valid ? static_cast<float>(r) : 0.0f);
    s.setScanRangeValidity(i, valid);
  }
  return s;
}

// The cells the room's surfaces pass through.
std::set<std::pair<int, int>> surfaceCells(const COccupancyGridMap2D& g, const Room& room) {
  std::set<std::pair<int, int>> cells;
  auto segment = [&](double x0, double y0, double x1, double y1) {
    const int m = static_cast<int>(std::hypot(x1 - x0, y1 - y0) / (g.getResolution() * 0.1)) + 1;
    for (int k = 0; k <= m; ++k) {
      const double u = double(k) / m;
      cells.insert({g.x2idx(x0 + u * (x1 - x0)), g.y2idx(y0 + u * (y1 - y0))});
    }
  };
  for (const Box& b : {room.walls, room.pillar}) {
    segment(b.x0, b.y0, b.x1, b.y0);
    segment(b.x1, b.y0, b.x1, b.y1);
    segment(b.x1, b.y1, b.x0, b.y1);
    segment(b.x0, b.y1, b.x0, b.y0);
  }
  return cells;
}

struct Figures {
  double precision = 0, precisionExact = 0, recall = 0;
  std::size_t occupied = 0, truth = 0;
};

// Occupied (p > 0.65) cells against the true surface cells; "exact" counts only the very cell,
// the others allow one cell of quantisation (Chebyshev distance 1).
Figures compare(const COccupancyGridMap2D& g, const std::set<std::pair<int, int>>& truth) {
  auto near = [&](int x, int y) {
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        if (truth.count({x + dx, y + dy})) return true;
    return false;
  };
  Figures f;
  std::set<std::pair<int, int>> occupied;
  std::size_t good = 0, exact = 0;
  for (unsigned y = 0; y < g.getSizeY(); ++y)
    for (unsigned x = 0; x < g.getSizeX(); ++x)
      if (1.0 - g.getCell(x, y) > 0.65) {
        occupied.insert({int(x), int(y)});
        good += near(x, y);
        exact += truth.count({int(x), int(y)});
      }
  std::size_t found = 0;
  for (const auto& [x, y] : truth) {
    bool hit = false;
    for (int dy = -1; dy <= 1 && !hit; ++dy)
      for (int dx = -1; dx <= 1 && !hit; ++dx) hit = occupied.count({x + dx, y + dy}) > 0;
    found += hit;
  }
  f.occupied = occupied.size();
  f.truth = truth.size();
  f.precision = occupied.empty() ? 0 : double(good) / occupied.size();
  f.precisionExact = occupied.empty() ? 0 : double(exact) / occupied.size();
  f.recall = truth.empty() ? 0 : double(found) / truth.size();
  return f;
}

// Poses inside the room, clear of the pillar.
std::vector<CPose3D> roomPoses() {
  std::vector<CPose3D> p;
  const double xs[] = {-3.5, -1.2, 2.6, 3.9}, ys[] = {-2.7, -0.4, 2.9};
  int k = 0;
  for (double x : xs)
    for (double y : ys) p.emplace_back(x, y, 0, mrpt::DEG2RAD(37.0 * k++), 0, 0);
  return p;
}

const CPose3D kSensor(0.21, -0.07, 0.35, mrpt::DEG2RAD(12.0), 0, 0);

strata::Frame makeFrame(std::size_t index, const CPose3D* pose,
                        std::vector<CObservation2DRangeScan> scans) {
  strata::Frame f;
  f.index = index;
  f.sourceRecord = "room.rawlog#" + std::to_string(index);
  if (pose) f.pose = *pose;
  for (auto& s : scans) f.observations.insert(std::make_shared<CObservation2DRangeScan>(s));
  return f;
}

std::map<std::string, std::string> roomParams() {
  return {{"resolution", "0.05"}, {"x_min", "-6"}, {"x_max", "6"},
          {"y_min", "-5"},        {"y_max", "5"},  {"max_range", "20"}};
}

std::vector<std::string> readLines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

}  // namespace

// ---- geometry of the insertion ------------------------------------------------------------

TEST(GridBuilder, RaysLandWhereTheDocumentedScanGeometryPutsThem) {
  // One valid ray at a time; its occupied cell must hold the point MRPT's own points map (which
  // follows getScanAngle()) computes for it. Includes sweeps in both directions and an
  // upside-down sensor.
  const std::vector<CPose3D> sensors = {CPose3D(), CPose3D(0.3, 0.1, 0.2, 0.7, 0, 0),
                                        CPose3D(0, 0, 0.5, 0.2, 0, M_PI)};
  int checked = 0;
  for (const auto& sensor : sensors)
    for (bool r2l : {true, false})
      for (std::size_t n : {5u, 181u})
        for (std::size_t ray : {std::size_t(0), n / 3, n - 1}) {
          GridOptions o;
          o.xMin = o.yMin = -6;
          o.xMax = o.yMax = 6;
          o.insertion.maxDistanceInsertion = 10;
          GridBuilder b(o);
          CObservation2DRangeScan s;
          s.aperture = static_cast<float>(M_PI * 1.5);
          s.rightToLeft = r2l;
          s.maxRange = 10;
          s.sensorPose = sensor;
          s.resizeScan(n);
          for (std::size_t i = 0; i < n; ++i) {
            s.setScanRange(i, 3.3f);
            s.setScanRangeValidity(i, i == ray);
          }
          const CPose3D robot(0.4, -0.3, 0, 0.3, 0, 0);
          ASSERT_TRUE(b.insert(0, s, robot));
          mrpt::maps::CSimplePointsMap pm;
          pm.insertObservation(s, robot);
          ASSERT_EQ(pm.size(), 1u);
          float px, py;
          pm.getPoint(0, px, py);
          const auto& g = b.grid();
          EXPECT_LT(g.getCell(g.x2idx(px), g.y2idx(py)), 0.3f)
              << "sensor " << sensor << " r2l " << r2l << " n " << n << " ray " << ray;
          ++checked;
        }
  EXPECT_EQ(checked, 36);
}

TEST(GridBuilder, AnalyticRoomPrecisionAndRecall) {
  const Room room;
  GridOptions o;
  o.resolution = 0.05;
  o.xMin = -6;
  o.xMax = 6;
  o.yMin = -5;
  o.yMax = 5;
  o.insertion.maxDistanceInsertion = 20;
  GridBuilder b(o);
  std::size_t frame = 0;
  for (const auto& pose : roomPoses())
    b.insert(frame++, roomScan(room, pose, kSensor, 1440, 2 * M_PI), pose);
  const auto& g = b.grid();
  const auto f = compare(g, surfaceCells(g, room));
  std::printf(
      "analytic room: %zu occupied cells, %zu surface cells, precision %.4f (exact %.4f), "
      "recall %.4f\n",
      f.occupied, f.truth, f.precision, f.precisionExact, f.recall);
  EXPECT_GE(f.precision, 0.99);
  // Exact cells: 1.0 with the documented ray geometry; MRPT 2.5's own grid insertion (rays
  // spread with aperture / N) gives 0.86 here.
  EXPECT_GE(f.precisionExact, 0.97);
  EXPECT_GE(f.recall, 0.97);
  // Inside the room (two cells clear of every surface): free; outside the walls: never free.
  std::size_t inside = 0, insideFree = 0, outside = 0, outsideFree = 0;
  const double m = 2 * o.resolution;
  for (unsigned y = 0; y < g.getSizeY(); ++y)
    for (unsigned x = 0; x < g.getSizeX(); ++x) {
      const double wx = g.idx2x(x), wy = g.idx2y(y);
      const double p = 1.0 - g.getCell(x, y);
      const bool inRoom = wx > room.walls.x0 + m && wx < room.walls.x1 - m &&
                          wy > room.walls.y0 + m && wy < room.walls.y1 - m;
      const bool nearPillar = wx > room.pillar.x0 - m && wx < room.pillar.x1 + m &&
                              wy > room.pillar.y0 - m && wy < room.pillar.y1 + m;
      const bool outRoom = wx < room.walls.x0 - m || wx > room.walls.x1 + m ||
                           wy < room.walls.y0 - m || wy > room.walls.y1 + m;
      if (inRoom && !nearPillar) {
        ++inside;
        insideFree += p < 0.35;
      }
      if (outRoom) {
        ++outside;
        outsideFree += p < 0.45;
      }
    }
  EXPECT_GT(double(insideFree) / inside, 0.99);
  EXPECT_EQ(outsideFree, 0u) << "of " << outside;
}

TEST(GridBuilder, ScansSimulatedOnAKnownGridRebuildItsWalls) {
  // The known world: an L-shaped corridor with a pillar, drawn into a grid; scans simulated on
  // it with MRPT's laserScanSimulator (its geometry: getScanAngle()).
  COccupancyGridMap2D world(-8, 8, -8, 8, 0.05f);
  world.fill(0.0f);  // all occupied ...
  auto freeRect = [&](double x0, double y0, double x1, double y1) {
    for (int y = world.y2idx(y0); y < world.y2idx(y1); ++y)
      for (int x = world.x2idx(x0); x < world.x2idx(x1); ++x) world.setCell(x, y, 1.0f);
  };
  freeRect(-6, -6, 6, -2);  // ... but a horizontal corridor
  freeRect(2, -6, 6, 6);    // and a vertical one
  for (int y = world.y2idx(-4.5); y < world.y2idx(-3.7); ++y)
    for (int x = world.x2idx(-1.0); x < world.x2idx(-0.2); ++x) world.setCell(x, y, 0.0f);

  GridOptions o;
  o.resolution = 0.05;
  o.xMin = o.yMin = -8;
  o.xMax = o.yMax = 8;
  o.insertion.maxDistanceInsertion = 25;
  GridBuilder b(o);
  const std::vector<CPose3D> poses = {
      CPose3D(-5, -4, 0, 0, 0, 0), CPose3D(-2, -3, 0, 0.5, 0, 0), CPose3D(1, -4.5, 0, -1, 0, 0),
      CPose3D(4, -4, 0, 2, 0, 0),  CPose3D(4, -1, 0, 1.6, 0, 0),  CPose3D(3, 2, 0, -1.6, 0, 0),
      CPose3D(5, 4.5, 0, 3, 0, 0), CPose3D(-4, -2.5, 0, -2, 0, 0)};
  std::size_t frame = 0;
  for (const auto& pose : poses)
    for (double turn : {0.0, M_PI}) {
      CObservation2DRangeScan s;
      s.aperture = static_cast<float>(M_PI);
      s.maxRange = 30;
      s.sensorPose = CPose3D(0.1, 0, 0.3, turn, 0, 0);
      world.laserScanSimulator(s, mrpt::poses::CPose2D(pose), 0.5f, 541);
      b.insert(frame++, s, pose);
    }
  // Truth: occupied world cells next to a free one (the surfaces a scanner can see).
  const auto& g = b.grid();
  std::set<std::pair<int, int>> truth;
  for (unsigned y = 1; y + 1 < world.getSizeY(); ++y)
    for (unsigned x = 1; x + 1 < world.getSizeX(); ++x) {
      if (world.getCell(x, y) > 0.5f) continue;
      const bool border = world.getCell(x + 1, y) > 0.5f || world.getCell(x - 1, y) > 0.5f ||
                          world.getCell(x, y + 1) > 0.5f || world.getCell(x, y - 1) > 0.5f;
      if (border) truth.insert({g.x2idx(world.idx2x(x)), g.y2idx(world.idx2y(y))});
    }
  const auto f = compare(g, truth);
  std::printf(
      "simulated corridor: %zu occupied cells, %zu surface cells, precision %.4f "
      "(exact %.4f), recall %.4f\n",
      f.occupied, f.truth, f.precision, f.precisionExact, f.recall);
  EXPECT_GE(f.precision, 0.99);
  EXPECT_GE(f.precisionExact, 0.98);  // 0.993; 0.949 with MRPT 2.5's uncorrected ray angles
  EXPECT_GE(f.recall, 0.97);
}

TEST(GridBuilder, CompactScansQuantiseBelowAMillimetreAndSanitise) {
  CObservation2DRangeScan s;
  s.resizeScan(6);
  const float r[6] = {0.5f, 79.9f, std::nanf(""), -1.0f, 12.345f, 3.0f};
  for (int i = 0; i < 6; ++i) {
    s.setScanRange(i, r[i]);
    s.setScanRangeValidity(i, i != 5);
  }
  std::size_t sanitized = 0;
  const auto c = CompactScan::from(3, s, CPose3D(1, 2, 0, 0.5, 0, 0), sanitized);
  EXPECT_EQ(sanitized, 2u);
  const auto back = c.toObservation();
  ASSERT_EQ(back.getScanSize(), 6u);
  EXPECT_NEAR(back.getScanRange(0), 0.5f, 1e-3);
  EXPECT_NEAR(back.getScanRange(1), 79.9f, 1e-3);
  EXPECT_NEAR(back.getScanRange(4), 12.345f, 1e-3);
  EXPECT_FALSE(back.getScanRangeValidity(2));
  EXPECT_FALSE(back.getScanRangeValidity(3));
  EXPECT_FALSE(back.getScanRangeValidity(5));
  EXPECT_LT(c.bytes(), sizeof(CObservation2DRangeScan));
}

TEST(GridBuilder, CropKeepsCellsAndExtent) {
  GridOptions o;
  o.xMin = o.yMin = -2;
  o.xMax = o.yMax = 2;
  o.autoGrow = false;
  o.insertion.maxDistanceInsertion = 30;
  GridBuilder b(o);
  const Room room;
  b.insert(0, roomScan(room, CPose3D(-1, -1, 0, 0, 0, 0), CPose3D(), 720, 2 * M_PI),
           CPose3D(-1, -1, 0, 0, 0, 0));
  EXPECT_GT(b.grid().getXMax(), 4.0f);  // MRPT grew the live grid to hold the rays
  const auto cropped = b.result();
  EXPECT_NEAR(cropped->getXMin(), -2, 1e-5);
  EXPECT_NEAR(cropped->getXMax(), 2, 1e-5);
  EXPECT_EQ(cropped->getSizeX(), 80u);
  EXPECT_EQ(cropped->getSizeY(), 80u);
  for (unsigned y = 0; y < cropped->getSizeY(); ++y)
    for (unsigned x = 0; x < cropped->getSizeX(); ++x) {
      const auto& g = b.grid();
      ASSERT_EQ(cropped->getCell(x, y),
                g.getCell(g.x2idx(cropped->idx2x(x)), g.y2idx(cropped->idx2y(y))));
    }
}

// ---- plugin glue: outputs ----------------------------------------------------------------

TEST(OccupancyGridPlugin, PublishesAndWritesReadableFiles) {
  const Room room;
  strata::Products products;
  strata::testing::Harness<OccupancyGridMapper> h(roomParams(), &products, "grid");
  ASSERT_EQ(h.plugin().provides().size(), 1u);
  EXPECT_EQ(h.plugin().provides()[0].name, "grid.grid");
  strata::Trajectory traj;
  std::size_t i = 0;
  for (const auto& pose : roomPoses()) {
    auto f = makeFrame(i++, &pose, {roomScan(room, pose, kSensor, 1440, 2 * M_PI)});
    h.plugin().process(f, traj);
  }
  auto noPose = makeFrame(i++, nullptr, {roomScan(room, roomPoses()[0], kSensor, 10, 1.0)});
  h.plugin().process(noPose, traj);
  h.finish();

  const auto grid = products.get<COccupancyGridMap2D>("grid.grid", "test");
  const auto f = compare(*grid, surfaceCells(*grid, room));
  EXPECT_GE(f.precision, 0.99);
  EXPECT_GE(f.recall, 0.97);
  const auto rep = h.plugin().report();
  EXPECT_EQ(rep.numbers.at("frames"), 13);
  EXPECT_EQ(rep.numbers.at("frames_without_pose"), 1);
  EXPECT_EQ(rep.numbers.at("scans_inserted"), 12);
  EXPECT_EQ(rep.numbers.at("rebuilds"), 0);

  const std::string dir = h.outputDir();
  // .gridmap.gz, read back with MRPT.
  {
    mrpt::io::CFileGZInputStream in(strata::joinPath(dir, "map.gridmap.gz"));
    COccupancyGridMap2D back;
    mrpt::serialization::archiveFrom(in) >> back;
    ASSERT_EQ(back.getSizeX(), grid->getSizeX());
    ASSERT_EQ(back.getSizeY(), grid->getSizeY());
    EXPECT_EQ(back.getXMin(), grid->getXMin());
    EXPECT_EQ(back.getResolution(), grid->getResolution());
    EXPECT_TRUE(back.getRawMap() == grid->getRawMap());
    EXPECT_EQ(back.insertionOptions.maxDistanceInsertion, 20.0f);
  }
  // YAML.
  std::map<std::string, std::string> yaml;
  for (const auto& line : readLines(strata::joinPath(dir, "map.yaml"))) {
    const auto colon = line.find(':');
    ASSERT_NE(colon, std::string::npos) << line;
    yaml[line.substr(0, colon)] = line.substr(colon + 2);
  }
  EXPECT_EQ(yaml.at("image"), "map.pgm");
  EXPECT_EQ(yaml.at("negate"), "0");
  EXPECT_EQ(yaml.at("mode"), "trinary");
  EXPECT_NEAR(std::stod(yaml.at("resolution")), 0.05, 1e-7);
  EXPECT_NEAR(std::stod(yaml.at("occupied_thresh")), 0.65, 1e-9);
  EXPECT_NEAR(std::stod(yaml.at("free_thresh")), 0.196, 1e-9);
  double ox, oy, oyaw;
  char c1, c2, c3, c4;
  std::istringstream(yaml.at("origin")) >> c1 >> ox >> c2 >> oy >> c3 >> oyaw >> c4;
  EXPECT_EQ(c1, '[');
  EXPECT_EQ(c4, ']');
  EXPECT_NEAR(ox, grid->getXMin(), 1e-6);
  EXPECT_NEAR(oy, grid->getYMin(), 1e-6);
  EXPECT_EQ(oyaw, 0.0);
  // PGM: P5, first row = top of the map, values of ROS map_saver.
  {
    std::ifstream in(strata::joinPath(dir, "map.pgm"), std::ios::binary);
    std::string magic, comment;
    in >> magic;
    ASSERT_EQ(magic, "P5");
    in >> std::ws;
    if (in.peek() == '#') std::getline(in, comment);
    unsigned w, hgt, maxv;
    in >> w >> hgt >> maxv;
    in.get();
    ASSERT_EQ(w, grid->getSizeX());
    ASSERT_EQ(hgt, grid->getSizeY());
    ASSERT_EQ(maxv, 255u);
    std::vector<unsigned char> px(static_cast<std::size_t>(w) * hgt);
    in.read(reinterpret_cast<char*>(px.data()), px.size());
    ASSERT_EQ(static_cast<std::size_t>(in.gcount()), px.size());
    std::size_t occupied = 0;
    for (unsigned r = 0; r < hgt; ++r)
      for (unsigned x = 0; x < w; ++x) {
        const unsigned char v = px[r * w + x];
        const double p = 1.0 - grid->getCell(x, hgt - 1 - r);
        const unsigned char expect = p >= 0.65 ? 0 : p <= 0.196 ? 254 : 205;
        ASSERT_EQ(v, expect) << "row " << r << " col " << x;
        occupied += v == 0;
      }
    EXPECT_EQ(occupied, f.occupied);
    // The right wall (x = 5.07) is near the right edge; the top wall (y = 4.04) near row 0.
    const int topWallRow = static_cast<int>(hgt) - 1 - grid->y2idx(4.04 + 0.01);
    const int col = grid->x2idx(0.0);
    EXPECT_EQ(px[topWallRow * w + col], 0);
  }
  // MRPT's ROS map_server reader agrees on geometry and on the three classes.
  {
    const auto ros = COccupancyGridMap2D::FromROSMapServerYAML(strata::joinPath(dir, "map.yaml"));
    ASSERT_EQ(ros.getSizeX(), grid->getSizeX());
    ASSERT_EQ(ros.getSizeY(), grid->getSizeY());
    EXPECT_NEAR(ros.getXMin(), grid->getXMin(), 1e-4);
    EXPECT_NEAR(ros.getYMin(), grid->getYMin(), 1e-4);
    EXPECT_NEAR(ros.getResolution(), grid->getResolution(), 1e-6);
    std::size_t agree = 0, total = 0;
    for (unsigned y = 0; y < grid->getSizeY(); ++y)
      for (unsigned x = 0; x < grid->getSizeX(); ++x) {
        const double p = 1.0 - grid->getCell(x, y);
        const double q = 1.0 - ros.getCell(x, y);
        if (p >= 0.65) {
          ++total;
          agree += q > 0.6;
        } else if (p <= 0.196) {
          ++total;
          agree += q < 0.4;
        }
      }
    EXPECT_EQ(agree, total);
  }
  // PNG with legend under the map.
  mrpt::img::CImage png;
  ASSERT_TRUE(png.loadFromFile(strata::joinPath(dir, "map.png")));
  EXPECT_EQ(png.getHeight(), grid->getSizeY() + 64);
  EXPECT_GE(png.getWidth(), grid->getSizeX());
  for (const auto& e : std::filesystem::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().rfind(".partial", 0), std::string::npos);
  std::filesystem::remove_all(dir);
}

// ---- plugin glue: re-rendering from revised poses -----------------------------------------

namespace {

// Run the mapper over the room with the given poses per frame; `revise` may change the
// trajectory after frame `reviseAfter` (then bumps its revision).
std::shared_ptr<COccupancyGridMap2D> runRoom(const std::vector<CPose3D>& truth,
                                             const std::vector<CPose3D>& estimate,
                                             std::map<std::string, std::string> params,
                                             std::size_t reviseAfter, bool callFinal,
                                             strata::Report* report = nullptr,
                                             std::vector<strata::LogEntry>* log = nullptr) {
  const Room room;
  strata::Products products;
  strata::testing::Harness<OccupancyGridMapper> h(params, &products, "grid");
  strata::Trajectory traj;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const CPose3D& believed = i <= reviseAfter ? estimate[i] : truth[i];
    traj.append({i, {}, believed, true});
    auto f = makeFrame(i, &believed, {roomScan(room, truth[i], kSensor, 1440, 2 * M_PI)});
    h.plugin().process(f, traj);
    if (i == reviseAfter) {
      for (std::size_t k = 0; k <= i; ++k) traj.revise(k, truth[k]);
      traj.bumpRevision();
    }
  }
  if (callFinal) h.plugin().trajectoryFinal(traj);
  h.finish();
  if (report) *report = h.plugin().report();
  if (log) *log = h.log().entries();
  std::filesystem::remove_all(h.outputDir());
  return products.get<COccupancyGridMap2D>("grid.grid", "test");
}

std::vector<CPose3D> drifted(const std::vector<CPose3D>& truth) {
  std::vector<CPose3D> e;
  for (std::size_t i = 0; i < truth.size(); ++i)
    e.push_back(truth[i] + CPose3D(0.04 * i, -0.03 * i, 0, mrpt::DEG2RAD(1.5 * i), 0, 0));
  return e;
}

}  // namespace

TEST(OccupancyGridPlugin, RevisedTrajectoryIsReRendered) {
  const auto truth = roomPoses();
  const auto estimate = drifted(truth);
  const std::size_t last = truth.size() - 1;
  const auto reference = runRoom(truth, truth, roomParams(), last, true);

  // Revised after the last frame, seen through trajectoryFinal().
  strata::Report rep;
  const auto revised = runRoom(truth, estimate, roomParams(), last, true, &rep);
  ASSERT_EQ(revised->getSizeX(), reference->getSizeX());
  ASSERT_EQ(revised->getSizeY(), reference->getSizeY());
  EXPECT_TRUE(revised->getRawMap() == reference->getRawMap());
  EXPECT_EQ(rep.numbers.at("rebuilds"), 1);

  // Revised mid-run and noticed by the next process() call (no trajectoryFinal()).
  const auto midRun = runRoom(truth, estimate, roomParams(), truth.size() / 2, false, &rep);
  EXPECT_TRUE(midRun->getRawMap() == reference->getRawMap());
  EXPECT_EQ(rep.numbers.at("rebuilds"), 1);
  EXPECT_EQ(rep.numbers.at("revisions_seen"), 1);

  // Control: without kept scans the drifted first estimates stay in the grid.
  auto params = roomParams();
  params["keep_scans"] = "false";
  std::vector<strata::LogEntry> log;
  const auto stale = runRoom(truth, estimate, params, last, true, &rep, &log);
  EXPECT_EQ(rep.numbers.at("rebuilds"), 0);
  EXPECT_GT(rep.numbers.at("revisions_ignored"), 0);
  ASSERT_EQ(log.size(), 1u);  // once, however many revisions
  EXPECT_EQ(log[0].level, strata::LogLevel::Warn);
  EXPECT_NE(log[0].message.find("keep_scans = false"), std::string::npos);
  const Room room;
  const auto good = compare(*reference, surfaceCells(*reference, room));
  const auto bad = compare(*stale, surfaceCells(*stale, room));
  std::printf("re-render: precision %.4f with the revised poses, %.4f with the first estimates\n",
              good.precision, bad.precision);
  EXPECT_GE(good.precision, 0.99);
  EXPECT_LT(bad.precision, 0.9);
}

// ---- plugin glue: filters, limits, errors --------------------------------------------------

TEST(OccupancyGridPlugin, LabelFilterAndNonScanObservations) {
  const Room room;
  auto params = roomParams();
  params["labels"] = "FRONT";
  params["product"] = "occ";
  strata::Products products;
  strata::testing::Harness<OccupancyGridMapper> h(params, &products, "mapper");
  EXPECT_EQ(h.plugin().productName(), "mapper.occ");
  const CPose3D pose(-1, -1, 0, 0, 0, 0);
  auto front = roomScan(room, pose, CPose3D(), 360, M_PI);
  front.sensorLabel = "FRONT";
  auto rear = roomScan(room, pose, CPose3D(0, 0, 0, M_PI, 0, 0), 360, M_PI);
  rear.sensorLabel = "REAR";
  auto f = makeFrame(0, &pose, {front, rear});
  f.observations.insert(std::make_shared<mrpt::obs::CObservationOdometry>());
  strata::Trajectory traj;
  h.plugin().process(f, traj);
  auto onlyRear = makeFrame(1, &pose, {rear});
  h.plugin().process(onlyRear, traj);
  h.finish();
  const auto rep = h.plugin().report();
  EXPECT_EQ(rep.numbers.at("scans_inserted"), 1);
  EXPECT_EQ(rep.numbers.at("frames_without_scan"), 1);
  const auto g = products.get<COccupancyGridMap2D>("mapper.occ", "test");
  // Only the front half-plane (x > -1) was observed.
  EXPECT_GT(g->getPos(1.0f, -1.0f), 0.6f);         // observed: free ...
  EXPECT_FLOAT_EQ(g->getPos(-3.0f, -1.0f), 0.5f);  // ... behind: unknown
  std::filesystem::remove_all(h.outputDir());
}

TEST(OccupancyGridPlugin, FixedExtentAndGrowth) {
  const Room room;
  const CPose3D pose(0, -2, 0, 0, 0, 0);
  for (bool grow : {true, false}) {
    auto params = roomParams();
    params["x_min"] = "-2";
    params["x_max"] = "2";
    params["y_min"] = "-3";
    params["y_max"] = "1";
    params["auto_grow"] = grow ? "true" : "false";
    strata::Products products;
    strata::testing::Harness<OccupancyGridMapper> h(params, &products, "grid");
    strata::Trajectory traj;
    auto f = makeFrame(0, &pose, {roomScan(room, pose, CPose3D(), 720, 2 * M_PI)});
    h.plugin().process(f, traj);
    h.finish();
    const auto g = products.get<COccupancyGridMap2D>("grid.grid", "test");
    if (grow) {
      EXPECT_GE(g->getXMax(), 5.07f);  // holds the right wall
      EXPECT_LE(g->getXMin(), -4.93f);
    } else {
      EXPECT_NEAR(g->getXMin(), -2, 1e-5);
      EXPECT_NEAR(g->getXMax(), 2, 1e-5);
      EXPECT_NEAR(g->getYMax(), 1, 1e-5);
      EXPECT_EQ(g->getSizeX(), 80u);
    }
    std::filesystem::remove_all(h.outputDir());
  }
}

TEST(OccupancyGridPlugin, BadDataAndBadConfig) {
  const Room room;
  strata::Products products;
  strata::testing::Harness<OccupancyGridMapper> h(roomParams(), &products, "grid");
  strata::Trajectory traj;
  CPose3D pose(0, 0, 0, 0, 0, 0);
  auto scan = roomScan(room, pose, CPose3D(), 100, M_PI);
  scan.setScanRange(10, std::nanf(""));
  auto f = makeFrame(0, &pose, {scan});
  h.plugin().process(f, traj);
  EXPECT_EQ(h.plugin().builder().stats().sanitizedRanges, 1u);
  const CPose3D nanPose(std::nan(""), 0, 0, 0, 0, 0);
  auto bad = makeFrame(7, &nanPose, {scan});
  try {
    h.plugin().process(bad, traj);
    FAIL() << "no DataError";
  } catch (const strata::DataError& e) {
    EXPECT_EQ(e.record(), 7u);
    EXPECT_EQ(e.source(), "room.rawlog#7");
  }
  // A pose kilometres away would make MRPT grow the grid to billions of cells.
  const CPose3D far(1e5, 0, 0, 0, 0, 0);
  auto farFrame = makeFrame(8, &far, {scan});
  try {
    h.plugin().process(farFrame, traj);
    FAIL() << "no DataError";
  } catch (const strata::DataError& e) {
    EXPECT_EQ(e.record(), 8u);
    EXPECT_NE(std::string(e.what()).find("max_cells"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(h.outputDir());

  auto params = roomParams();
  params["x_max"] = "-7";
  EXPECT_THROW(strata::testing::Harness<OccupancyGridMapper>(params, &products),
               strata::ConfigError);
  params = roomParams();
  params["free_certainty"] = "0.3";
  EXPECT_THROW(strata::testing::Harness<OccupancyGridMapper>(params, &products),
               strata::ConfigError);
  params = roomParams();
  params["likelihood_method"] = "magic";
  EXPECT_THROW(strata::testing::Harness<OccupancyGridMapper>(params, &products),
               strata::ConfigError);
  params = roomParams();
  params["resolution"] = "0";
  EXPECT_THROW(strata::testing::Harness<OccupancyGridMapper>(params, &products),
               strata::ConfigError);
}
