// Every answer the shipped database gives on the development recordings (through the engine's
// Diagnoser, the server's path), compared with the
// answers recorded in tests/data/default_db_answers.tsv: a refactoring, a faster DSP routine or
// a new layer must not change what a user is told. Location, range code, the codes spanned and
// the decision basis must be equal; widths, distance and confidence equal to 1e-6 relative
// (the tolerance absorbs reordered floating-point sums, nothing a user would see).
//
// When deploy/default.db is rebuilt on purpose the recorded answers change with it:
//   BEARINGDX_WRITE_ANSWERS=1 ctest --test-dir build -R AnswersUnchanged
// rewrites the file (review the diff; the first line names the build it was recorded with).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "client/windowing.h"
#include "engine/core/location.h"
#include "engine/io/manifest.h"
#include "engine/io/signal_file.h"
#include "engine/match/diagnoser.h"
#include "engine/match/matcher.h"
#include "engine/store/build.h"
#include "tests/cwru_data.h"
#include "tests/cwru_features.h"  // kCwruWindowS

#ifndef BDX_SOURCE_DIR
#error "BDX_SOURCE_DIR must name the repository root"
#endif

namespace bdx {
namespace {

namespace fs = std::filesystem;

const fs::path kAnswersPath =
    fs::path(BDX_SOURCE_DIR) / "tests" / "data" / "default_db_answers.tsv";
constexpr double kRelativeTolerance = 1e-6;

// One answer, in the order of the file's columns.
struct Answer {
  std::string file, mode, location, codes, basis;
  int window = 0, range_code = 0, overridden = 0;
  double width_mm = 0, width_low_mm = 0, width_high_mm = 0, distance = 0, confidence = 0;
};

std::string FormatAnswer(const Answer& a) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "%s\t%d\t%s\t%s\t%d\t%s\t%.10g\t%.10g\t%.10g\t%.10g\t%.10g\t%s\t%d", a.file.c_str(),
                a.window, a.mode.c_str(), a.location.c_str(), a.range_code, a.codes.c_str(),
                a.width_mm, a.width_low_mm, a.width_high_mm, a.distance, a.confidence,
                a.basis.c_str(), a.overridden);
  return buf;
}

bool ParseAnswer(const std::string& line, Answer* a) {
  std::istringstream in(line);
  std::string window, code, wid, lo, hi, dist, conf, over;
  if (!std::getline(in, a->file, '\t') || !std::getline(in, window, '\t') ||
      !std::getline(in, a->mode, '\t') || !std::getline(in, a->location, '\t') ||
      !std::getline(in, code, '\t') || !std::getline(in, a->codes, '\t') ||
      !std::getline(in, wid, '\t') || !std::getline(in, lo, '\t') || !std::getline(in, hi, '\t') ||
      !std::getline(in, dist, '\t') || !std::getline(in, conf, '\t') ||
      !std::getline(in, a->basis, '\t') || !std::getline(in, over)) {
    return false;
  }
  a->window = std::stoi(window);
  a->range_code = std::stoi(code);
  a->overridden = std::stoi(over);
  a->width_mm = std::stod(wid);
  a->width_low_mm = std::stod(lo);
  a->width_high_mm = std::stod(hi);
  a->distance = std::stod(dist);
  a->confidence = std::stod(conf);
  return true;
}

bool Close(double a, double b) {
  return std::fabs(a - b) <= kRelativeTolerance * std::max({1.0, std::fabs(a), std::fabs(b)});
}

// Everything a user sees of one answer, compared field by field; "" when equal.
std::string Difference(const Answer& want, const Answer& got) {
  std::ostringstream d;
  if (want.file != got.file || want.window != got.window || want.mode != got.mode) {
    d << "answers out of order";
  }
  if (want.location != got.location) d << " location " << want.location << "→" << got.location;
  if (want.range_code != got.range_code) d << " code " << want.range_code << "→" << got.range_code;
  if (want.codes != got.codes) d << " codes spanned " << want.codes << "→" << got.codes;
  if (want.basis != got.basis) d << " basis " << want.basis << "→" << got.basis;
  if (want.overridden != got.overridden) d << " envelope_overridden changed";
  if (!Close(want.width_mm, got.width_mm)) d << " width " << want.width_mm << "→" << got.width_mm;
  if (!Close(want.width_low_mm, got.width_low_mm) ||
      !Close(want.width_high_mm, got.width_high_mm)) {
    d << " width interval changed";
  }
  if (!Close(want.distance, got.distance))
    d << " distance " << want.distance << "→" << got.distance;
  if (!Close(want.confidence, got.confidence)) {
    d << " confidence " << want.confidence << "→" << got.confidence;
  }
  return d.str();
}

TEST(AnswersUnchanged, ShippedDatabaseGivesTheRecordedAnswerOnEveryWindow) {
  BDX_REQUIRE_CWRU();
  std::vector<ManifestEntry> manifest;
  ASSERT_TRUE(ReadManifest(testing::CwruFile("MANIFEST.tsv"), &manifest).ok());

  std::shared_ptr<const Build> build;
  const Status loaded = testing::LoadBuildFromCopy(
      (fs::path(BDX_SOURCE_DIR) / "deploy" / "default.db").string(), &build);
  ASSERT_TRUE(loaded.ok()) << loaded.ToString();
  const Diagnoser diagnoser(std::make_shared<const Matcher>(build));
  FeatureExtractor workspace;

  const std::string header =
      "# " + build->version() + " rows " + std::to_string(build->row_count());
  std::vector<Answer> got;
  for (const ManifestEntry& entry : manifest) {
    Recording rec;
    DiagnoseQuery query;
    ASSERT_TRUE(testing::ReadCwruRecording(entry, &rec, &query.shaft_speed_rpm).ok()) << entry.file;
    query.sample_rate_hz = rec.sample_rate_hz;
    const std::vector<WindowSpan> windows =
        CutWindows(rec.samples_g.size(), rec.sample_rate_hz, testing::kCwruWindowS);
    for (size_t w = 0; w < windows.size(); ++w) {
      // The default mode through the whole chain, the paper mode on the same features.
      Diagnosis by_default, by_paper;
      query.mode = MatchMode::kIndicesAndEnvelope;
      ASSERT_TRUE(diagnoser
                      .Diagnose(rec.samples_g.data() + windows[w].start, windows[w].length, query,
                                &workspace, &by_default)
                      .ok());
      query.mode = MatchMode::kPaper;
      ASSERT_TRUE(diagnoser.Decide(by_default.features, query, &by_paper).ok());
      for (const Diagnosis* d : {&by_default, &by_paper}) {
        const MatchResult& r = d->match;
        Answer a;
        a.file = entry.file;
        a.window = static_cast<int>(w);
        a.mode = d == &by_paper ? "paper" : "default";
        a.location = std::string(LocationToString(r.location));
        a.range_code = r.range_code;
        for (int c : r.codes_spanned) {
          if (!a.codes.empty()) a.codes += ',';
          a.codes += std::to_string(c);
        }
        a.width_mm = r.width_mm;
        a.width_low_mm = r.width_low_mm;
        a.width_high_mm = r.width_high_mm;
        a.distance = r.distance;
        a.confidence = r.confidence;
        a.basis = DecisionBasisToString(r.basis);
        a.overridden = r.envelope_overridden ? 1 : 0;
        got.push_back(a);
      }
    }
  }
  ASSERT_FALSE(got.empty());

  if (const char* w = std::getenv("BEARINGDX_WRITE_ANSWERS"); w && std::string(w) == "1") {
    std::ofstream out(kAnswersPath);
    out << header << "\n";
    for (const Answer& a : got) out << FormatAnswer(a) << "\n";
    ASSERT_TRUE(out.good()) << "cannot write " << kAnswersPath;
    GTEST_SKIP() << "recorded " << got.size() << " answers in " << kAnswersPath;
  }

  std::ifstream in(kAnswersPath);
  ASSERT_TRUE(in.good()) << kAnswersPath << " is missing";
  std::string line;
  std::getline(in, line);
  ASSERT_EQ(line, header) << "the answers were recorded with another build; if deploy/default.db "
                             "was rebuilt on purpose, rerun with BEARINGDX_WRITE_ANSWERS=1";
  std::vector<Answer> want;
  while (std::getline(in, line)) {
    Answer a;
    ASSERT_TRUE(ParseAnswer(line, &a)) << "bad line: " << line;
    want.push_back(a);
  }
  ASSERT_EQ(want.size(), got.size()) << "a different number of windows was answered";
  int changed = 0;
  for (size_t i = 0; i < want.size(); ++i) {
    const std::string d = Difference(want[i], got[i]);
    if (d.empty()) continue;
    if (++changed <= 20) {
      ADD_FAILURE() << want[i].file << " window " << want[i].window << " (" << want[i].mode
                    << "):" << d;
    }
  }
  EXPECT_EQ(changed, 0) << "of " << want.size() << " answers";
  std::printf("%zu answers compared, %d changed\n", want.size(), changed);
}

}  // namespace
}  // namespace bdx
