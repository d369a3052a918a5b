#include "contours.h"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace strata::layered_contours {

std::pair<double, double> layerBand(const LayerOptions& o, int layer) {
  if (layer == 0) return {0.0, o.bounds[0]};
  return {o.bounds[layer - 1], o.bounds[layer]};
}

Point2 toWorld(const Raster& r, const cv::Point& p) { return Point2{r.cx(p.x), r.cy(p.y)}; }

cv::Point toPixel(const Raster& r, const Point2& p) { return cv::Point(r.col(p.x), r.row(p.y)); }

ContourResult computeContours(const mrpt::maps::COccupancyGridMap2D& lrf,
                              const std::vector<Point3>& voxels,
                              const std::vector<Pose2>& trajectory, const ContourOptions& o) {
  ContourResult res;
  res.maps = buildLayerMaps(lrf, voxels, o.layers);
  const Raster& r = res.maps.raster;
  InitialOptions io = o.initial;
  const auto chains = detectInitialSegments(res.maps.freeSpace, r, trajectory, io);
  for (const auto& c : chains) {
    std::vector<cv::Point> px;
    for (const auto& p : c.points) {
      const cv::Point q = toPixel(r, p);
      if (px.empty() || px.back() != q) px.push_back(q);
    }
    if (!px.empty()) res.initial.push_back(px);
  }
  ActiveContours acm(res.maps, o.acm);
  acm.setAll(res.initial);
  res.energy[0] = acm.totalEnergy(o.acm.second);
  res.stats = acm.refine();
  res.energy[1] = acm.totalEnergy(o.acm.second);
  res.final = acm.layers();
  return res;
}

std::vector<PlaneSegment> toSegments(const std::array<Chains, kLayers>& layers,
                                     const Raster& raster, const LayerOptions& o) {
  std::vector<PlaneSegment> out;
  for (int l = 0; l < kLayers; ++l) {
    const auto band = layerBand(o, l);
    for (std::size_t c = 0; c < layers[l].size(); ++c)
      for (std::size_t i = 1; i < layers[l][c].size(); ++i) {
        if (layers[l][c][i - 1] == layers[l][c][i]) continue;  // merged points: no plane
        PlaneSegment s;
        s.layer = l;
        s.chain = static_cast<int>(c);
        s.index = static_cast<int>(i - 1);
        s.p0 = toWorld(raster, layers[l][c][i - 1]);
        s.p1 = toWorld(raster, layers[l][c][i]);
        s.zMin = band.first;
        s.zMax = band.second;
        out.push_back(s);
      }
  }
  return out;
}

std::vector<mrpt::math::TPolygon3D> toPolygons(const std::vector<PlaneSegment>& segments) {
  std::vector<mrpt::math::TPolygon3D> out;
  out.reserve(segments.size());
  for (const auto& s : segments) {
    mrpt::math::TPolygon3D q;
    q.emplace_back(s.p0.x, s.p0.y, s.zMin);
    q.emplace_back(s.p1.x, s.p1.y, s.zMin);
    q.emplace_back(s.p1.x, s.p1.y, s.zMax);
    q.emplace_back(s.p0.x, s.p0.y, s.zMax);
    out.push_back(q);
  }
  return out;
}

std::string segmentsCsv(const std::vector<PlaneSegment>& initial,
                        const std::vector<PlaneSegment>& final) {
  std::ostringstream os;
  os << "stage,layer,chain,segment,x0,y0,x1,y1,z_min,z_max\n";
  char buf[256];
  auto put = [&](const char* stage, const std::vector<PlaneSegment>& v) {
    for (const auto& s : v) {
      std::snprintf(buf, sizeof buf, "%s,%d,%d,%d,%.4f,%.4f,%.4f,%.4f,%.3f,%.3f\n", stage, s.layer,
                    s.chain, s.index, s.p0.x, s.p0.y, s.p1.x, s.p1.y, s.zMin, s.zMax);
      os << buf;
    }
  };
  put("initial", initial);
  put("final", final);
  return os.str();
}

cv::Mat layerPicture(const ContourResult& r, int layer, int scale, const std::string& caption) {
  const Raster& ra = r.maps.raster;
  const int captionRows = 22;
  cv::Mat img(ra.ny * scale + captionRows, ra.nx * scale, CV_8UC3, cv::Scalar(255, 255, 255));
  auto rowOf = [&](double iy) { return (ra.ny - 1 - iy) * scale; };  // north up
  for (int iy = 0; iy < ra.ny; ++iy)
    for (int ix = 0; ix < ra.nx; ++ix) {
      cv::Scalar colour;
      if (r.maps.obstacle[layer].at<unsigned char>(iy, ix))
        colour = cv::Scalar(0, 0, 0);
      else if (r.maps.lrfFree.at<unsigned char>(iy, ix))
        colour = cv::Scalar(190, 190, 190);
      else
        continue;
      cv::rectangle(img, cv::Rect(ix * scale, static_cast<int>(rowOf(iy)), scale, scale), colour,
                    cv::FILLED);
    }
  auto px = [&](const cv::Point& p) {
    return cv::Point(p.x * scale + scale / 2, static_cast<int>(rowOf(p.y)) + scale / 2);
  };
  auto draw = [&](const Chains& chains, const cv::Scalar& colour) {
    for (const auto& ch : chains) {
      for (std::size_t i = 1; i < ch.size(); ++i)
        cv::line(img, px(ch[i - 1]), px(ch[i]), colour, std::max(1, scale / 2), cv::LINE_AA);
      for (const auto& p : ch) cv::circle(img, px(p), std::max(1, scale), colour, cv::FILLED);
    }
  };
  draw(r.initial, cv::Scalar(255, 0, 0));       // blue (BGR)
  draw(r.final[layer], cv::Scalar(0, 0, 255));  // red
  const int y = ra.ny * scale + 15;
  cv::putText(img, caption, cv::Point(4, y), cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
  return img;
}

}  // namespace strata::layered_contours
