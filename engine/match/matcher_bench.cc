// Matcher latency on a build the size of the shipped default database and of the paper's full
// grid (0.001 mm steps to 2 mm), with synthetic rows. Run: ./matcher_bench
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>
#include <random>

#include "engine/match/matcher.h"

namespace bdx {
namespace {

std::shared_ptr<const Build> SyntheticBuild(int widths_per_location, int conditions) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n01;
  const RangeTable table = RangeTable::PaperDefault();
  std::vector<ConditionRows> conds;
  for (int c = 0; c < conditions; ++c) {
    ConditionRows cr;
    cr.condition.id = c + 1;
    cr.condition.shaft_speed_rpm = 1730 + 20 * c;
    for (int loc = 1; loc <= 4; ++loc) {
      const int n = loc == 1 ? 4 : widths_per_location;
      for (int i = 0; i < n; ++i) {
        const double w = loc == 1 ? 0 : 2.0 * (i + 1) / widths_per_location;
        for (int k = 0; k < kRowFeatureCount; ++k) cr.features.push_back(std::abs(n01(rng)) + 1);
        cr.location.push_back(static_cast<Location>(loc));
        cr.width_mm.push_back(w);
        cr.depth_mm.push_back(0.28);
        RangeCode rc{};
        if (loc != 1) (void)table.CodeForWidth(w, &rc);  // widths inside the table
        cr.range_code.push_back(rc.code);
        cr.grid_index.push_back(i);
      }
    }
    conds.push_back(std::move(cr));
  }
  BuildInfo info;
  info.version = "bench";
  std::shared_ptr<const Build> b;
  if (!Build::FromParts(info, table, std::move(conds), &b).ok()) std::abort();
  return b;
}

// range(2): 0 = the width interval from the size neighbours alone (factor 1), 1 = the default
// widening (a second pass over the answered location's rows).
void BM_Match(benchmark::State& state) {
  MatcherOptions options;
  if (state.range(2) == 0) options.size_interval_distance_factor = 1;
  const Matcher m(SyntheticBuild(static_cast<int>(state.range(0)), 4), options);
  Indices idx{5, 7, 0.4, 0.2, 3, 1.1};
  EnvelopeEvidence env{2, 1.5, 1.2, 1, 1, 1.1};
  const MatchMode mode = state.range(1) ? MatchMode::kIndicesAndEnvelope : MatchMode::kPaper;
  MatchResult r;
  for (auto _ : state) {
    // Between two speeds: two conditions are searched.
    (void)m.Match(idx, env, {1760, NAN, mode}, &r);  // valid by construction
    benchmark::DoNotOptimize(r.distance);
  }
  state.counters["rows_searched"] = static_cast<double>(2 * (4 + 3 * state.range(0)));
}
// 14 widths: the shipped default database; 2000: the paper's 0.001 mm grid to 2 mm.
BENCHMARK(BM_Match)->ArgsProduct({{14, 2000}, {0, 1}, {0, 1}});

// Building a Matcher (the normalisation and the model's scatter, matcher.h step 4d), as the
// server does on every build it loads; range(0) widths per location over 4 conditions, range(1)
// 1 = the scatter measured (fit_quantile 0.95), 0 = off.
void BM_BuildMatcher(benchmark::State& state) {
  const std::shared_ptr<const Build> build = SyntheticBuild(static_cast<int>(state.range(0)), 4);
  MatcherOptions options;
  if (state.range(1) == 0) options.fit_quantile = 0;
  for (auto _ : state) {
    const Matcher m(build, options);
    benchmark::DoNotOptimize(m.feature_mean());
  }
}
BENCHMARK(BM_BuildMatcher)->ArgsProduct({{2000}, {0, 1}})->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace bdx

BENCHMARK_MAIN();
