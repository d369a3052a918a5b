/// @file cloud_files.h
/// Which files a point-cloud source reads, and in which format.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace strata::scan_import {

enum class CloudFormat { Xyz, Pcd, Ply };
const char* cloudFormatName(CloudFormat f);  ///< "xyz", "pcd", "ply"

/// The files named by `input`: a file; a folder (its files with a known extension — .xyz .txt
/// .dat .pts .csv .pcd .ply, optionally .gz/.bz2 — sorted by name); or a pattern with `*`, `?`
/// or `[...]` in its last component (matching files of that folder, sorted by name). Throws
/// DataError when nothing matches.
std::vector<std::string> expandCloudInput(const std::string& input);

/// Format from the name (ignoring a .gz/.bz2 suffix), else from the first bytes (`ply`,
/// a PCD header keyword), else xyz text.
CloudFormat detectCloudFormat(const std::string& path);

}  // namespace strata::scan_import
