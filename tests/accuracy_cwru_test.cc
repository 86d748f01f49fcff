// Diagnosis accuracy of the shipped default database on the real CWRU recordings (DESIGN §4),
// measured in-process: deploy/default.db (engine/store Build + engine/match Matcher) against every
// file of the manifest, cut into 1-s non-overlapping windows, through the engine Diagnoser
// (features, then the matcher) in both modes. Aggregation is client/evaluation.h, the same code as
// `diagctl evaluate`.
//
// Printed per mode: per-class location accuracy (window and file-majority), range-code
// accuracy and mean absolute width error among correctly located fault windows, healthy
// false-alarm rate, the confusion matrix, the same split by motor load (0 hp / 1 hp), the
// envelope line ratios per class (the evidence the method sees), and issue 12's targets beside
// the figures reached.
//
// The assertions are a regression guard: the levels the shipped database reached when it was
// generated, less a small margin. They are not targets; regenerate the database and re-measure
// before raising or lowering them.
//
// BEARINGDX_ACCURACY_DB=PATH evaluates another database file instead (experiments); the guard
// is then reported but not asserted.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "client/evaluation.h"
#include "engine/dsp/features.h"
#include "engine/io/manifest.h"
#include "engine/match/diagnoser.h"
#include "engine/store/build.h"
#include "tests/cwru_data.h"
#include "tests/cwru_features.h"

#ifndef BDX_SOURCE_DIR
#error "BDX_SOURCE_DIR must name the repository root"
#endif

namespace bdx {
namespace {

namespace fs = std::filesystem;

using testing::FileFeatures;
using testing::WindowFeatures;

const char* ClassName(Location l) {
  switch (l) {
    case Location::kNone:
      return "normal";
    case Location::kInnerRace:
      return "inner";
    case Location::kOuterRace:
      return "outer";
    case Location::kBall:
      return "ball";
    default:
      return "?";
  }
}

// Evaluates one mode; `load_hp` < 0 takes every file, else only files at that load.
Evaluation Evaluate(const Diagnoser& diagnoser, const std::vector<FileFeatures>& files,
                    MatchMode mode, double load_hp) {
  Evaluation ev;
  for (const FileFeatures& f : files) {
    if (load_hp >= 0 && f.entry.load_hp != load_hp) continue;
    int truth_code = 0;
    if (f.entry.location != Location::kNone) {
      RangeCode rc;
      const Status s = diagnoser.build().range_table().CodeForWidth(f.entry.width_mm, &rc);
      EXPECT_TRUE(s.ok()) << s.ToString();
      truth_code = rc.code;
    }
    std::vector<WindowOutcome> outcomes;
    int64_t failed = f.failed;
    for (const WindowFeatures& w : f.windows) {
      DiagnoseQuery q;
      q.shaft_speed_rpm = w.rpm;
      q.mode = mode;
      Diagnosis d;
      const Status s = diagnoser.Decide(w.features, q, &d);
      const MatchResult& r = d.match;
      EXPECT_TRUE(s.ok()) << s.ToString();
      if (!s.ok()) {
        ++failed;
        continue;
      }
      outcomes.push_back({r.location, r.range_code, r.width_mm, r.width_low_mm, r.width_high_mm,
                          r.size_determined(), r.outer_angle_deg,
                          CarriesClearLine(w.features.envelope.bpfo, w.features.envelope.bpfi,
                                           w.features.envelope.bsf2),
                          r.envelope_overridden, r.fit_ratio});
    }
    double angle_deg = std::nan("");
    if (f.entry.location == Location::kOuterRace && !f.entry.outer_position.empty()) {
      EXPECT_TRUE(OuterPositionAngleDeg(f.entry.outer_position, &angle_deg).ok());
    }
    ev.AddFile(f.entry.file, f.entry.location, f.entry.width_mm, truth_code, outcomes, failed,
               angle_deg);
  }
  return ev;
}

// Geometric mean of the envelope line ratios per class: what the envelope evidence shows.
void PrintEnvelopeEvidence(const std::vector<FileFeatures>& files) {
  struct Sum {
    double bpfo = 0, bpfi = 0, side = 0, bsf2 = 0;
    int n = 0;
  };
  std::map<int, Sum> by_class;
  for (const FileFeatures& f : files) {
    Sum& s = by_class[static_cast<int>(f.entry.location)];
    for (const WindowFeatures& w : f.windows) {
      const EnvelopeEvidence& e = w.features.envelope;
      s.bpfo += std::log(std::max(e.bpfo, 1e-3));
      s.bpfi += std::log(std::max(e.bpfi, 1e-3));
      s.side += std::log(std::max(e.bpfi_sidebands, 1e-3));
      s.bsf2 += std::log(std::max(e.bsf2, 1e-3));
      ++s.n;
    }
  }
  std::printf(
      "envelope line ratios (geometric mean over windows): class BPFO BPFI BPFI±fr 2xBSF\n");
  for (const auto& [loc, s] : by_class) {
    if (s.n == 0) continue;
    std::printf("  %-6s %7.2f %7.2f %7.2f %7.2f  (%d windows)\n",
                ClassName(static_cast<Location>(loc)), std::exp(s.bpfo / s.n),
                std::exp(s.bpfi / s.n), std::exp(s.side / s.n), std::exp(s.bsf2 / s.n), s.n);
  }
}

// Median of the six indices per class for the recordings and per location for the build's
// rows: how far the simulated signatures sit from the measured ones (the fidelity gap).
void PrintIndexComparison(const std::vector<FileFeatures>& files, const Build& build) {
  auto median = [](std::vector<double> v) {
    if (v.empty()) return std::nan("");
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  std::printf("median indices: impulse margin meanfreq skew kurt rmsratio\n");
  for (Location l :
       {Location::kNone, Location::kInnerRace, Location::kOuterRace, Location::kBall}) {
    std::array<std::vector<double>, Indices::kCount> rec, sim;
    for (const FileFeatures& f : files) {
      if (f.entry.location != l) continue;
      for (const WindowFeatures& w : f.windows) {
        const auto a = w.features.indices.AsArray();
        for (int k = 0; k < Indices::kCount; ++k) rec[k].push_back(a[k]);
      }
    }
    for (const ConditionRows& c : build.conditions()) {
      for (size_t i = 0; i < c.size(); ++i) {
        if (c.location[i] != l) continue;
        for (int k = 0; k < Indices::kCount; ++k) sim[k].push_back(c.row(i)[k]);
      }
    }
    for (int which = 0; which < 2; ++which) {
      std::printf("  %-6s %-10s", ClassName(l), which == 0 ? "recorded" : "simulated");
      for (int k = 0; k < Indices::kCount; ++k)
        std::printf(" %8.3f", median(which == 0 ? rec[k] : sim[k]));
      std::printf("\n");
    }
  }
}

const char* ModeName(MatchMode m) {
  return m == MatchMode::kPaper ? "paper (6 indices)" : "indices+envelope (12 features)";
}

// Issue 12's targets beside the figures reached: reported, never asserted (the guards below
// hold the level reached; the targets say where the model has to get to).
void PrintTargets(MatchMode mode, const Evaluation& e) {
  auto line = [](const std::string& what, double value, bool at_least, double target) {
    const bool met = std::isfinite(value) && (at_least ? value >= target : value <= target);
    std::printf("  %-58s %6.1f %%  (target %s %5.1f %%)  %s\n", what.c_str(), 100 * value,
                at_least ? ">=" : "<=", 100 * target, met ? "met" : "MISSED");
  };
  const Location faults[] = {Location::kInnerRace, Location::kOuterRace, Location::kBall};
  std::printf("issue 12 targets, %s:\n", ModeName(mode));
  if (mode == MatchMode::kPaper) {
    const double target[] = {0.90, 0.60, 0.50};
    for (int i = 0; i < 3; ++i)
      line(std::string(ClassName(faults[i])) + " windows located", e.WindowAccuracy(faults[i]),
           true, target[i]);
    line("healthy windows answered none (false-alarm rate)", e.HealthyFalseAlarmRate(), false, 0);
    return;
  }
  // The plain envelope rule on the same windows (../shared/tools/envelope-peer MANIFEST.tsv
  // DATADIR: band-pass 2–5.5 kHz, Hilbert envelope, strongest line over its local median, none
  // below 4), and the location before issue 12 (inner 100 %, outer 65 %, ball 53.3 %).
  const double peer[] = {1.0, 0.683, 0.117}, before[] = {1.0, 0.65, 0.533};
  for (int i = 0; i < 3; ++i) {
    const double need = std::max(peer[i], before[i]);
    line(std::string(ClassName(faults[i])) + " windows located (>= before, >= envelope peer)",
         e.WindowAccuracy(faults[i]), true, need);
  }
  line("healthy false-alarm rate", e.HealthyFalseAlarmRate(), false, 0);
  line("indices and envelope agree on windows with a clear line", e.ClearLineAgreement(), true,
       0.90);
  line("range code exact, located fault windows", e.RangeCodeAccuracy(), true, 0.50);
  line("width interval holds the truth, located fault windows", e.WidthIntervalCoverage(), true,
       0.80);
  // Per file (the median of its located windows): 2 of 3 sizes per class, here 2 loads each.
  for (Location l : faults) {
    const ClassStats& c = e.stats()[static_cast<size_t>(LocationIndex(l))];
    line(std::string(ClassName(l)) + " files whose median code is right (of " +
             std::to_string(c.files) + ")",
         c.files ? static_cast<double>(c.size_files_code_correct) / c.files : std::nan(""), true,
         2.0 / 3);
  }
}

// Levels the shipped database reached (see the file comment), as fractions / mm.
struct Guard {
  double overall_window_accuracy;   // at least
  double inner_window_accuracy;     // at least
  double outer_window_accuracy;     // at least
  double range_code_accuracy;       // at least
  double mean_width_error_mm;       // at most
  double ball_window_accuracy;      // at least
  double healthy_false_alarm_rate;  // at most
  // At least; indices and envelope agree on windows with a clear line. Only the envelope mode
  // arbitrates (paper mode never disagrees), so NaN there: not guarded.
  double clear_line_agreement = std::nan("");
  // At least: the true width inside the answer's width interval (located fault windows).
  double width_interval_coverage = 0;
  // At most: the median fit ratio of the located fault windows (matcher.h step 4d), how far
  // the recordings lie from the model's own scatter. No window lies within it today (the
  // within-model rate is 0), so the ratio, not that rate, is what a change can move.
  double median_fit_ratio = 0;
};

class AccuracyCwru : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!testing::CwruAvailable()) return;
    std::vector<ManifestEntry> manifest;
    const Status ms = ReadManifest(testing::CwruFile("MANIFEST.tsv"), &manifest);
    ASSERT_TRUE(ms.ok()) << ms.ToString();
    files_ = new std::vector<FileFeatures>(testing::ExtractAll(manifest));
  }
  static void TearDownTestSuite() {
    delete files_;
    files_ = nullptr;
  }

  void SetUp() override {
    BDX_REQUIRE_CWRU();
    ASSERT_NE(files_, nullptr);
    const char* env = std::getenv("BEARINGDX_ACCURACY_DB");
    custom_db_ = env && *env;
    const fs::path source =
        custom_db_ ? fs::path(env) : fs::path(BDX_SOURCE_DIR) / "deploy" / "default.db";
    ASSERT_TRUE(fs::exists(source)) << source << " is missing";
    std::shared_ptr<const Build> build;
    const Status bs = testing::LoadBuildFromCopy(source.string(), &build);
    ASSERT_TRUE(bs.ok()) << bs.ToString();
    std::printf("database %s: build %s, %zu rows, %zu conditions\n", source.c_str(),
                build->version().c_str(), build->row_count(), build->conditions().size());
    diagnoser_ = std::make_unique<Diagnoser>(std::make_shared<const Matcher>(build));
  }
  void TearDown() override { diagnoser_.reset(); }

  void Check(MatchMode mode, const Guard& guard) {
    const Evaluation all = Evaluate(*diagnoser_, *files_, mode, -1);
    std::printf("==== %s, all files ====\n%s\n", ModeName(mode), all.ToText().c_str());
    for (double hp : {0.0, 1.0}) {
      const Evaluation part = Evaluate(*diagnoser_, *files_, mode, hp);
      std::printf(
          "---- %s, %g hp fault files only: overall %.1f%%, inner %.1f%%, outer %.1f%%, "
          "ball %.1f%%, code %.1f%%, width err %.3f mm\n",
          ModeName(mode), hp, 100 * part.OverallWindowAccuracy(),
          100 * part.WindowAccuracy(Location::kInnerRace),
          100 * part.WindowAccuracy(Location::kOuterRace),
          100 * part.WindowAccuracy(Location::kBall), 100 * part.RangeCodeAccuracy(),
          part.MeanWidthErrorMm());
    }
    PrintTargets(mode, all);
    RecordProperty("overall_window_accuracy", std::to_string(all.OverallWindowAccuracy()));
    EXPECT_EQ(all.FailedWindows(), 0);
    if (custom_db_) {
      std::printf("(BEARINGDX_ACCURACY_DB set: regression guard not asserted)\n");
      return;
    }
    // A NaN (no window of a class) fails: it is no evidence of accuracy.
    auto at_least = [](const char* what, double v, double floor) {
      EXPECT_TRUE(std::isfinite(v)) << what << " is " << v;
      EXPECT_GE(v, floor) << what;
    };
    auto at_most = [](const char* what, double v, double ceiling) {
      EXPECT_TRUE(std::isfinite(v)) << what << " is " << v;
      EXPECT_LE(v, ceiling) << what;
    };
    at_least("overall window accuracy", all.OverallWindowAccuracy(), guard.overall_window_accuracy);
    at_least("inner window accuracy", all.WindowAccuracy(Location::kInnerRace),
             guard.inner_window_accuracy);
    at_least("outer window accuracy", all.WindowAccuracy(Location::kOuterRace),
             guard.outer_window_accuracy);
    at_least("ball window accuracy", all.WindowAccuracy(Location::kBall),
             guard.ball_window_accuracy);
    if (guard.range_code_accuracy > 0) {
      at_least("range-code accuracy", all.RangeCodeAccuracy(), guard.range_code_accuracy);
    } else {
      // A floor of 0 cannot fail: the database reaches no exact range code on these
      // recordings today (the report above shows it). No guard rather than a vacuous one; the
      // width error below still guards the size.
      std::printf("(range-code accuracy %.1f %%: not guarded, the level reached is 0)\n",
                  100 * all.RangeCodeAccuracy());
    }
    at_most("mean width error, mm", all.MeanWidthErrorMm(), guard.mean_width_error_mm);
    at_least("width interval coverage", all.WidthIntervalCoverage(), guard.width_interval_coverage);
    at_most("median fit ratio", all.MedianFitRatio(), guard.median_fit_ratio);
    if (!std::isnan(guard.clear_line_agreement)) {
      at_least("indices/envelope agreement on clear lines", all.ClearLineAgreement(),
               guard.clear_line_agreement);
    }
    if (guard.healthy_false_alarm_rate < 1) {
      at_most("healthy false-alarm rate", all.HealthyFalseAlarmRate(),
              guard.healthy_false_alarm_rate);
    } else {
      // A ceiling of 100 % cannot fail; this mode answers every healthy window as a fault
      // today, which the report above shows. No guard rather than one that cannot fail.
      std::printf("(healthy false-alarm rate %.0f %%: not guarded in this mode)\n",
                  100 * all.HealthyFalseAlarmRate());
    }
  }

  static std::vector<FileFeatures>* files_;
  bool custom_db_ = false;
  std::unique_ptr<Diagnoser> diagnoser_;
};

std::vector<FileFeatures>* AccuracyCwru::files_ = nullptr;

TEST_F(AccuracyCwru, EnvelopeModeHoldsMeasuredAccuracy) {
  PrintEnvelopeEvidence(*files_);
  PrintIndexComparison(*files_, diagnoser_->build());
  // Measured with deploy/default.db 6205-2RS-paper-grid-9 (bdx_sim/0.2, widths 0.001–2 mm,
  // outer pits at 6:00, 3:00 and 12:00; calibration v4: v3's converged path and coloured
  // background, 1.5 % a-priori cage slip and 0.5 um clearance fitted on the healthy record, and
  // the pit as a hole under the contact ellipse; the envelope's band kept under fs / 2.56; the
  // AR order by the one-standard-error rule, ar.h): overall 73.6 %, inner 100 %, outer 66.7 %,
  // ball 53.3 %, healthy false alarms 0 % (all as grid-8 and grid-7), range code 3.0 % (grid-8
  // 3.0 %, grid-7 2.3 %), width error 0.491 mm (grid-8 0.496, grid-7 0.403: some 6:00 pits are
  // answered at another position, where a pit of that look is wider).
  // Margin ≈ 3 windows per class (the pipeline is deterministic; the margin absorbs
  // floating-point differences across machines). Indices and envelope agree on 97.4 % of the
  // 114 windows with a clear line (grid-8: 97.4 % of 116, grid-7: 93.1 %; issue 12's target:
  // 90 %): the disagreements are ball-fault windows whose envelope shows a BPFO or BPFI line,
  // and the floor is that level less ~3 windows. The width interval holds the true width in
  // 94.7 % of the 132 located fault windows (grid-8 97.7 %, grid-7 79.5 %; target 80 %): its
  // rows span every outer position, and the 2x distance factor is chosen on mismatched
  // simulated models (tests/sizing_simulated_test.cc). The located fault windows lie a median
  // 3.10x the model's own scatter from their nearest signature (inner 3.23, outer 2.54, ball
  // 3.67; grid-8 3.01, grid-7 3.50), none within it, so no size is determined; the ceiling is
  // that level plus 10 %.
  Check(MatchMode::kIndicesAndEnvelope,
        Guard{0.69, 0.95, 0.61, 0.015, 0.53, 0.48, 0.0, 0.94, 0.92, 3.4});
}

TEST_F(AccuracyCwru, PaperModeHoldsMeasuredAccuracy) {
  // Measured (grid-9): overall 21.4 %, inner 6.7 %, outer 45.0 %, ball 13.3 %, code 15.4 %,
  // width error 0.287 mm, and both healthy windows are answered outer: the rows of small pits
  // away from the load centre (3:00, 12:00) carry little load, look nearly healthy and are
  // the nearest signature of the healthy record and of many weak fault windows (inner and ball
  // windows answered outer). grid-8 (the AR order by the plain maximum): 18.7 %, 6.7 %, 35.0 %,
  // 15.0 %, code 8.8 %, 0.298 mm. grid-7, outer pits at 6:00 only: 29.1 %, 15.0 %, 28.3 %,
  // 43.3 %, code 9.6 %, 0.320 mm, one healthy window answered healthy (grid-5: 24.7 %, 11.7 %,
  // 35.0 %, 26.7 %, 0 %, 0.388 mm; grid-4: 29.1 %, 20.0 %, 26.7 %, 41.7 %, 0 %, 0.444 mm, both
  // healthy windows false alarms). Width interval coverage 46.2 % of the located fault windows
  // (grid-8 47.1 %, grid-7 30.8 %). Median fit ratio 3.56 (inner 1.81, outer 2.72, ball 6.72;
  // grid-8 2.48, grid-7 6.20). The false-alarm rate is reported, not guarded (a ceiling of
  // 100 % cannot fail).
  Check(MatchMode::kPaper, Guard{0.18, 0.03, 0.40, 0.07, 0.34, 0.08, 1.0, std::nan(""), 0.42, 3.9});
}

}  // namespace
}  // namespace bdx
