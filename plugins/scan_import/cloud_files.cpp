#include "cloud_files.h"

#include "input_stream.h"

#include <strata/errors.h>

#include <fnmatch.h>

#include <algorithm>
#include <cctype>
#include <filesystem>

namespace strata::scan_import {

namespace fs = std::filesystem;

const char* cloudFormatName(CloudFormat f) {
  switch (f) {
    case CloudFormat::Xyz:
      return "xyz";
    case CloudFormat::Pcd:
      return "pcd";
    case CloudFormat::Ply:
      return "ply";
  }
  return "xyz";
}

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

/// The extension that names the format, without a compression suffix (".pcd" of "a.pcd.gz").
std::string formatExtension(const fs::path& p) {
  std::string name = lower(p.filename().string());
  for (const char* z : {".gz", ".bz2"}) {
    const std::string zs(z);
    if (name.size() > zs.size() && name.compare(name.size() - zs.size(), zs.size(), zs) == 0) {
      name.resize(name.size() - zs.size());
      break;
    }
  }
  const auto dot = name.rfind('.');
  return dot == std::string::npos ? std::string() : name.substr(dot);
}

bool knownExtension(const fs::path& p) {
  const std::string e = formatExtension(p);
  return e == ".xyz" || e == ".txt" || e == ".dat" || e == ".pts" || e == ".csv" || e == ".pcd" ||
         e == ".ply";
}

}  // namespace

std::vector<std::string> expandCloudInput(const std::string& input) {
  std::error_code ec;
  std::vector<std::string> files;
  const fs::path p(input);
  const std::string last = p.filename().string();
  if (last.find_first_of("*?[") != std::string::npos) {
    const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
    if (!fs::is_directory(dir, ec))
      throw DataError(input, DataError::kNoRecord, "the pattern's folder does not exist");
    for (const auto& e : fs::directory_iterator(dir, ec))
      if (e.is_regular_file(ec) &&
          ::fnmatch(last.c_str(), e.path().filename().string().c_str(), 0) == 0)
        files.push_back(e.path().string());
    if (files.empty()) throw DataError(input, DataError::kNoRecord, "no file matches this pattern");
  } else if (fs::is_directory(p, ec)) {
    for (const auto& e : fs::directory_iterator(p, ec))
      if (e.is_regular_file(ec) && knownExtension(e.path())) files.push_back(e.path().string());
    if (files.empty())
      throw DataError(input, DataError::kNoRecord,
                      "no point file in this folder (expected .xyz .txt .dat .pts .csv .pcd .ply, "
                      "optionally .gz or .bz2)");
  } else if (fs::is_regular_file(p, ec)) {
    files.push_back(input);
  } else {
    throw DataError(input, DataError::kNoRecord, "no such file or folder");
  }
  std::sort(files.begin(), files.end());
  return files;
}

CloudFormat detectCloudFormat(const std::string& path) {
  const std::string e = formatExtension(fs::path(path));
  if (e == ".pcd") return CloudFormat::Pcd;
  if (e == ".ply") return CloudFormat::Ply;
  if (e == ".xyz" || e == ".txt" || e == ".dat" || e == ".pts" || e == ".csv")
    return CloudFormat::Xyz;
  InputStream in(path);
  std::string line;
  for (int i = 0; i < 20 && in.readLine(line); ++i) {
    if (i == 0 && line.rfind("ply", 0) == 0) return CloudFormat::Ply;
    if (line.rfind("# .PCD", 0) == 0 || line.rfind("VERSION", 0) == 0 ||
        line.rfind("FIELDS", 0) == 0)
      return CloudFormat::Pcd;
    if (!line.empty() && line[0] != '#') break;
  }
  return CloudFormat::Xyz;
}

}  // namespace strata::scan_import
