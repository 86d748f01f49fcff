// Sizing on held-out simulated windows: records the shipped database (deploy/default.db) has
// never seen (new noise seeds, an off-grid speed, widths between its grid points, outer pits at
// every position the build simulates) are made with
// the same calibrated simulator and diagnosed in-process. This separates the estimator from
// the model: where the model is right, does the matcher find location, width and range code?
// (On the CWRU recordings it does not size; README, "What it can and cannot see".)
// Then the same with simulators that differ from the database's (load, clearance, damping,
// path, slip, background level within their a-priori ranges): a real machine is never the
// model, and the width interval has to hold the truth there too.
// BEARINGDX_SIZING_DB=PATH measures another database file instead (experiments: another grid
// or calibration); the floors are the shipped build's and may then fail.
#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "engine/dsp/features.h"
#include "engine/dsp/stats.h"
#include "engine/match/matcher.h"
#include "engine/sim/calibration_json.h"
#include "engine/sim/simulate.h"
#include "engine/store/build.h"
#include "engine/store/database.h"

#ifndef BDX_SOURCE_DIR
#error "BDX_SOURCE_DIR must name the repository root"
#endif

namespace bdx {
namespace {

namespace fs = std::filesystem;

// A number of the build's spec JSON.
double SpecNumber(const std::string& spec_json, const std::string& key) {
  google::protobuf::Struct root;
  EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(spec_json, &root).ok());
  auto it = root.fields().find(key);
  EXPECT_NE(it, root.fields().end()) << key;
  return it == root.fields().end() ? NAN : it->second.number_value();
}

struct SizingFigures {
  int windows = 0;
  int located = 0;                  // location right
  int code_right = 0;               // among located
  int inside = 0;                   // truth within [width_low_mm, width_high_mm], among located
  double abs_error_mm = 0;          // sum over located
  int one_code = 0;                 // among located: the interval within one range code
  int one_code_right = 0;           // and that code right
  int determined = 0;               // among located: size_determined() (and within the model)
  int determined_right = 0;         // and that code right
  int within_model = 0;             // among located: fit_ratio ≤ 1 (matcher.h step 4d)
  int within_model_code_right = 0;  // and the code right
  int within_model_inside = 0;      // and the truth inside the interval
  std::vector<double> interval_mm;  // width_high − width_low of each located window, mm
  int outer_windows = 0;            // outer windows (every position)
  int outer_located = 0;            // located outer windows
  int outer_placed = 0;             // and their pit's position right
};

// A simulator other than the database's: a change of its calibrated options and of the
// background's RMS. The identity is the database's own model.
struct ModelVariant {
  const char* name = "the database's model";
  std::function<void(SimulatorOptions*)> change = [](SimulatorOptions*) {};
  double noise_factor = 1;
};

// Wilson's lower 95 % bound of a proportion k / n (n > 0).
double WilsonLowerBound(int k, int n) {
  const double z = 1.96, p = static_cast<double>(k) / n, z2n = z * z / n;
  return (p + 0.5 * z2n - z * std::sqrt(p * (1 - p) / n + 0.25 * z2n / n)) / (1 + z2n);
}

// One line of figures, for the tests' printed tables.
void PrintFigures(const std::string& label, const SizingFigures& s) {
  std::printf(
      "%s: %d windows, located %.1f %%, range code %.1f %%, mean |width error| %.4f mm, truth "
      "inside [low, high] %.1f %% (lower 95 %% bound %.1f %%; median interval %.3f mm), "
      "interval in one code %.1f %% (its code right %.1f %%), within the model's scatter %.1f "
      "%% (code right %.1f %% within, %.1f %% outside), size determined %.1f %% (its code right "
      "%.1f %%), outer windows located %d of %d, their position right %.1f %%\n",
      label.c_str(), s.windows, 100.0 * s.located / s.windows, 100.0 * s.code_right / s.located,
      s.abs_error_mm / s.located, 100.0 * s.inside / s.located,
      100.0 * WilsonLowerBound(s.inside, s.located), FiniteMedian(s.interval_mm),
      100.0 * s.one_code / s.located, s.one_code > 0 ? 100.0 * s.one_code_right / s.one_code : NAN,
      100.0 * s.within_model / s.located,
      s.within_model > 0 ? 100.0 * s.within_model_code_right / s.within_model : NAN,
      s.located > s.within_model
          ? 100.0 * (s.code_right - s.within_model_code_right) / (s.located - s.within_model)
          : NAN,
      100.0 * s.determined / s.located,
      s.determined > 0 ? 100.0 * s.determined_right / s.determined : NAN, s.outer_located,
      s.outer_windows, s.outer_located > 0 ? 100.0 * s.outer_placed / s.outer_located : NAN);
}

class SizingSimulated : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const fs::path dir = fs::temp_directory_path() / ("bdx-sizing-" + std::to_string(getpid()));
    fs::create_directories(dir);
    const fs::path copy = dir / "default.db";
    const char* env = std::getenv("BEARINGDX_SIZING_DB");
    const fs::path source = env != nullptr && *env != '\0'
                                ? fs::path(env)
                                : fs::path(BDX_SOURCE_DIR) / "deploy" / "default.db";
    std::printf("database %s\n", source.string().c_str());
    fs::copy_file(source, copy, fs::copy_options::overwrite_existing);
    std::unique_ptr<Database> db;
    ASSERT_TRUE(Database::Open(copy.string(), DatabaseOptions(), &db).ok());
    std::shared_ptr<const Build> build;
    ASSERT_TRUE(Build::LoadActive(db.get(), "6205-2RS", &build).ok());
    build_ = new std::shared_ptr<const Build>(build);
    db.reset();
    fs::remove_all(dir);
  }
  static void TearDownTestSuite() {
    delete build_;
    build_ = nullptr;
  }

  // Simulates the held-out set once (the variant's simulator, these speeds and widths, every
  // fault location) and diagnoses it with each matcher; adds to `out` (one per matcher).
  static void Run(const std::vector<const Matcher*>& matchers, const std::vector<double>& speeds,
                  const std::vector<double>& widths, const ModelVariant& variant,
                  std::vector<SizingFigures>* out) {
    const Build& b = **build_;
    SimulatorOptions sim;
    bool found = false;
    EXPECT_TRUE(SimulatorOptionsFromCalibration(b.info().calibration_json, &sim, &found).ok());
    EXPECT_TRUE(found) << "the shipped build should be calibrated";
    variant.change(&sim);
    const double noise_g = SpecNumber(b.info().spec_json, "noise_g_rms");
    const double depth_mm = SpecNumber(b.info().spec_json, "depth_mm");
    const double fs_hz = SpecNumber(b.info().spec_json, "sample_rate_hz");
    std::vector<double> noise_ar;  // the calibration's coloured background, as the rows got it
    EXPECT_TRUE(CalibrationBackgroundForRate(b.info().calibration_json, fs_hz, &noise_ar).ok());
    FeatureExtractor extractor;
    out->resize(matchers.size());
    // Not a row seed of the build (those are SplitMix hashes); another for each variant.
    uint64_t seed = 0xB0A7'1000'0001 + 0x1'0000 * static_cast<uint64_t>(out->front().windows);
    // Outer pits at every position the build simulates (6:00 alone for a build without them).
    std::vector<double> positions_deg = b.OuterPositionsDeg();
    if (positions_deg.empty()) positions_deg.push_back(0);
    for (double rpm : speeds) {
      for (Location loc : {Location::kInnerRace, Location::kOuterRace, Location::kBall}) {
        for (double w : widths) {
          for (double angle_deg :
               loc == Location::kOuterRace ? positions_deg : std::vector<double>{0}) {
            SimulationRequest r;
            r.bearing = b.bearing();
            r.shaft_speed_rpm = rpm;
            r.duration_s = 1;
            r.sample_rate_hz = fs_hz;
            r.noise_g_rms = noise_g * variant.noise_factor;
            r.noise_ar = noise_ar;
            r.seed = seed++;
            DefectSpec pit;
            pit.location = loc;
            pit.width_mm = w;
            pit.depth_mm = depth_mm;
            pit.angle_deg = angle_deg;
            r.defects.push_back(pit);
            std::vector<double> y;
            EXPECT_TRUE(SimulateAcceleration(r, sim, &y).ok());
            Features f;
            EXPECT_TRUE(extractor.Extract(y.data(), y.size(), fs_hz, rpm, b.bearing(), &f).ok());
            RangeCode truth;
            EXPECT_TRUE(b.range_table().CodeForWidth(w, &truth).ok());
            for (size_t i = 0; i < matchers.size(); ++i) {
              MatchResult m;
              EXPECT_TRUE(
                  matchers[i]->Match(f, {rpm, NAN, MatchMode::kIndicesAndEnvelope}, &m).ok());
              SizingFigures& s = (*out)[i];
              ++s.windows;
              s.outer_windows += loc == Location::kOuterRace;
              if (m.location != loc) continue;
              ++s.located;
              s.code_right += m.range_code == truth.code;
              s.inside += w >= m.width_low_mm && w <= m.width_high_mm;
              s.abs_error_mm += std::abs(m.width_mm - w);
              s.interval_mm.push_back(m.width_high_mm - m.width_low_mm);
              s.within_model += m.fit_ratio <= 1;
              s.within_model_code_right += m.fit_ratio <= 1 && m.range_code == truth.code;
              s.within_model_inside +=
                  m.fit_ratio <= 1 && w >= m.width_low_mm && w <= m.width_high_mm;
              if (m.codes_spanned.size() == 1) {
                ++s.one_code;
                s.one_code_right += m.range_code == truth.code;
              }
              if (m.size_determined()) {
                ++s.determined;
                s.determined_right += m.range_code == truth.code;
              }
              if (loc == Location::kOuterRace) {
                ++s.outer_located;
                s.outer_placed += m.outer_angle_deg == angle_deg;
              }
            }
          }
        }
      }
    }
  }

  // The held-out set of the database's own model: new seeds, and 1785 rpm between the grid's
  // 1797 and 1772; the widths fall between grid points.
  static std::vector<SizingFigures> RunHeldOut(const std::vector<const Matcher*>& matchers) {
    std::vector<SizingFigures> out;
    Run(matchers, {1797.0, 1785.0, 1750.0, 1730.0},
        {0.0505, 0.1205, 0.1785, 0.2505, 0.3565, 0.4505, 0.5335, 0.6505, 0.9005, 1.3005, 1.8005},
        ModelVariant(), &out);
    return out;
  }

  // One matcher of the shipped build per option set; *views points at them, in order.
  static std::vector<std::unique_ptr<Matcher>> MakeMatchers(
      const std::vector<MatcherOptions>& options, std::vector<const Matcher*>* views) {
    std::vector<std::unique_ptr<Matcher>> matchers;
    for (const MatcherOptions& o : options) {
      matchers.push_back(std::make_unique<Matcher>(*build_, o));
      views->push_back(matchers.back().get());
    }
    return matchers;
  }

  static std::shared_ptr<const Build>* build_;
};

std::shared_ptr<const Build>* SizingSimulated::build_ = nullptr;

TEST_F(SizingSimulated, HeldOutWindowsAreLocatedAndSizedWithAnIntervalThatHoldsTheTruth) {
  // The nearest row alone, the default (MatcherOptions().size_neighbours) and two other counts
  // for comparison: the figures that chose the default are printed here.
  const std::vector<int> counts = {1, 3, MatcherOptions().size_neighbours, 63};
  std::vector<MatcherOptions> options(counts.size());
  for (size_t i = 0; i < counts.size(); ++i) options[i].size_neighbours = counts[i];
  std::vector<const Matcher*> views;
  const auto matchers = MakeMatchers(options, &views);
  const std::vector<SizingFigures> f = RunHeldOut(views);
  for (size_t i = 0; i < f.size(); ++i) {
    const SizingFigures& s = f[i];
    ASSERT_GT(s.located, 0);
    PrintFigures("size from " + std::to_string(counts[i]) + " nearest row(s)", s);
  }
  const SizingFigures& d = f[2];  // the default matcher
  // Measured (this test's output, grid-9: grid-7's model with outer pits at 6:00, 3:00 and
  // 12:00, and outer pits held out at each of them, the AR order by the one-standard-error
  // rule): located 77.3 % (outer 92 of 132: pits away from the load centre carry little load
  // and some strike too weakly to detect; inner and ball 78 of 88), code 94.1 %, 0.052 mm,
  // inside 99.4 %, the outer position right in 95.7 % (grid-8, the plain maximum: 76.8 %,
  // 92.3 %, 0.051 mm, 99.4 %, 95.6 %). grid-7 (6:00 only, and held out at 6:00 only): located 93.9
  // %, code 95.2 %, 0.048 mm, inside 99.2 % (grid-6, the band up to fs / 2: located 93.9 %,
  // code 94.4 %, 0.043 mm; grid-5, the slot: located 93.9 %, code 95.2 %, 0.049 mm; grid-4, the v1
  // path: located 81.1 %, code 92.5 %, 0.031 mm; grid-2 without slip: located 90.9 %, code 96.7 %,
  // 0.019 mm: the random slip of every record makes the model's own signatures less alike).
  EXPECT_GE(d.located, 0.74 * d.windows);
  EXPECT_GE(d.code_right, 0.90 * d.located);
  EXPECT_LE(d.abs_error_mm / d.located, 0.055);
  EXPECT_GE(d.inside, 0.85 * d.located);
  // An outer pit's position is that of the answer's row (matcher.h step 4c).
  ASSERT_GT(d.outer_located, 0);
  EXPECT_GE(d.outer_placed, 0.90 * d.outer_located);
  // One nearest row gives a point, no interval: the truth is almost never exactly on it.
  EXPECT_LT(f[0].inside, d.inside);
  // The model's scatter (matcher.h step 4d) is the 95 % quantile of the database's own
  // nearest-row distances, so windows of that model lie within it about as often: measured
  // 98.2 % on grid-9 (mismatched models, the next test: 67.0 %).
  EXPECT_GE(d.within_model, 0.88 * d.located);
  // When the answer says the size is determined (one code), the code is right.
  ASSERT_GT(d.determined, 0);
  EXPECT_GE(d.determined_right, 0.95 * d.determined);
}

// The models a real machine may differ by, each within its a-priori range (none fitted on a
// recording): the static load beyond the rotor weight (unknown from a healthy record; the
// reference-fault fit found 1.2–1.9 kN), the operating clearance (SKF normal class 5–20 µm
// before mounting, less once mounted), an axial spring preload (the low end of SKF's motor
// guide; the model has none), the lubricant's contact damping, cage slip (1–2 % in practice), the
// housing support, the path damping and the background's level.
std::vector<ModelVariant> MismatchedModels() {
  return {
      {"radial load 500 N", [](SimulatorOptions* o) { o->machine_radial_load_n = 500; }},
      {"radial load 1500 N, clearance 3 um",
       [](SimulatorOptions* o) {
         o->machine_radial_load_n = 1500;
         o->diametral_clearance_um = 3;
       }},
      {"clearance 4 um", [](SimulatorOptions* o) { o->diametral_clearance_um = 4; }},
      {"axial spring preload 125 N (SKF's motor guide, k = 0.005 kN/mm)",
       [](SimulatorOptions* o) { o->axial_preload_n = 125; }},
      {"contact damping x4, cage slip doubled (1.5 % where the model has none)",
       [](SimulatorOptions* o) {
         o->contact_damping_n_s_m *= 4;
         o->cage_slip_jitter = o->cage_slip_jitter > 0 ? 2 * o->cage_slip_jitter : 0.015;
       }},
      {"housing support stiffness -30 %",
       [](SimulatorOptions* o) {
         o->support_radial_stiffness_n_m *= 0.7;
         o->support_tangential_stiffness_n_m *= 0.7;
       }},
      {"ring damping x2",
       [](SimulatorOptions* o) {
         o->rayleigh_alpha_1_s *= 2;
         o->rayleigh_beta_s *= 2;
       }},
      {"background x1.5", [](SimulatorOptions*) {}, 1.5},
      {"background x2, radial load 500 N",
       [](SimulatorOptions* o) { o->machine_radial_load_n = 500; }, 2.0},
  };
}

TEST_F(SizingSimulated, WidthIntervalHoldsTheTruthWhenTheMachineIsNotTheModel) {
  // The interval's distance factor (MatcherOptions::size_interval_distance_factor) against
  // windows of mismatched models: the figures that chose the default are printed here.
  const std::vector<double> factors = {1.0, 1.25, 1.5, 1.75, 2.0, 3.0};
  std::vector<MatcherOptions> options(factors.size());
  for (size_t i = 0; i < factors.size(); ++i) options[i].size_interval_distance_factor = factors[i];
  std::vector<const Matcher*> views;
  const auto matchers = MakeMatchers(options, &views);
  std::vector<SizingFigures> f;
  for (const ModelVariant& v : MismatchedModels())
    Run(views, {1785.0}, {0.0505, 0.1785, 0.3565, 0.5335, 0.9005, 1.3005}, v, &f);
  const double default_factor = MatcherOptions().size_interval_distance_factor;
  const SizingFigures* d = nullptr;
  for (size_t i = 0; i < f.size(); ++i) {
    const SizingFigures& s = f[i];
    ASSERT_GT(s.located, 0);
    char label[64];
    std::snprintf(label, sizeof label, "mismatched models, distance factor %.2f", factors[i]);
    PrintFigures(label, s);
    std::printf("  inside: within the scatter %d of %d, outside %d of %d\n", s.within_model_inside,
                s.within_model, s.inside - s.within_model_inside, s.located - s.within_model);
    if (factors[i] == default_factor) d = &s;
  }
  ASSERT_NE(d, nullptr) << "the default factor is not among those printed";
  // The rule that chose the default: the smallest factor whose coverage is at least 80 % with
  // 95 % confidence (Wilson), so that seed noise in ~150 windows cannot pass a factor that
  // does not reach it. The factor below the default must fail it, or the default is too wide.
  EXPECT_GE(WilsonLowerBound(d->inside, d->located), 0.80);
  const size_t at = static_cast<size_t>(d - f.data());
  ASSERT_GT(at, 0u);
  EXPECT_LT(WilsonLowerBound(f[at - 1].inside, f[at - 1].located), 0.80)
      << "a smaller distance factor than the default now holds the truth often enough";
  // The model check (matcher.h step 4d) separates the sizes to trust: windows of the
  // mismatched models that lie within the model's scatter get their code right more often than
  // those outside it (measured: 73.2 % of 142 against 38.6 % of 70 on grid-9, 72.5 % of 142
  // against 43.1 % of 72 on grid-8; grid-7, outer
  // pits at 6:00 only: 82.6 % of 86 against 58.3 % of 60; the CWRU windows, all outside, 3.0 %).
  const int outside = d->located - d->within_model;
  ASSERT_GT(d->within_model, 0);
  ASSERT_GT(outside, 0);
  EXPECT_GT(static_cast<double>(d->within_model_code_right) / d->within_model,
            static_cast<double>(d->code_right - d->within_model_code_right) / outside + 0.1);
}

}  // namespace
}  // namespace bdx
