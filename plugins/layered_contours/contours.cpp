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
  if (trajectory.empty())
    throw std::invalid_argument("there is no robot pose (the contours start from the trajectory)");
  std::vector<Point2> viewpoints;  // the acquisition positions
  for (const auto& p : trajectory) viewpoints.push_back(Point2{p.x, p.y});
  res.maps = buildLayerMaps(lrf, voxels, o.layers, viewpoints);
  const Raster& r = res.maps.raster;
  InitialOptions io = o.initial;
  const auto chains = detectInitialSegments(res.maps.freeSpace, r, trajectory, io);
  const cv::Mat freeDistance = freeSpaceDistance(res.maps.freeSpace);
  for (const auto& c : chains) {
    std::vector<cv::Point> px;
    for (const auto& p : c.points) {
      const cv::Point q = toPixel(r, p);
      if (px.empty() || px.back() != q) px.push_back(q);
    }
    for (auto& piece :
         splitAtFreeSpaceGaps(px, freeDistance, io.gapFreeFraction, io.gapClearance / r.cell))
      res.initial.push_back(std::move(piece));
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
  // Only the part of the raster with data (free space, obstacles, contours), plus a margin.
  cv::Mat any = r.maps.lrfFree | r.maps.obstacle[0];
  for (int l = 1; l < kLayers; ++l) any |= r.maps.obstacle[l];
  cv::Rect box = cv::boundingRect(any);
  for (const auto* chains : {&r.initial, &r.final[layer]})
    for (const auto& ch : *chains)
      for (const auto& p : ch) box |= cv::Rect(p.x, p.y, 1, 1);
  const int margin = 10;
  box = cv::Rect(box.x - margin, box.y - margin, box.width + 2 * margin, box.height + 2 * margin) &
        cv::Rect(0, 0, ra.nx, ra.ny);
  if (box.empty()) box = cv::Rect(0, 0, ra.nx, ra.ny);
  char where[96];
  std::snprintf(where, sizeof where, "  x %.2f..%.2f y %.2f..%.2f m", ra.x0 + box.x * ra.cell,
                ra.x0 + (box.x + box.width) * ra.cell, ra.y0 + box.y * ra.cell,
                ra.y0 + (box.y + box.height) * ra.cell);
  const std::string text = caption + where;
  int baseline = 0;
  const cv::Size textSize = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, 0.4, 1, &baseline);
  const int captionRows = 22;
  cv::Mat img(box.height * scale + captionRows, std::max(box.width * scale, textSize.width + 8),
              CV_8UC3, cv::Scalar(255, 255, 255));
  auto px = [&](const cv::Point& p) {  // north up
    return cv::Point((p.x - box.x) * scale + scale / 2,
                     (box.y + box.height - 1 - p.y) * scale + scale / 2);
  };
  for (int iy = box.y; iy < box.y + box.height; ++iy)
    for (int ix = box.x; ix < box.x + box.width; ++ix) {
      cv::Scalar colour;
      if (r.maps.obstacle[layer].at<unsigned char>(iy, ix))
        colour = cv::Scalar(0, 0, 0);
      else if (r.maps.lrfFree.at<unsigned char>(iy, ix))
        colour = cv::Scalar(190, 190, 190);
      else
        continue;
      const cv::Point c = px(cv::Point(ix, iy));
      cv::rectangle(img, cv::Rect(c.x - scale / 2, c.y - scale / 2, scale, scale), colour,
                    cv::FILLED);
    }
  auto draw = [&](const Chains& chains, const cv::Scalar& colour) {
    for (const auto& ch : chains) {
      for (std::size_t i = 1; i < ch.size(); ++i)
        cv::line(img, px(ch[i - 1]), px(ch[i]), colour, std::max(1, scale / 2), cv::LINE_AA);
      for (const auto& p : ch) cv::circle(img, px(p), std::max(1, scale), colour, cv::FILLED);
    }
  };
  draw(r.initial, cv::Scalar(255, 0, 0));       // blue (BGR)
  draw(r.final[layer], cv::Scalar(0, 0, 255));  // red
  cv::putText(img, text, cv::Point(4, box.height * scale + 15), cv::FONT_HERSHEY_SIMPLEX, 0.4,
              cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  return img;
}

}  // namespace strata::layered_contours
