#include "engine/build/fault_calibration.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>

#include "engine/build/build_spec.h"
#include "engine/sim/calibration_json.h"
#include "engine/sim/two_stage_minimise.h"

namespace bdx {
namespace {

constexpr int kParams = 7;
// The radial load and the axial preload are searched on ln(kLoadOffsetN + force) so that 0 N
// lies inside the box.
constexpr double kLoadOffsetN = 10;

// The box in physical units, mapped to [0, 1]^kParams for the optimisers.
struct Box {
  double lo[kParams];
  double hi[kParams];
};

// `base_preload_n`: the base calibration's preload, the box's point when it is held.
Box MakeBox(const FaultCalibrationOptions& o, double base_preload_n) {
  const double support = std::log(o.support_stiffness_range);
  const double preload_lo = o.max_axial_preload_n > 0 ? 0 : base_preload_n;
  const double preload_hi = o.max_axial_preload_n > 0 ? o.max_axial_preload_n : base_preload_n;
  return {{std::log(kLoadOffsetN), o.min_clearance_um, std::log(o.min_contact_damping_n_s_m), 0,
           -support, 0, std::log(kLoadOffsetN + preload_lo)},
          {std::log(kLoadOffsetN + o.max_machine_radial_load_n), o.max_clearance_um,
           std::log(o.max_contact_damping_n_s_m), o.max_cage_slip_jitter, support,
           std::log(o.max_background_gain), std::log(kLoadOffsetN + preload_hi)}};
}

// The force, N, whose ln(kLoadOffsetN + force) is v. The rounding of exp(ln 10) − 10 must not
// make a force out of 0: any preload > 0 switches the model to loaded contact angles.
double ForceFromLog(double v) {
  const double force_n = std::exp(v) - kLoadOffsetN;
  return force_n > 1e-6 ? force_n : 0.0;
}

FaultFitParameters FromUnit(const Box& b, const double* u) {
  double v[kParams];
  for (int i = 0; i < kParams; ++i) {
    const double t = std::clamp(u[i], 0.0, 1.0);
    v[i] = b.lo[i] + t * (b.hi[i] - b.lo[i]);
  }
  FaultFitParameters p;
  p.machine_radial_load_n = ForceFromLog(v[0]);
  p.diametral_clearance_um = v[1];
  p.contact_damping_n_s_m = std::exp(v[2]);
  p.cage_slip_jitter = v[3];
  p.support_stiffness_factor = std::exp(v[4]);
  p.background_gain = std::exp(v[5]);
  p.axial_preload_n = ForceFromLog(v[6]);
  return p;
}

std::vector<double> ToUnit(const Box& b, const FaultFitParameters& p) {
  const double v[kParams] = {std::log(kLoadOffsetN + p.machine_radial_load_n),
                             p.diametral_clearance_um,
                             std::log(p.contact_damping_n_s_m),
                             p.cage_slip_jitter,
                             std::log(p.support_stiffness_factor),
                             std::log(p.background_gain),
                             std::log(kLoadOffsetN + p.axial_preload_n)};
  std::vector<double> u(kParams);
  for (int i = 0; i < kParams; ++i) {
    u[i] = b.hi[i] > b.lo[i] ? std::clamp((v[i] - b.lo[i]) / (b.hi[i] - b.lo[i]), 0.0, 1.0) : 0;
  }
  return u;
}

SimulatorOptions WithParameters(SimulatorOptions o, const FaultFitParameters& p) {
  o.machine_radial_load_n = p.machine_radial_load_n;
  o.diametral_clearance_um = p.diametral_clearance_um;
  o.contact_damping_n_s_m = p.contact_damping_n_s_m;
  o.cage_slip_jitter = p.cage_slip_jitter;
  o.support_radial_stiffness_n_m *= p.support_stiffness_factor;
  o.support_tangential_stiffness_n_m *= p.support_stiffness_factor;
  o.axial_preload_n = p.axial_preload_n;
  return o;
}

std::vector<int> ComparedFeatures(Location location) {
  std::vector<int> f(kFaultFitIndexFeatures.begin(), kFaultFitIndexFeatures.end());
  f.push_back(RaceLineFeature(location));
  return f;
}

// Everything one evaluation needs that does not change between evaluations.
struct Problem {
  const std::vector<ReferenceFault>* references = nullptr;
  FaultCalibrationOptions options;
  std::unique_ptr<ReferenceRowSimulator> rows;
};

// The simulated side of every reference: per-feature and per-band medians.
struct SimulatedSide {
  std::vector<FeatureVector> features;
  std::vector<BandShares> bands;
};

// Simulates every reference (options.seeds rows each, on options.threads threads) with `p`;
// the band shares only `with_bands` (the objective uses them only with the support free).
Status SimulateReferences(const Problem& pr, const FaultFitParameters& p, bool with_bands,
                          SimulatedSide* sim) {
  sim->bands.assign(pr.references->size(), NanBandShares());
  return pr.rows->Medians(
      WithParameters(pr.rows->base_options(), p), *pr.references, &sim->features,
      {.band_shares = with_bands ? &sim->bands : nullptr, .background_gain = p.background_gain});
}

// ln(real/sim) per structural band, both floored at kFaultFitBandShareFloor; empty when the
// reference has no band shares.
std::vector<double> BandLogRatios(const ReferenceFault& r, const BandShares& sim) {
  std::vector<double> out;
  for (int b = 0; b < kStructuralBandCount; ++b) {
    if (!std::isfinite(r.real_bands[b]) || !std::isfinite(sim[b])) return {};
    out.push_back(std::log(std::max(r.real_bands[b], kFaultFitBandShareFloor) /
                           std::max(sim[b], kFaultFitBandShareFloor)));
  }
  return out;
}

// ln(real/sim) per compared feature, the missing-feature penalty where either is not > 0.
std::vector<double> LogRatios(const ReferenceFault& r, const FeatureVector& sim, double missing) {
  std::vector<double> out;
  for (int k : ComparedFeatures(r.location)) {
    out.push_back(LogRatioOrMissing(r.real[k], sim[k], missing));
  }
  return out;
}

double Objective(const Problem& pr, const SimulatedSide& sim) {
  double total = 0;
  const auto& refs = *pr.references;
  for (size_t r = 0; r < refs.size(); ++r) {
    // Soft L1: a recording the model cannot describe (one with no signature at all) does not
    // dominate the fit.
    for (double l : LogRatios(refs[r], sim.features[r], pr.options.missing_feature_log_ratio)) {
      total += SoftL1(l);
    }
    if (pr.options.support_stiffness_range > 1) {
      for (double l : BandLogRatios(refs[r], sim.bands[r])) total += SoftL1(l);
    }
  }
  return total / static_cast<double>(refs.size());
}

std::string ParametersText(const FaultFitParameters& p) {
  char buf[320];
  std::snprintf(buf, sizeof(buf),
                "machine radial load %.1f N, clearance %.2f um, contact damping %.1f N*s/m, "
                "cage slip %.2f %%, support x%.3g, background x%.3g, axial preload %.1f N",
                p.machine_radial_load_n, p.diametral_clearance_um, p.contact_damping_n_s_m,
                100 * p.cage_slip_jitter, p.support_stiffness_factor, p.background_gain,
                p.axial_preload_n);
  return buf;
}

}  // namespace

int RaceLineFeature(Location location) {
  switch (location) {
    case Location::kOuterRace:
      return kIndexFeatureCount + 0;  // bpfo
    case Location::kInnerRace:
      return kIndexFeatureCount + 1;  // bpfi
    default:
      return kIndexFeatureCount + 3;  // bsf2
  }
}

bool FaultCalibrationOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& m) {
    *error = m;
    return false;
  };
  if (!(max_machine_radial_load_n >= 0 && max_machine_radial_load_n <= 1e5))
    return fail("max_machine_radial_load_n must be in [0, 1e5] N");
  if (!(min_clearance_um >= 0 && min_clearance_um <= max_clearance_um && max_clearance_um <= 500))
    return fail("clearance box must satisfy 0 <= min_clearance_um <= max_clearance_um <= 500");
  if (!(min_contact_damping_n_s_m > 0 && min_contact_damping_n_s_m <= max_contact_damping_n_s_m &&
        max_contact_damping_n_s_m <= 1e6))
    return fail("contact damping box must satisfy 0 < min <= max <= 1e6 N*s/m");
  if (!(max_cage_slip_jitter >= 0 && max_cage_slip_jitter <= 0.2))
    return fail("max_cage_slip_jitter must be in [0, 0.2]");
  if (!(support_stiffness_range >= 1 && support_stiffness_range <= 1000))
    return fail("support_stiffness_range must be in [1, 1000]");
  if (!(max_background_gain >= 1 && max_background_gain <= 100))
    return fail("max_background_gain must be in [1, 100]");
  if (!(max_axial_preload_n >= 0 && max_axial_preload_n <= 1e4))
    return fail("max_axial_preload_n must be in [0, 1e4] N");
  if (seeds < 1 || seeds > 64) return fail("seeds must be in [1, 64]");
  if (!(duration_s > 0 && duration_s <= 60)) return fail("duration_s must be in (0, 60] s");
  if (!(sample_rate_hz >= 1000 && sample_rate_hz <= 1e6))
    return fail("sample_rate_hz must be in [1000, 1e6]");
  if (global_evaluations < 0 || global_evaluations > 100000)
    return fail("global_evaluations must be in [0, 100000]");
  if (local_max_evaluations < 0 || local_max_evaluations > 100000)
    return fail("local_max_evaluations must be in [0, 100000]");
  if (!(local_xtol > 0 && local_xtol < 1)) return fail("local_xtol must be in (0, 1)");
  if (!(missing_feature_log_ratio > 0 && std::isfinite(missing_feature_log_ratio)))
    return fail("missing_feature_log_ratio must be > 0");
  if (threads < 1 || threads > 256) return fail("threads must be in [1, 256]");
  return true;
}

std::string FaultCalibrationSummary::BriefReport() const {
  char buf[400];
  std::snprintf(buf, sizeof(buf),
                "reference-fault fit on %zu recordings: objective %.3f -> %.3f in %d evaluations "
                "(%d global, %d local, %s); %s",
                recordings.size(), objective_start, objective, evaluations, global_evaluations,
                local_evaluations, local_converged ? "converged" : "local stage at its cap",
                ParametersText(fitted).c_str());
  return buf;
}

std::string FaultCalibrationSummary::FullReport() const {
  std::ostringstream o;
  o << BriefReport() << "\n";
  o << "start:  " << ParametersText(start) << "\n";
  o << "fitted: " << ParametersText(fitted) << "\n";
  o << "ln(real/sim) per recording and feature, start -> fitted:\n";
  for (const ReferenceFaultFit& r : recordings) {
    o << "  " << r.name << ":";
    for (size_t i = 0; i < r.features.size(); ++i) {
      char buf[96];
      std::snprintf(buf, sizeof(buf), " %s %+.2f->%+.2f", RowFeatureShortName(r.features[i]),
                    r.log_start[i], r.log_fitted[i]);
      o << buf;
    }
    if (!std::isnan(r.band_overlap_start)) {
      char buf[96];
      std::snprintf(buf, sizeof(buf), " band overlap %.2f->%.2f", r.band_overlap_start,
                    r.band_overlap_fitted);
      o << buf;
    }
    o << "\n";
  }
  return o.str();
}

Status CalibrateOnReferenceFaults(const BearingGeometry& bearing,
                                  const std::string& base_calibration_json,
                                  const std::vector<ReferenceFault>& references,
                                  const FaultCalibrationOptions& options,
                                  FaultCalibrationSummary* out) {
  std::string error;
  if (!options.IsValid(&error)) return Status::InvalidArgument("fault calibration: " + error);
  if (references.empty()) {
    return Status::InvalidArgument("fault calibration needs at least one reference recording");
  }
  for (const ReferenceFault& r : references) {
    if (r.location != Location::kInnerRace && r.location != Location::kOuterRace &&
        r.location != Location::kBall) {
      return Status::InvalidArgument("reference " + r.name +
                                     " has no fault location (inner, outer or ball)");
    }
    if (!(r.width_mm > 0) || !(r.depth_mm > 0) || !(r.shaft_speed_rpm > 0)) {
      return Status::InvalidArgument("reference " + r.name +
                                     " needs a width, a depth and a shaft speed above 0");
    }
  }
  Problem pr;
  pr.references = &references;
  pr.options = options;
  BDX_RETURN_IF_ERROR(ReferenceRowSimulator::Create(bearing, base_calibration_json, options.seeds,
                                                    options.duration_s, options.sample_rate_hz,
                                                    options.threads, &pr.rows));
  const SimulatorOptions& base = pr.rows->base_options();
  const Box box = MakeBox(options, base.axial_preload_n);
  *out = FaultCalibrationSummary{};
  out->start.machine_radial_load_n =
      std::min(base.machine_radial_load_n, options.max_machine_radial_load_n);
  out->start.diametral_clearance_um =
      std::clamp(base.diametral_clearance_um, options.min_clearance_um, options.max_clearance_um);
  out->start.contact_damping_n_s_m =
      std::clamp(base.contact_damping_n_s_m, options.min_contact_damping_n_s_m,
                 options.max_contact_damping_n_s_m);
  out->start.cage_slip_jitter = std::min(base.cage_slip_jitter, options.max_cage_slip_jitter);
  out->start.axial_preload_n = options.max_axial_preload_n > 0
                                   ? std::min(base.axial_preload_n, options.max_axial_preload_n)
                                   : base.axial_preload_n;
  out->base_support_radial_n_m = base.support_radial_stiffness_n_m;
  out->base_support_tangential_n_m = base.support_tangential_stiffness_n_m;
  out->base_noise_g_rms = pr.rows->noise_g_rms();
  if (options.max_background_gain > 1 && !(out->base_noise_g_rms > 0)) {
    return Status::InvalidArgument(
        "fault calibration: max_background_gain > 1 needs a base calibration with a background "
        "(noise_g_rms > 0)");
  }

  Status failure = Status::Ok();
  int evaluations = 0;
  double best = HUGE_VAL;
  auto cost_at = [&](const FaultFitParameters& p) {
    if (!failure.ok()) return HUGE_VAL;
    SimulatedSide sim;
    if (Status s = SimulateReferences(pr, p, options.support_stiffness_range > 1, &sim); !s.ok()) {
      failure = s;
      return HUGE_VAL;
    }
    const double j = Objective(pr, sim);
    ++evaluations;
    best = std::min(best, j);
    if (options.progress) options.progress(evaluations, j, best);
    return j;
  };
  // The optimisers see only the parameters whose box is not a point (a held parameter, such
  // as the support at support_stiffness_range 1, would only spend DIRECT-L's divisions).
  const std::vector<double> start_unit = ToUnit(box, out->start);
  std::vector<int> free;
  for (int i = 0; i < kParams; ++i) {
    if (box.hi[i] > box.lo[i]) free.push_back(i);
  }
  auto full = [&](const double* reduced) {
    std::vector<double> u = start_unit;
    for (size_t k = 0; k < free.size(); ++k) u[free[k]] = reduced[k];
    return u;
  };
  auto cost = [&](const double* reduced) { return cost_at(FromUnit(box, full(reduced).data())); };
  // The start is evaluated as given (not through the box's mapping, which rounds).
  out->objective_start = cost_at(out->start);
  BDX_RETURN_IF_ERROR(failure);
  out->fitted = out->start;
  out->objective = out->objective_start;
  if (!free.empty()) {
    TwoStageOptions two;
    two.global_evaluations = options.global_evaluations;
    two.local_max_evaluations = options.local_max_evaluations;
    two.local_xtol_abs = options.local_xtol;
    std::vector<double> x0;
    x0.reserve(free.size());
    for (int i : free) x0.push_back(start_unit[i]);
    TwoStageResult fit;
    const Status minimised = TwoStageMinimise(cost, std::vector<double>(free.size(), 0.0),
                                              std::vector<double>(free.size(), 1.0), x0,
                                              out->objective_start, &evaluations, two, &fit);
    BDX_RETURN_IF_ERROR(failure);
    BDX_RETURN_IF_ERROR(minimised);
    out->global_evaluations = fit.global_evaluations;
    out->local_evaluations = fit.local_evaluations;
    out->local_converged = fit.local_converged;
    if (fit.moved) out->fitted = FromUnit(box, full(fit.x.data()).data());
    out->objective = fit.f;
  }
  out->evaluations = evaluations;

  // The per-recording report at both ends (two more evaluations' worth of simulation).
  SimulatedSide sim_start, sim_fitted;
  BDX_RETURN_IF_ERROR(SimulateReferences(pr, out->start, true, &sim_start));
  BDX_RETURN_IF_ERROR(SimulateReferences(pr, out->fitted, true, &sim_fitted));
  for (size_t r = 0; r < references.size(); ++r) {
    ReferenceFaultFit f;
    f.name = references[r].name;
    f.features = ComparedFeatures(references[r].location);
    f.log_start =
        LogRatios(references[r], sim_start.features[r], options.missing_feature_log_ratio);
    f.log_fitted =
        LogRatios(references[r], sim_fitted.features[r], options.missing_feature_log_ratio);
    f.sim_start = sim_start.features[r];
    f.sim_fitted = sim_fitted.features[r];
    f.band_overlap_start = BandOverlap(references[r].real_bands, sim_start.bands[r]);
    f.band_overlap_fitted = BandOverlap(references[r].real_bands, sim_fitted.bands[r]);
    out->recordings.push_back(std::move(f));
  }
  return Status::Ok();
}

Status FaultCalibrationJson(const std::string& base_calibration_json,
                            const FaultCalibrationSummary& summary,
                            const std::vector<ReferenceFault>& references, std::string* out) {
  std::ostringstream f;
  f.precision(9);
  f << "{\"kind\":\"bdx_calibration/3\",\"fitted_on\":\"healthy recording + reference faults\","
    << "\"reference_faults\":{\"objective_start\":" << summary.objective_start
    << ",\"objective\":" << summary.objective << ",\"evaluations\":" << summary.evaluations
    << ",\"local_converged\":" << (summary.local_converged ? "true" : "false")
    << ",\"recordings\":[";
  for (size_t i = 0; i < references.size(); ++i) {
    const ReferenceFault& r = references[i];
    f << (i ? "," : "") << "{\"name\":" << JsonString(r.name) << ",\"location\":\""
      << LocationToString(r.location) << "\",\"width_mm\":" << r.width_mm
      << ",\"depth_mm\":" << r.depth_mm << ",\"shaft_speed_rpm\":" << r.shaft_speed_rpm << "}";
  }
  f << "]";
  const FaultFitParameters& p = summary.fitted;
  // The background's level replaces the healthy fit's only when the fit moved it (its colour,
  // "background", is kept).
  const bool gain_moved = p.background_gain != 1 && summary.base_noise_g_rms > 0;
  if (gain_moved) f << ",\"background_gain\":" << p.background_gain;
  f << "}";
  if (gain_moved) f << ",\"noise_g_rms\":" << summary.base_noise_g_rms * p.background_gain;
  f << "}";
  std::vector<std::pair<std::string, double>> sim = {
      {"diametral_clearance_um", p.diametral_clearance_um},
      {"contact_damping_n_s_m", p.contact_damping_n_s_m}};
  // The calibration JSON holds positive values only; 0 is the model's default for these two.
  if (p.machine_radial_load_n > 0)
    sim.emplace_back("machine_radial_load_n", p.machine_radial_load_n);
  if (p.cage_slip_jitter > 0) sim.emplace_back("cage_slip_jitter", p.cage_slip_jitter);
  // Written even at 0 when the base had one, so that the base's does not stand in for the fit.
  if (p.axial_preload_n > 0 || summary.start.axial_preload_n > 0)
    sim.emplace_back("axial_preload_n", p.axial_preload_n);
  // The support replaces the healthy fit's only when the fit moved it.
  if (p.support_stiffness_factor != 1 && summary.base_support_radial_n_m > 0) {
    sim.emplace_back("support_radial_stiffness_n_m",
                     summary.base_support_radial_n_m * p.support_stiffness_factor);
    sim.emplace_back("support_tangential_stiffness_n_m",
                     summary.base_support_tangential_n_m * p.support_stiffness_factor);
  }
  return ExtendCalibration(base_calibration_json, sim, f.str(), out);
}

}  // namespace bdx
