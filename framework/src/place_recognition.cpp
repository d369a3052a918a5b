#include <strata/place_recognition.h>

#include <strata/errors.h>
#include <strata/line_reader.h>
#include <strata/params.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <map>
#include <sstream>
#include <stdexcept>

namespace strata {

namespace {
constexpr const char* kScoresHeader =
    "frame,true_x,true_y,true_yaw_deg,candidate,geometry_sad,orientation_deg,texture_sad,"
    "distance_to_truth,candidate_x,candidate_y,texture_mapped_px";

double rate(std::size_t n, std::size_t d) {
  return d ? 100.0 * static_cast<double>(n) / static_cast<double>(d) : 0.0;
}

double textureRank(double v) {
  return std::isfinite(v) ? v : std::numeric_limits<double>::infinity();
}
}  // namespace

std::vector<std::size_t> candidateSubset(std::size_t total, std::size_t count) {
  std::vector<std::size_t> out;
  if (count >= total) {
    for (std::size_t i = 0; i < total; ++i) out.push_back(i);
    return out;
  }
  for (std::size_t i = 0; i < count; ++i)
    out.push_back(static_cast<std::size_t>(std::llround(
        static_cast<double>(i) * static_cast<double>(total) / static_cast<double>(count))));
  return out;
}

std::vector<std::size_t> keptAfterGeometry(const std::vector<CandidateScore>& s,
                                           const std::vector<std::size_t>& subset, std::size_t kept,
                                           double separation) {
  std::vector<std::size_t> idx;
  std::vector<char> in(s.empty() ? 0
                                 : 1 + std::max_element(s.begin(), s.end(),
                                                        [](const auto& a, const auto& b) {
                                                          return a.candidate < b.candidate;
                                                        })
                                           ->candidate,
                       0);
  for (std::size_t c : subset)
    if (c < in.size()) in[c] = 1;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (in[s[i].candidate]) idx.push_back(i);
  std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) {
    if (s[a].geometrySad != s[b].geometrySad) return s[a].geometrySad < s[b].geometrySad;
    return s[a].candidate < s[b].candidate;
  });
  if (separation <= 0) {
    if (idx.size() > kept) idx.resize(kept);
    return idx;
  }
  std::vector<std::size_t> out;
  for (std::size_t i : idx) {
    if (out.size() >= kept) break;
    bool near = false;
    for (std::size_t j : out)
      near = near || std::hypot(s[i].candidateX - s[j].candidateX,
                                s[i].candidateY - s[j].candidateY) < separation;
    if (!near) out.push_back(i);
  }
  return out;
}

std::size_t bestByTexture(const std::vector<CandidateScore>& s,
                          const std::vector<std::size_t>& kept) {
  std::size_t best = kept.front();
  for (std::size_t i : kept) {
    const double a = textureRank(s[i].textureSad), b = textureRank(s[best].textureSad);
    if (a < b || (a == b && s[i].geometrySad < s[best].geometrySad)) best = i;
  }
  return best;
}

std::vector<TableRow> computeTable1(const std::vector<CandidateScore>& scores,
                                    std::size_t totalCandidates,
                                    const std::vector<TableRowSpec>& rows, double correctDistance,
                                    double separation) {
  std::map<std::size_t, std::vector<CandidateScore>> byFrame;
  for (const CandidateScore& c : scores) byFrame[c.frame].push_back(c);
  std::vector<TableRow> out;
  for (const TableRowSpec& spec : rows) {
    TableRow r;
    r.spec = spec;
    r.available = spec.candidates <= totalCandidates && spec.kept >= 1;
    if (r.available) {
      const auto subset = candidateSubset(totalCandidates, spec.candidates);
      for (const auto& [frame, fs] : byFrame) {
        const auto kept = keptAfterGeometry(fs, subset, spec.kept, separation);
        if (kept.empty()) continue;
        ++r.testData;
        bool anyCorrect = false;
        for (std::size_t i : kept)
          anyCorrect = anyCorrect || fs[i].distanceToTruth <= correctDistance;
        if (anyCorrect) ++r.correctGeometry;
        if (fs[kept.front()].distanceToTruth <= correctDistance) ++r.correctGeometryOnly;
        if (fs[bestByTexture(fs, kept)].distanceToTruth <= correctDistance) ++r.correctTexture;
      }
      r.successRate = rate(r.correctTexture, r.testData);
      r.geometryOnlyRate = rate(r.correctGeometryOnly, r.testData);
    }
    out.push_back(r);
  }
  return out;
}

std::vector<TableRowSpec> parseTableRows(const std::string& text) {
  std::vector<TableRowSpec> out;
  for (const std::string& item : parse::labels(text)) {
    const auto slash = item.find('/');
    if (slash == std::string::npos)
      throw std::invalid_argument("row '" + item + "' is not <candidates>/<kept>");
    const auto c = parse::integer(item.substr(0, slash)),
               k = parse::integer(item.substr(slash + 1));
    if (!c || !k || *c < 1 || *k < 1 || *k > *c)
      throw std::invalid_argument("row '" + item +
                                  "': expected two positive integers, kept <= candidates");
    out.push_back({static_cast<std::size_t>(*c), static_cast<std::size_t>(*k)});
  }
  if (out.empty()) throw std::invalid_argument("no rows given");
  return out;
}

double paperSuccessRate(const TableRowSpec& r) {
  if (r.candidates == 50 && r.kept == 5) return 60;
  if (r.candidates == 50 && r.kept == 10) return 74;
  if (r.candidates == 100 && r.kept == 10) return 80;
  if (r.candidates == 100 && r.kept == 20) return 87;
  return -1;
}

std::string table1Markdown(const std::vector<TableRow>& rows, double correctDistance) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(1);
  o << "# Localization results (indoor paper, Table I)\n\n"
    << "A test position is correct when the chosen candidate point lies within " << correctDistance
    << " m of its true position.\n\n"
    << "| test data | candidate points | kept after geometry | correct geometry matching | "
       "correct texture matching | success rate (%) | geometry-only success (%) | paper success "
       "(%) |\n"
    << "|---|---|---|---|---|---|---|---|\n";
  for (const TableRow& r : rows) {
    const double paper = paperSuccessRate(r.spec);
    const std::string p = paper >= 0 ? std::to_string(static_cast<int>(paper)) : "-";
    if (!r.available) {
      o << "| - | " << r.spec.candidates << " | " << r.spec.kept
        << " | not available: the model has fewer candidates | | | | " << p << " |\n";
      continue;
    }
    o << "| " << r.testData << " | " << r.spec.candidates << " | " << r.spec.kept << " | "
      << r.correctGeometry << " | " << r.correctTexture << " | " << r.successRate << " | "
      << r.geometryOnlyRate << " | " << p << " |\n";
  }
  return o.str();
}

std::string table1Csv(const std::vector<TableRow>& rows) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(2);
  o << "test_data,candidates,kept,correct_geometry,correct_texture,success_rate_pct,"
       "geometry_only_success_pct,paper_success_rate_pct\n";
  for (const TableRow& r : rows) {
    if (!r.available) continue;
    o << r.testData << ',' << r.spec.candidates << ',' << r.spec.kept << ',' << r.correctGeometry
      << ',' << r.correctTexture << ',' << r.successRate << ',' << r.geometryOnlyRate << ','
      << paperSuccessRate(r.spec) << "\n";
  }
  return o.str();
}

std::string scoresCsv(const std::vector<CandidateScore>& scores) {
  std::ostringstream o;
  o << kScoresHeader << "\n" << std::setprecision(8);
  const double deg = 180.0 / M_PI;
  for (const CandidateScore& c : scores) {
    o << c.frame << ',' << c.trueX << ',' << c.trueY << ',' << c.trueYaw * deg << ',' << c.candidate
      << ',' << c.geometrySad << ',' << c.orientation * deg << ',';
    if (std::isnan(c.textureSad)) {
    } else if (std::isinf(c.textureSad)) {
      o << "inf";
    } else {
      o << c.textureSad;
    }
    o << ',' << c.distanceToTruth << ',' << c.candidateX << ',' << c.candidateY << ','
      << c.textureMappedPx << "\n";
  }
  return o.str();
}

std::vector<CandidateScore> readScoresCsv(const std::string& path) {
  LineReader reader(path);
  std::string_view line;
  if (!reader.next(line) || std::string(line).rfind(kScoresHeader, 0) != 0)
    throw DataError(path, 1, std::string("expected the header '") + kScoresHeader + "'");
  std::vector<CandidateScore> out;
  const double rad = M_PI / 180.0;
  while (reader.next(line)) {
    std::vector<std::string> f;
    std::string cur;
    for (char ch : line) {
      if (ch == ',') {
        f.push_back(cur);
        cur.clear();
      } else if (ch != '\r') {
        cur.push_back(ch);
      }
    }
    f.push_back(cur);
    if (f.size() == 1 && f[0].empty()) continue;
    const std::size_t rec = reader.lineNumber();
    if (f.size() != 12)
      throw DataError(path, rec, "expected 12 fields, got " + std::to_string(f.size()));
    auto num = [&](std::size_t i) {
      auto v = parse::real(f[i]);
      if (!v)
        throw DataError(path, rec,
                        "field " + std::to_string(i + 1) + ": bad number '" + f[i] + "'");
      return *v;
    };
    auto count = [&](std::size_t i) {
      auto v = parse::integer(f[i]);
      if (!v || *v < 0)
        throw DataError(path, rec, "field " + std::to_string(i + 1) + ": bad count '" + f[i] + "'");
      return static_cast<std::size_t>(*v);
    };
    CandidateScore c;
    c.frame = count(0);
    c.trueX = num(1);
    c.trueY = num(2);
    c.trueYaw = num(3) * rad;
    c.candidate = count(4);
    c.geometrySad = num(5);
    c.orientation = num(6) * rad;
    c.textureSad = f[7].empty() ? std::nan("") : f[7] == "inf" ? HUGE_VAL : num(7);
    c.distanceToTruth = num(8);
    c.candidateX = num(9);
    c.candidateY = num(10);
    c.textureMappedPx = count(11);
    out.push_back(c);
  }
  return out;
}

}  // namespace strata
