// textured_model: the core on synthetic scenes (no data files) and the plugin through the
// harness: polygon checks, mapped areas against an independent renderer, the selection of the
// largest mapped area, the model files' round trip and the errors on bad inputs.
#include "textured_model/extraction.h"
#include "textured_model/model.h"
#include "textured_model/plugin.h"
#include "textured_model/render.h"

#include <strata/camera_models.h>
#include <strata/errors.h>
#include <strata/testing.h>

#include <mrpt/obs/CObservationStereoImages.h>
#include <mrpt/opengl/CSetOfTexturedTriangles.h>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <fstream>
#include <random>

namespace txm = strata::textured_model;
using mrpt::poses::CPose3D;
using Polygons = std::vector<mrpt::math::TPolygon3D>;
using Values = std::map<std::string, std::string>;

namespace {

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

cv::Mat noiseTexture(int n, unsigned seed) {
  cv::Mat m(n, n, CV_8UC3);
  std::mt19937 rng(seed);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x)
      m.at<cv::Vec3b>(y, x) = cv::Vec3b(rng() % 256, rng() % 256, rng() % 256);
  return m;
}

/// A smooth, recognisable texture: colour ramps along columns and rows.
cv::Mat rampTexture(int n) {
  cv::Mat m(n, n, CV_8UC3);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x)
      m.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<unsigned char>(255 * x / (n - 1)),
                                        static_cast<unsigned char>(255 * y / (n - 1)), 90);
  return m;
}

txm::View panoramaView(const CPose3D& cameraPose, std::size_t frame, cv::Mat image = {}) {
  txm::View v;
  v.frame = frame;
  v.camera = strata::CylindricalPanorama{};  // 720 x 100, 60 deg (the paper's)
  v.cameraPose = cameraPose;
  v.image = image.empty() ? cv::Mat(v.camera.height, v.camera.width, CV_8UC3, cv::Scalar(0, 0, 0))
                          : image;
  return v;
}

/// Mapped areas counted on a render of the segments with one flat colour each (3D ray-plane
/// intersections of render.cpp, independent of extraction.cpp's floor-plan solve).
std::vector<long long> areasByRendering(const std::vector<txm::Segment>& segs, const txm::View& v) {
  std::vector<cv::Mat> tex;
  for (std::size_t i = 0; i < segs.size(); ++i)
    tex.emplace_back(2, 2, CV_8UC3, cv::Scalar(static_cast<double>(i + 1), 0, 0));
  std::vector<txm::TexturedQuad> quads;
  for (std::size_t i = 0; i < segs.size(); ++i) {
    const auto& s = segs[i];
    quads.push_back(txm::TexturedQuad{
        {s.ax, s.ay, s.zMax}, {s.bx - s.ax, s.by - s.ay, 0}, {0, 0, s.zMin - s.zMax}, &tex[i]});
  }
  txm::RenderCamera cam;
  cam.kind = txm::RenderCamera::Kind::Panorama;
  cam.width = v.camera.width, cam.height = v.camera.height, cam.vfovDeg = v.camera.vfovDeg;
  cam.pose = v.cameraPose;
  const auto r = txm::renderQuads(quads, cam);
  std::vector<long long> areas(segs.size(), 0);
  for (int y = 0; y < r.image.rows; ++y)
    for (int x = 0; x < r.image.cols; ++x)
      if (r.covered.at<unsigned char>(y, x)) ++areas[r.image.at<cv::Vec3b>(y, x)[0] - 1];
  return areas;
}

}  // namespace

TEST(TexturedModelPolygons, VerticalQuadsBecomeSegmentsWithTheirLayer) {
  txm::LayerBands bands;
  Polygons quads;
  quads.push_back(txm::toPolygon({0, 1, 2, 3, 4, 0.0, 0.6}));
  quads.push_back(txm::toPolygon({0, 0, 0, 1, 0, 0.6, 0.85}));
  quads.push_back(txm::toPolygon({0, 0, 0, 1, 0, 0.85, 1.2}));
  quads.push_back(txm::toPolygon({0, 0, 0, 1, 0, 1.2, 1.6}));
  // Another vertex order of the same quad (b@zMax first): a = vertex 0's floor-plan point.
  quads.push_back({{5, 6, 1.6}, {5, 6, 1.2}, {7, 6, 1.2}, {7, 6, 1.6}});
  const auto segs = txm::segmentsFromPolygons(quads, bands, "product 'c.segments' polygon");
  ASSERT_EQ(segs.size(), 5u);
  EXPECT_EQ(segs[0].layer, 0);
  EXPECT_EQ(segs[1].layer, 1);
  EXPECT_EQ(segs[2].layer, 2);
  EXPECT_EQ(segs[3].layer, 3);
  EXPECT_DOUBLE_EQ(segs[0].ax, 1);
  EXPECT_DOUBLE_EQ(segs[0].by, 4);
  EXPECT_DOUBLE_EQ(segs[4].ax, 5);
  EXPECT_DOUBLE_EQ(segs[4].bx, 7);
  EXPECT_DOUBLE_EQ(segs[4].zMin, 1.2);
  EXPECT_EQ(segs[4].layer, 3);
}

TEST(TexturedModelPolygons, NonQuadsAreDataErrorsNamingThePolygon) {
  txm::LayerBands bands;
  auto expectError = [&](const Polygons& q, const std::string& what) {
    try {
      txm::segmentsFromPolygons(q, bands, "product 'c.segments' polygon");
      FAIL() << "no error for " << what;
    } catch (const strata::DataError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("c.segments"), std::string::npos) << m;
      EXPECT_NE(m.find("record 1"), std::string::npos) << m;
      EXPECT_NE(m.find(what), std::string::npos) << m;
    }
  };
  const auto good = txm::toPolygon({0, 0, 0, 1, 0, 0, 0.6});
  expectError({good, {{0, 0, 0}, {1, 0, 0}, {1, 0, 1}}}, "3 vertices");
  expectError({good, {{0, 0, 0}, {1, 0, 0}, {1, 1, 1}, {0, 0, 1}}}, "not vertical");
  expectError({good, {{0, 0, 0}, {0, 0, 0}, {0, 0, 1}, {0, 0, 1}}}, "zero length");
  expectError({good, {{0, 0, 0}, {1, 0, 0}, {1, 0, 0}, {0, 0, 0}}}, "zero height");
  expectError({good, {{0, 0, 0}, {1, 0, NAN}, {1, 0, 1}, {0, 0, 1}}}, "non-finite");
  expectError({good, {{0, 0, 0}, {1, 0, 0.5}, {1, 0, 1}, {0, 0, 1}}}, "not a vertical rectangle");
}

TEST(TexturedModelAreas, AreasAgreeWithAnIndependentRenderAndSeeOcclusion) {
  // A wall 2 m ahead, a shorter board 1 m ahead hiding part of it, a side wall.
  std::vector<txm::Segment> segs{{0, 2, -1.5, 2, 1.5, 0.2, 1.6},
                                 {0, 1, -0.3, 1, 0.3, 0.5, 1.0},
                                 {0, -1, 1.5, 2, 1.5, 0.0, 1.6}};
  // Upright cameras (solved per column) and tilted ones (solved per pixel).
  for (const auto& pose :
       {CPose3D(0, 0, 1.3, 0, 0, 0), CPose3D(0.4, -0.5, 1.3, 0.7, 0, 0),
        CPose3D(-0.5, 0.8, 1.1, -2.0, 0, 0), CPose3D(0.2, 0.1, 1.2, 0.3, 0.12, -0.08)}) {
    const txm::View v = panoramaView(pose, 0);
    const auto fast = txm::mappedAreas(v, segs);
    const auto slow = areasByRendering(segs, v);
    for (std::size_t i = 0; i < segs.size(); ++i) {
      EXPECT_GT(fast[i], 0) << "segment " << i;
      EXPECT_NEAR(static_cast<double>(fast[i]), static_cast<double>(slow[i]),
                  2 + 0.01 * static_cast<double>(slow[i]))
          << "segment " << i << " pose " << pose;
    }
  }
  // Removing the board uncovers the wall behind it by about the board's own area.
  const txm::View v = panoramaView(CPose3D(0, 0, 1.3, 0, 0, 0), 0);
  const auto with = txm::mappedAreas(v, segs);
  const auto without = txm::mappedAreas(v, {segs[0], segs[2]});
  EXPECT_GT(without[0], with[0] + with[1] / 2);
  EXPECT_LT(without[0], with[0] + 2 * with[1]);
}

TEST(TexturedModelAreas, OccluderCullingKeepsVisibilityExact) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-4, 4), Z(0, 2);
  std::vector<txm::Segment> segs;
  for (int i = 0; i < 40; ++i) {
    const double x = U(rng), y = U(rng), a = U(rng);
    const double z0 = Z(rng);
    segs.push_back({0, x, y, x + 0.8 * std::cos(a), y + 0.8 * std::sin(a), z0, z0 + 0.5});
  }
  const txm::View v = panoramaView(CPose3D(0.1, -0.2, 1.0, 0.4, 0, 0), 0);
  long long visible = 0, hidden = 0;
  for (int s = 0; s < 40; ++s) {
    const auto occ = txm::occludersOf(v, segs, s);
    for (int row = 0; row < 32; row += 3)
      for (int col = 0; col < 32; col += 3) {
        const auto p = txm::texelPoint(segs[s], col, row, 32);
        double u1, v1, u2, v2;
        const bool all = txm::texelVisible(v, segs, s, p, u1, v1);
        const bool culled = txm::texelVisible(v, segs, s, p, u2, v2, &occ);
        ASSERT_EQ(all, culled) << "segment " << s << " texel " << col << "," << row;
        (all ? visible : hidden)++;
      }
  }
  EXPECT_GT(visible, 100);
  EXPECT_GT(hidden, 100);
}

// Upright cameras take the per-column solve, tilted ones the per-texel texelVisible(); a tilt of
// 1e-7 rad changes no projection by more than 1e-5 px, so both must give the same textures on
// a cluttered scene with occlusions and views filling in hidden texels.
TEST(TexturedModelWarp, PerColumnSolveEqualsPerTexelVisibility) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(-4, 4), Z(0, 1.5);
  std::vector<txm::Segment> segs;
  for (int i = 0; i < 30; ++i) {
    const double x = U(rng), y = U(rng), a = U(rng), z0 = Z(rng);
    segs.push_back({0, x, y, x + 0.9 * std::cos(a), y + 0.9 * std::sin(a), z0, z0 + 0.6});
  }
  std::vector<txm::View> upright, tilted;
  for (int k = 0; k < 4; ++k) {
    const cv::Mat img = noiseTexture(720, 10 + k)(cv::Rect(0, 0, 720, 100)).clone();
    const double x = -1.5 + k, y = 0.3 * k, yaw = 0.7 * k;
    upright.push_back(panoramaView(CPose3D(x, y, 1.3, yaw, 0, 0), k, img));
    tilted.push_back(panoramaView(CPose3D(x, y, 1.3, yaw, 1e-7, 0), k, img));
  }
  txm::ExtractionOptions o;
  o.textureSize = 48;
  const auto a = txm::extractTextures(segs, upright, o);
  const auto b = txm::extractTextures(segs, tilted, o);
  long long textured = 0, differing = 0, texels = 0;
  for (std::size_t s = 0; s < segs.size(); ++s) {
    ASSERT_EQ(a.segments[s].view, b.segments[s].view) << "segment " << s;
    if (a.segments[s].texture.empty()) continue;
    ++textured;
    EXPECT_NEAR(a.segments[s].coverage, b.segments[s].coverage, 2.0 / (48 * 48)) << s;
    cv::Mat d;
    cv::absdiff(a.segments[s].texture, b.segments[s].texture, d);
    for (int y = 0; y < d.rows; ++y)
      for (int x = 0; x < d.cols; ++x) differing += d.at<cv::Vec3b>(y, x) != cv::Vec3b(0, 0, 0);
    texels += 48 * 48;
  }
  EXPECT_GT(textured, 15);
  EXPECT_LE(differing, texels / 1000) << differing << " of " << texels << " texels differ";
}

TEST(TexturedModelSelection, TheViewOfLargestMappedAreaIsSelected) {
  std::vector<txm::Segment> segs{{0, 0, 3, 2, 3, 0.9, 1.5},    // wall, north of the views
                                 {0, 3, -2, 3, 2, 0.2, 1.6}};  // wall, east of the views
  std::vector<txm::View> views;
  const double ys[4] = {2.0, 0.5, 1.2, -1.0};  // distances to segment 0: 1, 2.5, 1.8, 4 m
  for (int k = 0; k < 4; ++k) views.push_back(panoramaView(CPose3D(1, ys[k], 1.3, 0, 0, 0), k));
  txm::ExtractionOptions o;
  o.textureSize = 32;
  auto r = txm::extractTextures(segs, views, o);
  ASSERT_EQ(r.areas.size(), 4u);
  for (std::size_t s = 0; s < segs.size(); ++s) {
    const auto& t = r.segments[s];
    ASSERT_GE(t.view, 0);
    for (std::size_t v = 0; v < views.size(); ++v) EXPECT_LE(r.areas[v][s], t.mappedArea);
    EXPECT_EQ(t.mappedArea, r.areas[static_cast<std::size_t>(t.view)][s]);
  }
  EXPECT_EQ(r.segments[0].view, 0);  // the nearest view of segment 0
  EXPECT_GT(r.areas[0][0], r.areas[2][0]);
  EXPECT_GT(r.areas[2][0], r.areas[1][0]);
  EXPECT_GT(r.areas[1][0], r.areas[3][0]);

  // A board right in front of view 0 hides segment 0 from it: another view is selected.
  segs.push_back({0, 0.5, 2.5, 1.5, 2.5, 1.0, 1.4});
  r = txm::extractTextures(segs, views, o);
  EXPECT_NE(r.segments[0].view, 0);
  EXPECT_LT(r.areas[0][0], r.areas[static_cast<std::size_t>(r.segments[0].view)][0]);

  // Below min_mapped_area: no texture.
  o.minMappedArea = 1000000;
  r = txm::extractTextures(segs, views, o);
  for (const auto& t : r.segments) {
    EXPECT_EQ(t.view, -1);
    EXPECT_TRUE(t.texture.empty());
  }
}

TEST(TexturedModelWarp, AWallRenderedIntoAPanoramaComesBackAsItsTexture) {
  // Render a textured wall into a panorama of 4x the paper's resolution, extract it again.
  const txm::Segment wall{0, 1.5, 1.0, 1.5, -1.0, 0.4, 1.6};  // a east of the camera, b south
  const cv::Mat truth = rampTexture(256);
  txm::TexturedQuad q{{wall.ax, wall.ay, wall.zMax}, {0, -2.0, 0}, {0, 0, -1.2}, &truth};
  txm::RenderCamera cam;
  cam.kind = txm::RenderCamera::Kind::Panorama;
  cam.width = 2880, cam.height = 400, cam.vfovDeg = 60;
  cam.pose = CPose3D(0, 0, 1.0, 0, 0, 0);
  const auto img = txm::renderQuads({q}, cam).image;
  txm::View v;
  v.camera.width = cam.width, v.camera.height = cam.height, v.camera.vfovDeg = cam.vfovDeg;
  v.cameraPose = cam.pose;
  v.image = img;
  txm::ExtractionOptions o;
  const auto r = txm::extractTextures({wall}, {v}, o);
  ASSERT_EQ(r.segments[0].view, 0);
  EXPECT_NEAR(r.segments[0].primaryCoverage, 1.0, 1e-9);
  const cv::Mat& t = r.segments[0].texture;
  ASSERT_EQ(t.rows, 256);
  ASSERT_EQ(t.cols, 256);
  double err = 0, mirrored = 0;
  for (int y = 0; y < 256; ++y)
    for (int x = 0; x < 256; ++x)
      for (int c = 0; c < 2; ++c) {
        err += std::abs(t.at<cv::Vec3b>(y, x)[c] - truth.at<cv::Vec3b>(y, x)[c]);
        mirrored += std::abs(t.at<cv::Vec3b>(y, x)[c] - truth.at<cv::Vec3b>(255 - y, 255 - x)[c]);
      }
  err /= 2 * 256 * 256, mirrored /= 2 * 256 * 256;
  EXPECT_LT(err, 2.0) << "texture orientation or warp wrong";
  EXPECT_GT(mirrored, 50.0);
}

TEST(TexturedModelFiles, SegmentsObjAndMtlRoundTrip) {
  txm::Model m;
  for (int i = 0; i < 3; ++i) {
    txm::SegmentRecord r;
    r.index = i;
    r.segment = {i, 0.1 * i, -1.25, 2.5 + i, 3.125, 0.6 * i / 2, 0.6 * i / 2 + 0.25};
    if (i != 1) {
      r.texture = txm::texturePath(i);
      r.sourceFrame = 10 + i;
      r.mappedAreaPx = 1000 * i + 7;
    }
    m.segments.push_back(r);
    m.textures.push_back(i != 1 ? noiseTexture(256, i) : cv::Mat());
  }
  m.floor = {0.0, -1, -2, 4, 5, noiseTexture(16, 9), 0.5};
  m.ceiling = {2.6, -1, -2, 4, 5, cv::Mat(8, 8, CV_8UC3, cv::Scalar(10, 20, 30)), 1.0};
  const std::string dir = strata::testing::makeTempFolder("textured_model_files");
  std::filesystem::create_directories(dir + "/textures");
  for (int i : {0, 2}) cv::imwrite(dir + "/" + txm::texturePath(i), m.textures[i]);
  cv::imwrite(dir + "/textures/floor.png", m.floor.texture);
  cv::imwrite(dir + "/textures/ceiling.png", m.ceiling.texture);
  std::ofstream(dir + "/segments.csv") << txm::segmentsCsv(m.segments);
  std::ofstream(dir + "/model.obj") << txm::objText(m);
  std::ofstream(dir + "/model.mtl") << txm::mtlText(m);

  const std::string csv = readAll(dir + "/segments.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "index,layer,ax,ay,bx,by,z_min,z_max,texture,source_frame,mapped_area_px");
  EXPECT_NE(csv.find("\n1,1,0.1000,-1.2500,3.5000,3.1250,0.3000,0.5500,,-1,0\n"), std::string::npos)
      << csv;
  const std::string obj = readAll(dir + "/model.obj");
  EXPECT_NE(obj.find("o layer2_seg2\n"), std::string::npos);
  EXPECT_NE(obj.find("usemtl seg_2\n"), std::string::npos);
  EXPECT_NE(readAll(dir + "/model.mtl").find("newmtl seg_0\n"), std::string::npos);
  EXPECT_NE(readAll(dir + "/model.mtl").find("map_Kd textures/seg_0.png\n"), std::string::npos);

  const txm::Model back = txm::loadModel(dir);
  ASSERT_EQ(back.segments.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    const auto &a = m.segments[i], &b = back.segments[i];
    EXPECT_EQ(b.index, a.index);
    EXPECT_EQ(b.segment.layer, a.segment.layer);
    EXPECT_NEAR(b.segment.ax, a.segment.ax, 1e-4);
    EXPECT_NEAR(b.segment.ay, a.segment.ay, 1e-4);
    EXPECT_NEAR(b.segment.bx, a.segment.bx, 1e-4);
    EXPECT_NEAR(b.segment.by, a.segment.by, 1e-4);
    EXPECT_NEAR(b.segment.zMin, a.segment.zMin, 1e-4);
    EXPECT_NEAR(b.segment.zMax, a.segment.zMax, 1e-4);
    EXPECT_EQ(b.texture, a.texture);
    EXPECT_EQ(b.sourceFrame, a.sourceFrame);
    EXPECT_EQ(b.mappedAreaPx, a.mappedAreaPx);
    ASSERT_EQ(back.textures[i].empty(), m.textures[i].empty());
    if (!m.textures[i].empty()) {
      EXPECT_EQ(cv::norm(back.textures[i], m.textures[i]), 0.0);
    }
  }
  // OBJ: the contract's vertex order and texture coordinates.
  const auto objects = txm::parseObj(obj, "model.obj");
  ASSERT_EQ(objects.size(), 5u);
  const auto& o0 = objects[0];
  const auto& s0 = m.segments[0].segment;
  ASSERT_EQ(o0.vertices.size(), 4u);
  EXPECT_NEAR(o0.vertices[1].x, s0.bx, 1e-6);
  EXPECT_NEAR(o0.vertices[1].z, s0.zMin, 1e-6);
  EXPECT_NEAR(o0.vertices[3].x, s0.ax, 1e-6);
  EXPECT_NEAR(o0.vertices[3].z, s0.zMax, 1e-6);
  EXPECT_EQ(o0.uv[2][0], 1.0);
  EXPECT_EQ(o0.uv[2][1], 1.0);
  EXPECT_EQ(objects[3].name, "floor");
  EXPECT_EQ(objects[4].name, "ceiling");
  for (const txm::Surface* s : {&back.floor, &back.ceiling}) {
    const txm::Surface& a = s == &back.floor ? m.floor : m.ceiling;
    EXPECT_NEAR(s->z, a.z, 1e-6);
    EXPECT_NEAR(s->xMin, a.xMin, 1e-6);
    EXPECT_NEAR(s->yMax, a.yMax, 1e-6);
    EXPECT_NEAR(s->tile, a.tile, 1e-6);
    EXPECT_EQ(cv::norm(s->texture, a.texture), 0.0);
  }
}

TEST(TexturedModelFiles, MalformedFilesNameFileAndLine) {
  auto expectError = [](const std::function<void()>& f, const std::string& what) {
    try {
      f();
      FAIL() << "no error: " << what;
    } catch (const strata::DataError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  expectError([] { txm::parseSegmentsCsv("index,layer\n", "s.csv"); }, "s.csv, record 1");
  const std::string header = std::string(txm::kSegmentsCsvHeader) + "\n";
  expectError([&] { txm::parseSegmentsCsv(header + "0,1,0,0,1,0,0,1,,-1\n", "s.csv"); },
              "s.csv, record 2: expected 11");
  expectError([&] { txm::parseSegmentsCsv(header + "0,1,0,x,1,0,0,1,,-1,0\n", "s.csv"); },
              "ay: expected a finite number");
  expectError([&] { txm::parseSegmentsCsv(header + "0,7,0,0,1,0,0,1,,-1,0\n", "s.csv"); },
              "layer must be 0..3");
  expectError([] { txm::parseObj("o a\nv 0 0 0\nf 1/1 2/1\n", "m.obj"); }, "m.obj, record 3");
  expectError([] { txm::loadModel("/nonexistent/folder"); }, "cannot open");
}

// --- the plugin through the harness -------------------------------------------------------

namespace {

/// A stereo observation whose upper image shows `quads` (rendered at the upper camera).
mrpt::obs::CObservationStereoImages::Ptr syntheticStereo(
    const std::vector<txm::TexturedQuad>& quads, const CPose3D& robot) {
  strata::OmniStereoRig rig;
  auto obs = std::make_shared<mrpt::obs::CObservationStereoImages>();
  obs->sensorLabel = "OMNISTEREO";
  strata::encodeRig(rig, *obs);
  txm::RenderCamera cam;
  cam.kind = txm::RenderCamera::Kind::Panorama;
  cam.width = rig.camera.width, cam.height = rig.camera.height, cam.vfovDeg = rig.camera.vfovDeg;
  cam.pose = robot + CPose3D(0, 0, rig.upperCenter().z, 0, 0, 0);
  const auto upper = txm::renderQuads(quads, cam).image;
  obs->imageLeft = mrpt::img::CImage(upper, mrpt::img::DEEP_COPY);
  obs->imageRight = mrpt::img::CImage(upper, mrpt::img::DEEP_COPY);
  return obs;
}

strata::Frame frameWith(std::size_t index, const CPose3D& pose, mrpt::obs::CObservation::Ptr obs) {
  strata::Frame f;
  f.index = index;
  f.sourceRecord = "synthetic.rawlog#" + std::to_string(index);
  f.timestamp = mrpt::Clock::fromDouble(1000.0 + index);
  if (obs) f.observations.insert(obs);
  f.pose = pose;
  return f;
}

}  // namespace

TEST(TexturedModelPlugin, WritesTheModelFilesOfTheContract) {
  const txm::Segment wall{0, 3, 2, 3, -2, 0.0, 0.6};
  const txm::Segment wall2{0, 3, 2, 3, -2, 1.2, 1.6};
  const cv::Mat tex = rampTexture(64);
  std::vector<txm::TexturedQuad> quads;
  for (const auto& s : {wall, wall2})
    quads.push_back(
        {{s.ax, s.ay, s.zMax}, {s.bx - s.ax, s.by - s.ay, 0}, {0, 0, s.zMin - s.zMax}, &tex});
  strata::Products products;
  products.put("contours.segments",
               std::make_shared<Polygons>(Polygons{txm::toPolygon(wall), txm::toPolygon(wall2)}),
               "contours");
  strata::testing::Harness<txm::TexturedModelMapper> h(
      {{"views", "0 0 1.3 0 0 0; 0.5 0 1.0 10 0 0"}, {"view_width", "64"}, {"view_height", "48"}},
      &products);
  strata::Trajectory traj;
  const CPose3D poses[3] = {{0, 0, 0, 0, 0, 0}, {1.8, 0.5, 0, 0.3, 0, 0}, {0.8, -1, 0, -0.2, 0, 0}};
  for (std::size_t k = 0; k < 3; ++k) {
    h.plugin().process(frameWith(k, poses[k], syntheticStereo(quads, poses[k])), traj);
    traj.append({k, mrpt::Clock::fromDouble(1000.0 + k), poses[k], true});
  }
  h.plugin().process(frameWith(3, poses[0], nullptr), traj);  // no stereo pair: skipped
  h.plugin().trajectoryFinal(traj);
  h.finish();
  const std::string dir = h.outputDir();
  for (const char* f : {"segments.csv", "model.obj", "model.mtl", "candidates.tum", "model.3Dscene",
                        "textures/seg_0.png", "textures/seg_1.png", "textures/floor.png",
                        "textures/ceiling.png", "view_0.png", "view_1.png"})
    EXPECT_TRUE(std::filesystem::is_regular_file(dir + "/" + f)) << f;
  const std::string scene = readAll(dir + "/model.3Dscene");
  ASSERT_GT(scene.size(), 2u);
  EXPECT_EQ(static_cast<unsigned char>(scene[0]), 0x1f);  // gzip
  EXPECT_EQ(static_cast<unsigned char>(scene[1]), 0x8b);
  // The scene reads back (as SceneViewer3D would) with the segments' textures.
  mrpt::opengl::COpenGLScene back;
  ASSERT_TRUE(back.loadFromFile(dir + "/model.3Dscene"));
  for (const char* name : {"layer0_seg0", "layer3_seg1", "floor", "ceiling"})
    EXPECT_TRUE(back.getByName(name)) << name;
  const auto seg1 = std::dynamic_pointer_cast<mrpt::opengl::CSetOfTexturedTriangles>(
      back.getByName("layer3_seg1"));
  ASSERT_TRUE(seg1);
  EXPECT_EQ(seg1->getTrianglesCount(), 2u);
  EXPECT_EQ(seg1->getTextureImage().getWidth(), 256u);
  // One candidate per frame with a stereo pair.
  const std::string tum = readAll(dir + "/candidates.tum");
  EXPECT_EQ(std::count(tum.begin(), tum.end(), '\n'), 3);
  EXPECT_EQ(tum.substr(0, tum.find(' ')), "1000.000000");
  // The nearest view (robot 1, 1.2 m from the wall) is selected for the upper segment; the
  // lower one (0-0.6 m) lies below its 30 deg lower field of view (down to 0.61 m at 1.2 m),
  // so the next nearest view (robot 2, 2.2 m) maps it to the largest area.
  const auto model = txm::loadModel(dir);
  ASSERT_EQ(model.segments.size(), 2u);
  EXPECT_EQ(model.segments[0].sourceFrame, 2);
  EXPECT_EQ(model.segments[1].sourceFrame, 1);
  EXPECT_EQ(model.segments[1].segment.layer, 3);
  EXPECT_GT(model.segments[0].mappedAreaPx, 100);
  // The texture is the rendered wall's again (the panorama is 720 columns: blurred ramps).
  const cv::Mat t = model.textures[1];
  ASSERT_EQ(t.rows, 256);
  double err = 0;
  for (int y = 0; y < 256; y += 4)
    for (int x = 0; x < 256; x += 4) {
      const cv::Vec3b want = tex.at<cv::Vec3b>(y * 63 / 255, x * 63 / 255);
      err += std::abs(t.at<cv::Vec3b>(y, x)[0] - want[0]) +
             std::abs(t.at<cv::Vec3b>(y, x)[1] - want[1]);
    }
  err /= 2 * 64 * 64;
  EXPECT_LT(err, 8.0);
  const auto rep = h.plugin().report();
  EXPECT_EQ(rep.numbers.at("frames_without_stereo"), 1);
  EXPECT_EQ(rep.numbers.at("segments_textured"), 2);
  EXPECT_EQ(h.log().entries().size(), 0u);  // the segments were there at finalize()
  std::filesystem::remove_all(dir);
}

TEST(TexturedModelPlugin, BadInputsGiveClearErrors) {
  const CPose3D pose(0, 0, 0, 0, 0, 0);
  const txm::Segment wall{0, 3, 2, 3, -2, 0.0, 0.6};
  const cv::Mat tex = rampTexture(8);
  std::vector<txm::TexturedQuad> quads{{{3, 2, 0.6}, {0, -4, 0}, {0, 0, -0.6}, &tex}};
  strata::Trajectory traj;
  {  // the segments product is missing
    strata::testing::Harness<txm::TexturedModelMapper> h(Values{{"segments", "nowhere.segments"}});
    h.plugin().process(frameWith(0, pose, syntheticStereo(quads, pose)), traj);
    try {
      h.finish();
      FAIL() << "no error for a missing product";
    } catch (const strata::Error& e) {
      EXPECT_NE(std::string(e.what()).find("nowhere.segments"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("not been published"), std::string::npos) << e.what();
    }
  }
  strata::Products products;
  products.put("contours.segments", std::make_shared<Polygons>(Polygons{txm::toPolygon(wall)}),
               "contours");
  {  // no stereo pairs with the label
    strata::testing::Harness<txm::TexturedModelMapper> h(Values{{"stereo_label", "UPPER"}},
                                                         &products);
    h.plugin().process(frameWith(0, pose, syntheticStereo(quads, pose)), traj);
    try {
      h.finish();
      FAIL() << "no error without stereo pairs";
    } catch (const strata::DataError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("no frame had a stereo pair labelled 'UPPER'"), std::string::npos) << m;
      EXPECT_NE(m.find("'OMNISTEREO' x1"), std::string::npos) << m;
    }
  }
  {  // a stereo pair without the panorama rig
    strata::testing::Harness<txm::TexturedModelMapper> h({}, &products);
    auto obs = syntheticStereo(quads, pose);
    obs->leftCamera.cameraName = "pinhole";
    try {
      h.plugin().process(frameWith(5, pose, obs), traj);
      FAIL() << "no error for a stereo pair without the rig";
    } catch (const strata::DataError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("synthetic.rawlog#5, record 5"), std::string::npos) << m;
      EXPECT_NE(m.find("cylindrical panorama rig"), std::string::npos) << m;
    }
  }
  {  // a polygon that is not a vertical quad
    strata::Products bad;
    bad.put("contours.segments",
            std::make_shared<Polygons>(Polygons{txm::toPolygon(wall), {{0, 0, 0}, {1, 1, 1}}}),
            "contours");
    strata::testing::Harness<txm::TexturedModelMapper> h({}, &bad);
    h.plugin().process(frameWith(0, pose, syntheticStereo(quads, pose)), traj);
    try {
      h.finish();
      FAIL() << "no error for a bad polygon";
    } catch (const strata::DataError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("product 'contours.segments' polygon, record 1"), std::string::npos) << m;
    }
  }
  // Bad parameters.
  EXPECT_THROW(strata::testing::Harness<txm::TexturedModelMapper>(Values{{"views", "1 2 3"}}),
               strata::ConfigError);
  EXPECT_THROW(strata::testing::Harness<txm::TexturedModelMapper>(Values{{"floor_color", "1,2"}}),
               strata::ConfigError);
  EXPECT_THROW(
      strata::testing::Harness<txm::TexturedModelMapper>(Values{{"floor_texture", "/no/such.png"}}),
      strata::ConfigError);
}
