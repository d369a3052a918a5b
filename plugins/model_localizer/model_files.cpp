#include "model_files.h"

#include <strata/errors.h>
#include <strata/evaluation.h>
#include <strata/line_reader.h>
#include <strata/outputs.h>
#include <strata/params.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <filesystem>
#include <iomanip>
#include <set>
#include <sstream>

namespace strata::model_localizer {

namespace {

std::vector<std::string> splitCsv(std::string_view line) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      out.push_back(cur);
      cur.clear();
    } else if (c != '\r') {
      cur.push_back(c);
    }
  }
  out.push_back(cur);
  return out;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

}  // namespace

RgbImage readPng(const std::string& path) {
  cv::Mat m = cv::imread(path, cv::IMREAD_COLOR);
  if (m.empty())
    throw DataError(path, DataError::kNoRecord, "cannot read the image (missing or not an image)");
  cv::Mat rgb;
  cv::cvtColor(m, rgb, cv::COLOR_BGR2RGB);
  RgbImage img;
  img.width = rgb.cols;
  img.height = rgb.rows;
  img.rgb.resize(3 * static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height));
  for (int r = 0; r < rgb.rows; ++r)
    std::copy(rgb.ptr<std::uint8_t>(r), rgb.ptr<std::uint8_t>(r) + 3 * rgb.cols, img.at(0, r));
  return img;
}

void writePng(const std::string& path, const RgbImage& image) {
  cv::Mat rgb(image.height, image.width, CV_8UC3, const_cast<std::uint8_t*>(image.rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  writeAtomically(path, [&](const std::string& tmp) {
    if (!cv::imwrite(tmp, bgr)) throw OutputError(path, "cannot write the PNG");
  });
}

std::vector<ModelSegment> readSegments(const std::string& csvPath, bool loadTextures) {
  LineReader reader(csvPath);
  std::string_view line;
  if (!reader.next(line)) throw DataError(csvPath, DataError::kNoRecord, "the file is empty");
  std::string header(line);
  if (!header.empty() && header.back() == '\r') header.pop_back();
  if (trim(header) != kSegmentsHeader)
    throw DataError(
        csvPath, 1,
        std::string("expected the header '") + kSegmentsHeader + "', got '" + header + "'");
  const std::string folder = std::filesystem::path(csvPath).parent_path().string();
  std::vector<ModelSegment> out;
  std::set<int> seen;
  static const char* names[] = {
      "index",        "layer",         "ax", "ay", "bx", "by", "z_min", "z_max", "texture",
      "source_frame", "mapped_area_px"};
  while (reader.next(line)) {
    const std::size_t rec = reader.lineNumber();
    if (trim(std::string(line)).empty()) continue;
    const auto f = splitCsv(line);
    if (f.size() != 11)
      throw DataError(csvPath, rec,
                      "expected 11 comma-separated fields, got " + std::to_string(f.size()));
    auto num = [&](int i) {
      auto v = parse::real(trim(f[static_cast<std::size_t>(i)]));
      if (!v)
        throw DataError(csvPath, rec,
                        std::string("field '") + names[i] + "': expected a finite number, got '" +
                            f[static_cast<std::size_t>(i)] + "'");
      return *v;
    };
    auto integer = [&](int i) {
      auto v = parse::integer(trim(f[static_cast<std::size_t>(i)]));
      if (!v)
        throw DataError(csvPath, rec,
                        std::string("field '") + names[i] + "': expected an integer, got '" +
                            f[static_cast<std::size_t>(i)] + "'");
      return *v;
    };
    ModelSegment s;
    s.index = static_cast<int>(integer(0));
    s.layer = static_cast<int>(integer(1));
    s.ax = num(2);
    s.ay = num(3);
    s.bx = num(4);
    s.by = num(5);
    s.zMin = num(6);
    s.zMax = num(7);
    s.texturePath = trim(f[8]);
    s.sourceFrame = static_cast<int>(integer(9));
    s.mappedAreaPx = num(10);
    if (s.index < 0) throw DataError(csvPath, rec, "field 'index': must be >= 0");
    if (!seen.insert(s.index).second)
      throw DataError(csvPath, rec, "field 'index': duplicate index " + std::to_string(s.index));
    if (s.layer < 0 || s.layer > 3)
      throw DataError(csvPath, rec, "field 'layer': expected 0..3, got " + std::to_string(s.layer));
    if (!(s.zMax > s.zMin))
      throw DataError(csvPath, rec, "fields 'z_min', 'z_max': z_max must exceed z_min");
    if (std::hypot(s.bx - s.ax, s.by - s.ay) < 1e-6)
      throw DataError(csvPath, rec, "fields 'ax'..'by': the segment has zero length");
    if (loadTextures && !s.texturePath.empty()) {
      const std::string p = joinPath(folder, s.texturePath);
      if (!std::filesystem::exists(p))
        throw DataError(csvPath, rec, "field 'texture': file '" + p + "' does not exist");
      s.texture = readPng(p);
      if (s.texture.width != kTextureSize || s.texture.height != kTextureSize)
        throw DataError(p, DataError::kNoRecord,
                        "texture of segment " + std::to_string(s.index) + " (line " +
                            std::to_string(rec) + " of " + csvPath + ") is " +
                            std::to_string(s.texture.width) + " x " +
                            std::to_string(s.texture.height) + ", expected 256 x 256");
    }
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<Candidate> readCandidates(const std::string& tumPath) {
  std::vector<Candidate> out;
  for (const StampedPose& p : loadTum(tumPath)) {
    Candidate c;
    c.time = p.time;
    c.x = p.pose.x();
    c.y = p.pose.y();
    c.yaw = p.pose.yaw();
    out.push_back(c);
  }
  return out;
}

Model loadModel(const std::string& folder, bool loadTextures) {
  Model m;
  m.folder = folder;
  const std::string seg = joinPath(folder, "segments.csv"),
                    cand = joinPath(folder, "candidates.tum");
  if (!std::filesystem::exists(seg))
    throw DataError(seg, DataError::kNoRecord, "the model has no segments.csv");
  if (!std::filesystem::exists(cand))
    throw DataError(cand, DataError::kNoRecord, "the model has no candidates.tum");
  m.segments = readSegments(seg, loadTextures);
  m.candidates = readCandidates(cand);
  return m;
}

void writeModel(const std::string& folder, const Model& model) {
  std::filesystem::create_directories(joinPath(folder, "textures"));
  std::ostringstream csv;
  csv << kSegmentsHeader << "\n" << std::setprecision(9);
  for (const ModelSegment& s : model.segments) {
    std::string tex = s.texturePath;
    if (tex.empty() && !s.texture.empty()) tex = "textures/seg_" + std::to_string(s.index) + ".png";
    if (!s.texture.empty()) writePng(joinPath(folder, tex), s.texture);
    csv << s.index << ',' << s.layer << ',' << s.ax << ',' << s.ay << ',' << s.bx << ',' << s.by
        << ',' << s.zMin << ',' << s.zMax << ',' << tex << ',' << s.sourceFrame << ','
        << s.mappedAreaPx << "\n";
  }
  writeTextFile(joinPath(folder, "segments.csv"), csv.str());
  std::vector<StampedPose> poses;
  for (const Candidate& c : model.candidates)
    poses.push_back({c.time, mrpt::poses::CPose3D(c.x, c.y, 0, c.yaw, 0, 0)});
  saveTum(joinPath(folder, "candidates.tum"), poses);
}

}  // namespace strata::model_localizer
