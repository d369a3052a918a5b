/// @file place_recognition.h
/// Two-stage place recognition scored like the indoor paper's Table I: every test frame has a
/// score per candidate point from a first stage (geometry) and a second one (texture); a row
/// keeps the best `kept` of `candidates` by the first and picks the best of those by the second,
/// and is correct when that candidate lies within a distance of the true position. Computed from
/// the per-candidate scores of one run (`localization_scores.csv`, written by model_localizer),
/// so every row comes from the same run; `strata evaluate --run DIR --localization-table` and
/// the localizer itself both use it.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace strata {

/// One line of localization_scores.csv: one candidate scored against one test frame.
struct CandidateScore {
  std::size_t frame = 0;
  double trueX = 0, trueY = 0, trueYaw = 0;  ///< ground truth (m, rad)
  std::size_t candidate = 0;                 ///< index into candidates.tum
  double candidateX = 0, candidateY = 0;     ///< m
  double geometrySad = 0;                    ///< m (geometry_matching.h)
  double orientation =
      0;  ///< rad: the orientation hypothesis the texture matched best (else the geometry's)
  /// Mean absolute grey-level difference over the mapped region (texture_matching.h); NaN when
  /// not computed (the candidate was kept in no evaluated row), +inf when too little was mapped.
  double textureSad = 0;
  std::size_t textureMappedPx = 0;
  double distanceToTruth = 0;  ///< m, candidate position to the frame's true position
};

/// A row of Table I: `candidates` initial candidate points (every n-th of all), `kept` after
/// the geometry matching.
struct TableRowSpec {
  std::size_t candidates = 0, kept = 0;
};

struct TableRow {
  TableRowSpec spec;
  std::size_t testData = 0;             ///< frames with ground truth
  std::size_t correctGeometry = 0;      ///< a correct candidate among the kept ones (column 4)
  std::size_t correctTexture = 0;       ///< the best by texture is correct (column 5)
  std::size_t correctGeometryOnly = 0;  ///< the best by geometry alone is correct
  double successRate = 0;               ///< % = correctTexture / testData (column 6)
  double geometryOnlyRate = 0;          ///< % = correctGeometryOnly / testData
  bool available = true;                ///< false when the run has fewer candidates than the row
};

/// Indices of `count` of `total` candidates: all when count >= total, else every n-th:
/// index round(i * total / count) for i = 0..count-1 (n = total / count when it divides).
std::vector<std::size_t> candidateSubset(std::size_t total, std::size_t count);

/// Per frame, the scores of the subset ranked by geometry SAD (ascending, ties by index).
/// Returns the indices (into `frameScores`) of the best `kept`.
/// With `separation` > 0 (m) a candidate within that distance of an already kept one is passed
/// over (non-maximum suppression; 0 = the paper's plain best k).
std::vector<std::size_t> keptAfterGeometry(const std::vector<CandidateScore>& frameScores,
                                           const std::vector<std::size_t>& subset, std::size_t kept,
                                           double separation = 0);

/// Of the kept scores, the index of the best by texture SAD (NaN / inf rank last, ties by
/// geometry SAD), or the best by geometry when none has a texture score.
std::size_t bestByTexture(const std::vector<CandidateScore>& frameScores,
                          const std::vector<std::size_t>& kept);

/// Table I (indoor paper Sec. VII) from the scores of every candidate of every test frame.
/// A test position is correct when the chosen candidate lies within `correctDistance` metres of
/// its true position (paper: 1.5 m). `totalCandidates` = number of candidate points of the run.
std::vector<TableRow> computeTable1(const std::vector<CandidateScore>& scores,
                                    std::size_t totalCandidates,
                                    const std::vector<TableRowSpec>& rows,
                                    double correctDistance = 1.5, double separation = 0);

/// "50/5, 50/10, 100/10, 100/20" -> rows; std::invalid_argument with the reason otherwise.
std::vector<TableRowSpec> parseTableRows(const std::string& text);

/// The paper's figures (Table I) for a row, or a negative rate when the paper has no such row.
double paperSuccessRate(const TableRowSpec& row);

std::string table1Markdown(const std::vector<TableRow>& rows, double correctDistance);
std::string table1Csv(const std::vector<TableRow>& rows);

/// localization_scores.csv: header + one line per CandidateScore (angles in degrees).
std::string scoresCsv(const std::vector<CandidateScore>& scores);
/// Read it back (strata::DataError naming the file and line on a malformed line).
std::vector<CandidateScore> readScoresCsv(const std::string& path);

}  // namespace strata
