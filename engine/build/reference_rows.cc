#include "engine/build/reference_rows.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <thread>

#include "engine/dsp/floor_level.h"
#include "engine/dsp/stats.h"
#include "engine/sim/calibration_json.h"
#include "engine/sim/simulate.h"

namespace bdx {

const char* RowFeatureShortName(int k) {
  static const char* kNames[kRowFeatureCount] = {"impulse",   "margin",    "mean_freq", "spec_skew",
                                                 "spec_kurt", "rms_ratio", "BPFO",      "BPFI",
                                                 "BPFI_sb",   "2xBSF",     "FTF",       "shaft"};
  return k >= 0 && k < kRowFeatureCount ? kNames[k] : "?";
}

double LogRatioOrMissing(double real, double sim, double missing) {
  return real > 0 && sim > 0 && std::isfinite(real) && std::isfinite(sim) ? std::log(real / sim)
                                                                          : missing;
}

double SoftL1(double log_ratio) { return 2 * (std::sqrt(1 + log_ratio * log_ratio) - 1); }

Status ReferenceRowSimulator::Create(const BearingGeometry& bearing,
                                     const std::string& base_calibration_json, int seeds,
                                     double duration_s, double sample_rate_hz, int threads,
                                     std::unique_ptr<ReferenceRowSimulator>* out) {
  std::unique_ptr<ReferenceRowSimulator> s(new ReferenceRowSimulator());
  s->bearing_ = bearing;
  s->seeds_ = seeds;
  s->duration_s_ = duration_s;
  s->sample_rate_hz_ = sample_rate_hz;
  bool found = false;
  BDX_RETURN_IF_ERROR(SimulatorOptionsFromCalibration(base_calibration_json, &s->base_, &found));
  BDX_RETURN_IF_ERROR(CalibrationNoiseGRms(base_calibration_json, &s->noise_g_rms_, &found));
  if (s->noise_g_rms_ > 0) {
    BDX_RETURN_IF_ERROR(
        CalibrationBackgroundForRate(base_calibration_json, sample_rate_hz, &s->noise_ar_));
  }
  for (int i = 0; i < std::max(1, threads); ++i) {
    s->extractors_.push_back(std::make_unique<FeatureExtractor>());
  }
  *out = std::move(s);
  return Status::Ok();
}

Status ReferenceRowSimulator::Medians(const SimulatorOptions& options,
                                      const std::vector<ReferenceFault>& refs,
                                      std::vector<FeatureVector>* medians,
                                      const ReferenceMedianExtras& extras) {
  std::vector<BandShares>* const band_shares = extras.band_shares;
  std::vector<double>* const floor_g = extras.floor_g;
  std::vector<double>* const rms_g = extras.rms_g;
  std::shared_ptr<const BearingStructure> structure;
  BDX_RETURN_IF_ERROR(CreateBearingStructure(bearing_, options, &structure));
  const size_t seeds = static_cast<size_t>(seeds_);
  const size_t tasks = refs.size() * seeds;
  std::vector<FeatureVector> rows(tasks);
  std::vector<BandShares> shares(band_shares != nullptr ? tasks : 0);
  std::vector<double> floors(floor_g != nullptr ? tasks : 0);
  std::vector<double> levels(rms_g != nullptr ? tasks : 0);
  std::vector<Status> status(tasks, Status::Ok());
  std::atomic<size_t> next{0};
  auto work = [&](FeatureExtractor& fx) {
    std::vector<double> accel;
    for (size_t t = next++; t < tasks; t = next++) {
      const ReferenceFault& r = refs[t / seeds];
      SimulationRequest req;
      req.bearing = bearing_;
      req.shaft_speed_rpm = r.shaft_speed_rpm;
      if (r.location != Location::kNone) {
        DefectSpec d;
        d.location = r.location;
        d.width_mm = r.width_mm;
        d.depth_mm = r.depth_mm;
        d.angle_deg = r.angle_deg;
        req.defects.push_back(d);
      }
      req.duration_s = duration_s_;
      req.sample_rate_hz = sample_rate_hz_;
      req.noise_g_rms = noise_g_rms_ * extras.background_gain;
      req.noise_ar = noise_ar_;
      req.seed = 1 + t % seeds;
      Status s = SimulateAcceleration(structure, req, &accel);
      Features f;
      if (s.ok()) {
        s = fx.Extract(accel.data(), accel.size(), req.sample_rate_hz, req.shaft_speed_rpm,
                       bearing_, &f);
      }
      if (s.ok() && band_shares != nullptr)
        s = StructuralBandShares(accel.data(), accel.size(), req.sample_rate_hz, &shares[t]);
      if (s.ok() && floor_g != nullptr)
        s = FloorLevel(accel.data(), accel.size(), req.sample_rate_hz, {}, &floors[t]);
      if (s.ok() && rms_g != nullptr) levels[t] = StandardDeviation(accel.data(), accel.size());
      if (!s.ok()) {
        status[t] = s.WithContext("simulating " + r.name);
        continue;
      }
      rows[t] = ToFeatureVector(f.indices, f.envelope);
    }
  };
  const int n_threads =
      std::max(1, std::min<int>(static_cast<int>(extractors_.size()), static_cast<int>(tasks)));
  std::vector<std::thread> pool;
  for (int i = 1; i < n_threads; ++i) pool.emplace_back(work, std::ref(*extractors_[i]));
  work(*extractors_[0]);
  for (auto& th : pool) th.join();
  for (const Status& s : status) BDX_RETURN_IF_ERROR(s);
  medians->resize(refs.size());
  if (band_shares != nullptr) band_shares->resize(refs.size());
  // The median over reference r's seeds of a per-task value.
  auto seed_median = [seeds](const std::vector<double>& per_task, size_t r) {
    return FiniteMedian(
        std::vector<double>(per_task.begin() + r * seeds, per_task.begin() + (r + 1) * seeds));
  };
  if (floor_g != nullptr) floor_g->resize(refs.size());
  if (rms_g != nullptr) rms_g->resize(refs.size());
  for (size_t r = 0; r < refs.size(); ++r) {
    (*medians)[r] = ColumnMedians(rows.data() + r * seeds, seeds);
    if (band_shares != nullptr) (*band_shares)[r] = ColumnMedians(shares.data() + r * seeds, seeds);
    if (floor_g != nullptr) (*floor_g)[r] = seed_median(floors, r);
    if (rms_g != nullptr) (*rms_g)[r] = seed_median(levels, r);
  }
  if (extras.rows != nullptr) *extras.rows = std::move(rows);
  return Status::Ok();
}

}  // namespace bdx
