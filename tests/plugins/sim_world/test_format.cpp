// The world format: a valid file parses into the expected primitives, routes and materials;
// every kind of mistake is a WorldFormatError naming the line and the field.
#include "sim_world/route.h"
#include "sim_world/world_parser.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

using namespace strata::sim_world;

namespace {

const char* kValid = R"(# a comment line
world name=test version=1
robot height=1.3 radius=0.35
ground z=0.1 slope_x=0.01 texture=tiles scale=0.5 color=#a0a0a0
material name=brick texture=bricks scale=0.4 color=150,70,50 color2=200,200,190

box class=wall min=0,0,0 max=10,0.2,3 material=brick    # trailing comment
box class=desk center=2,2,0.7 size=1.6,0.8,0.03 yaw=30 texture=wood
cylinder class=trunk at=5,5 height=3 radius=0.2
cylinder class=pole from=1,1,0 to=1,1,4 radius=0.05
bar class=overhang from=0,3,1.8 to=2,3,1.8 width=0.1
sphere class=monument center=8,8,1 radius=0.5
canopy center=5,5,4 radii=2,2,1 count=200 leaf_radius=0.05,0.1 seed=3
bush center=7,1,0.5 radii=0.5,0.5,0.5 count=50
tree at=3,8 canopy_bottom=1.7 canopy_radii=2,2,1.5 count=300 branches=2 seed=5
bike at=6,3 yaw=90 color=200,0,0
car at=12,5 yaw=10 color=40,40,160

route name=acquisition count=5
waypoint x=0 y=1
waypoint x=4 y=1
route name=test spacing=0.5 closed=yes
waypoint x=0 y=0
waypoint x=2 y=0
waypoint x=2 y=2
waypoint x=0 y=2
route name=explicit
pose x=1 y=1 yaw=90
pose x=2 y=1
)";

/// The error parsing `text`, or a failure when it parses.
WorldFormatError errorOf(const std::string& text) {
  try {
    parseWorld(text, "bad.world");
  } catch (const WorldFormatError& e) {
    return e;
  }
  ADD_FAILURE() << "parsed without error:\n" << text;
  return WorldFormatError("", 0, "", "");
}

std::string withHeader(const std::string& body) { return "world name=t version=1\n" + body; }

}  // namespace

TEST(WorldFormat, ParsesEveryStatement) {
  const World w = parseWorld(kValid, "valid.world");
  EXPECT_EQ(w.name, "test");
  EXPECT_DOUBLE_EQ(w.robot.height, 1.3);
  EXPECT_DOUBLE_EQ(w.robot.radius, 0.35);
  ASSERT_TRUE(w.ground.has_value());
  EXPECT_DOUBLE_EQ(w.ground->slopeX, 0.01);
  // Heights are above the ground: the wall's base at x in [0, 10] sits at ground level.
  const Primitive& wall = w.primitives.front();
  EXPECT_EQ(wall.type, ShapeType::Box);
  EXPECT_EQ(wall.cls, kWall);
  EXPECT_NEAR(wall.center.z, 1.5 + w.groundHeight(5, 0.1), 1e-12);
  // Object bookkeeping: bike and car are compounds, the tree has trunk + branches + leaves.
  ASSERT_EQ(w.objects.size(), 11u);
  std::size_t treeObj = 0;
  for (const auto& o : w.objects)
    if (o.kind == "tree") treeObj = o.id;
  ASSERT_NE(treeObj, 0u);
  std::size_t trunk = 0, leaves = 0;
  for (const auto& p : w.primitives)
    if (p.object == treeObj) (p.cls == kTrunk ? trunk : leaves)++;
  EXPECT_EQ(trunk, 3u);  // trunk + 2 branches
  EXPECT_EQ(leaves, 300u);
  // Routes.
  ASSERT_EQ(w.routes.size(), 3u);
  const auto acq = samplePositions(w.routes[0]);
  ASSERT_EQ(acq.size(), 5u);
  EXPECT_NEAR(acq[2].x, 2.0, 1e-12);
  EXPECT_NEAR(acq[4].x, 4.0, 1e-12);
  const auto loop = samplePositions(w.routes[1]);
  EXPECT_EQ(loop.size(), 16u);  // closed, 8 m long, 0.5 m spacing, the end not repeated
  EXPECT_NEAR(loop[4].x, 2.0, 1e-12);
  EXPECT_NEAR(loop[4].yaw, M_PI / 2, 1e-12);  // on the vertex: the next segment's heading
  EXPECT_NEAR(loop[15].y, 0.5, 1e-12);        // last one on the closing segment
  const auto poses = samplePositions(w.routes[2]);
  ASSERT_EQ(poses.size(), 2u);
  EXPECT_NEAR(poses[0].yaw, M_PI / 2, 1e-12);
}

TEST(WorldFormat, HeaderMustComeFirstAndBeVersionOne) {
  auto e = errorOf("box class=wall min=0,0,0 max=1,1,1\n");
  EXPECT_EQ(e.line(), 1);
  EXPECT_NE(std::string(e.what()).find("first statement must be 'world"), std::string::npos);
  e = errorOf("world name=t version=2\n");
  EXPECT_EQ(e.field(), "version");
  e = errorOf("# nothing\n");
  EXPECT_EQ(e.line(), 0);
}

TEST(WorldFormat, ErrorsNameLineAndField) {
  struct Case {
    const char* body;
    int line;
    const char* field;
    const char* says;
  };
  const Case cases[] = {
      {"box class=wall min=0,0,0 max=1,1\n", 2, "max", "three numbers"},
      {"box class=wall min=0,0,0 max=1,1,abc\n", 2, "max", "'abc' is not a number"},
      {"box class=wal min=0,0,0 max=1,1,1\n", 2, "class", "did you mean 'wall'"},
      {"box class=wall min=0,0,0 max=1,1,1 colour=1,2,3\n", 2, "colour", "did you mean 'color'"},
      {"box class=wall min=0,0,0 max=1,1,1 texture=brick\n", 2, "texture", "did you mean 'bricks'"},
      {"box class=wall center=0,0,0 size=1,-1,1\n", 2, "size", "positive"},
      {"box class=wall min=0,0,0 max=1,1,1 yaw=10\n", 2, "yaw", "axis-aligned"},
      {"box class=wall min=0,0,0\n", 2, "box", "'max' is required"},
      {"\n\nsphere class=pole center=1,2,3 radius=0\n", 4, "radius", "positive"},
      {"cylinder class=pole from=1,1,0 to=1,1,0 radius=0.1\n", 2, "to", "zero length"},
      {"bar class=rack from=0,0,1 to=1,0,1 width=2\n", 2, "width", "above the maximum"},
      {"canopy center=0,0,3 radii=1,1,1 count=0\n", 2, "count", "outside"},
      {"canopy center=0,0,3 radii=1,1,1 count=10 leaf_radius=0.2,0.1\n", 2, "leaf_radius",
       "min <= max"},
      {"tree at=1,1 canopy_bottom=1.8 canopy_radii=2,2 count=5\n", 2, "canopy_radii",
       "three numbers"},
      {"bike at=1,1 yaw=north\n", 2, "yaw", "expected a number"},
      {"car at=1,1 color=300,0,0\n", 2, "color", "0-255"},
      {"box class=wall min=0,0,0 max=1,1,1 material=stone\n", 2, "material", "no material named"},
      {"bx class=wall\n", 2, "bx", "did you mean 'box'"},
      {"box class=wall min=0,0,0 min=1,1,1\n", 2, "min", "given twice"},
      {"box class=wall min=0,0,0 max=1,1,1 name\n", 2, "name", "expected key=value"},
      {"waypoint x=1 y=2\n", 2, "waypoint", "before any 'route'"},
      {"route name=r count=3 spacing=1\n", 2, "route", "not both"},
      {"route name=r count=3\nwaypoint x=0 y=0\npose x=1 y=1\n", 4, "pose", "mixes"},
      {"route name=r count=3\nwaypoint x=0 y=0\n", 2, "route", "at least two waypoints"},
      {"route name=r\nwaypoint x=0 y=0\nwaypoint x=1 y=0\n", 2, "route", "or their spacing"},
      {"route name=r count=2\nwaypoint x=0 y=0\nwaypoint x=0 y=0\n", 2, "route", "zero length"},
      {"route name=r count=2\nwaypoint x=0 y=0\nwaypoint x=1 y=0\nroute name=r count=2\n", 5,
       "name", "already defined"},
      {"robot height=1.2\n", 2, "robot", "'radius' is required"},
      {"box class=wall min=0,0,0 max=1,1,1\nground z=0\n", 3, "ground", "before the objects"},
      {"ground slope_x=2\n", 2, "slope_x", "above the maximum"},
      {"route name=r count=2 closed=maybe\n", 2, "closed", "yes/no"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.body);
    const WorldFormatError e = errorOf(withHeader(c.body));
    EXPECT_EQ(e.line(), c.line);
    EXPECT_EQ(e.field(), c.field);
    const std::string what = e.what();
    EXPECT_NE(what.find(c.says), std::string::npos) << what;
    EXPECT_EQ(what.rfind("bad.world: line " + std::to_string(c.line), 0), 0u) << what;
  }
}

// A route's positions are bounded like its count: a spacing along a route of absurd length once
// sampled without end (a hang), and an infinite length (waypoints at +-1e308) never ended.
TEST(WorldFormat, RoutePositionsAreBounded) {
  auto e =
      errorOf(withHeader("route name=r spacing=0.001\nwaypoint x=0 y=0\nwaypoint x=100000 y=0\n"));
  EXPECT_EQ(e.line(), 2);
  EXPECT_NE(std::string(e.what()).find("more than 1000000 positions"), std::string::npos)
      << e.what();
  e = errorOf(withHeader("route name=r count=2\nwaypoint x=-1e308 y=0\nwaypoint x=1e308 y=0\n"));
  EXPECT_EQ(e.line(), 2);
  EXPECT_NE(std::string(e.what()).find("not a finite number"), std::string::npos) << e.what();
  // Up to the bound, a spacing route samples as before.
  const World w = parseWorld(
      withHeader("route name=r spacing=0.01\nwaypoint x=0 y=0\nwaypoint x=1000 y=0\n"), "ok.world");
  EXPECT_EQ(samplePositions(w.routes[0]).size(), 100001u);
}

TEST(WorldFormat, MissingFileIsADataError) {
  try {
    loadWorld("/nonexistent/folder/x.world");
    FAIL() << "no error";
  } catch (const strata::DataError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
    EXPECT_EQ(e.source(), "/nonexistent/folder/x.world");
  }
}

TEST(WorldFormat, AbsoluteHeightsIgnoreTheSlope) {
  const World rel = parseWorld(
      "world name=a version=1\nground slope_x=0.1\nsphere class=pole center=10,0,1 radius=0.1\n",
      "a");
  const World abs = parseWorld(
      "world name=a version=1 heights=absolute\nground slope_x=0.1\nsphere class=pole "
      "center=10,0,1 radius=0.1\n",
      "a");
  EXPECT_NEAR(rel.primitives[0].center.z, 2.0, 1e-12);
  EXPECT_NEAR(abs.primitives[0].center.z, 1.0, 1e-12);
}
