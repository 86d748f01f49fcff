#include "engine/sim/simulate.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "engine/core/limits.h"
#include "engine/sim/background.h"
#include "engine/sim/bearing_model.h"

namespace bdx {
namespace {

std::string Num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

bool Fail(std::string* error, std::string msg) {
  if (error) *error = std::move(msg);
  return false;
}

}  // namespace

bool SimulationRequest::IsValid(std::string* error) const {
  std::string err;
  if (!bearing.IsValid(&err)) return Fail(error, "bearing." + err);
  if (bearing.contact_angle_rad != 0)
    return Fail(error, "bearing.contact_angle_rad must be 0 (radial deep-groove model)");
  if (!(shaft_speed_rpm >= limits::kMinShaftSpeedRpm &&
        shaft_speed_rpm <= limits::kMaxShaftSpeedRpm))
    return Fail(error, "shaft_speed_rpm must be in [" + Num(limits::kMinShaftSpeedRpm) + ", " +
                           Num(limits::kMaxShaftSpeedRpm) + "], got " + Num(shaft_speed_rpm));
  if (!(radial_load_n >= 0 && radial_load_n <= 1e6))
    return Fail(error, "radial_load_n must be in [0, 1e6] N");
  for (size_t i = 0; i < defects.size(); ++i) {
    const DefectSpec& d = defects[i];
    const std::string at = "defects[" + std::to_string(i) + "].";
    if (d.location != Location::kInnerRace && d.location != Location::kOuterRace &&
        d.location != Location::kBall)
      return Fail(error, at + "location must be inner, outer or ball");
    if (!(d.width_mm > 0 && d.width_mm <= 10))
      return Fail(error, at + "width_mm must be in (0, 10]");
    if (!(d.depth_mm > 0 && d.depth_mm <= 5)) return Fail(error, at + "depth_mm must be in (0, 5]");
    if (!(d.across_mm >= 0 && d.across_mm <= 10))
      return Fail(error, at + "across_mm must be in [0, 10] (0: width_mm)");
    if (!std::isfinite(d.angle_deg)) return Fail(error, at + "angle_deg must be finite");
  }
  if (!(duration_s > 0 && duration_s <= 600)) return Fail(error, "duration_s must be in (0, 600]");
  if (!(sample_rate_hz >= limits::kMinSampleRateHz && sample_rate_hz <= limits::kMaxSampleRateHz))
    return Fail(error, "sample_rate_hz must be in [" + Num(limits::kMinSampleRateHz) + ", " +
                           Num(limits::kMaxSampleRateHz) + "] Hz, got " + Num(sample_rate_hz));
  if (!(duration_s * sample_rate_hz >= 1))
    return Fail(error, "duration_s * sample_rate_hz must give at least one sample");
  if (duration_s * sample_rate_hz > limits::kMaxSimulatedSamples)
    return Fail(error,
                "duration_s * sample_rate_hz must be <= " + Num(limits::kMaxSimulatedSamples) +
                    " samples per record (got " + Num(duration_s * sample_rate_hz) +
                    "): shorten the record or lower the rate");
  if (!(noise_g_rms >= 0 && noise_g_rms <= limits::kMaxNoiseGRms))
    return Fail(error, "noise_g_rms must be in [0, " + Num(limits::kMaxNoiseGRms) + "]");
  if (noise_ar.size() > 512) return Fail(error, "noise_ar must hold at most 512 coefficients");
  double gain = 0;
  if (Status s = ArProcessGain(noise_ar, &gain); !s.ok())
    return Fail(error, "noise_ar: " + s.message());
  return true;
}

bool SimulatorOptions::IsValid(std::string* error) const {
  auto positive = [&](double v, const char* name) {
    return std::isfinite(v) && v > 0 ? true : Fail(error, std::string(name) + " must be > 0");
  };
  auto nonneg = [&](double v, const char* name) {
    return std::isfinite(v) && v >= 0 ? true : Fail(error, std::string(name) + " must be >= 0");
  };
  if (!positive(youngs_modulus_pa, "youngs_modulus_pa")) return false;
  if (!(poisson_ratio >= 0 && poisson_ratio < 0.5))
    return Fail(error, "poisson_ratio must be in [0, 0.5)");
  if (!positive(density_kg_m3, "density_kg_m3")) return false;
  if (!(inner_conformity > 0.5 && inner_conformity < 1))
    return Fail(error, "inner_conformity must be in (0.5, 1)");
  if (!(outer_conformity > 0.5 && outer_conformity < 1))
    return Fail(error, "outer_conformity must be in (0.5, 1)");
  if (!(diametral_clearance_um >= 0 && diametral_clearance_um <= 500))
    return Fail(error, "diametral_clearance_um must be in [0, 500]");
  if (!(axial_preload_n >= 0 && axial_preload_n <= 1e5))
    return Fail(error, "axial_preload_n must be in [0, 1e5] N");
  if (!positive(shaft_mass_kg, "shaft_mass_kg")) return false;
  if (!nonneg(ball_mass_kg, "ball_mass_kg")) return false;
  if (!nonneg(unbalance_kg_m, "unbalance_kg_m")) return false;
  if (!nonneg(gravity_m_s2, "gravity_m_s2")) return false;
  if (!positive(housing_outer_radius_mm, "housing_outer_radius_mm")) return false;
  if (!positive(housing_width_mm, "housing_width_mm")) return false;
  if (ring_elements < 8 || ring_elements > 720 || ring_elements % 4 != 0)
    return Fail(error, "ring_elements must be a multiple of 4 in [8, 720]");
  if (!(support_arc_deg >= 0 && support_arc_deg <= 360))
    return Fail(error, "support_arc_deg must be in [0, 360]");
  if (!positive(support_radial_stiffness_n_m, "support_radial_stiffness_n_m")) return false;
  if (!positive(support_tangential_stiffness_n_m, "support_tangential_stiffness_n_m")) return false;
  if (!nonneg(rayleigh_alpha_1_s, "rayleigh_alpha_1_s")) return false;
  if (!nonneg(rayleigh_beta_s, "rayleigh_beta_s")) return false;
  if (!positive(mode_cutoff_hz, "mode_cutoff_hz")) return false;
  if (!(mode_cutoff_nyquist_factor >= 1))
    return Fail(error, "mode_cutoff_nyquist_factor must be >= 1 (keep the output band)");
  if (!(machine_radial_load_n >= 0 && machine_radial_load_n <= 1e6))
    return Fail(error, "machine_radial_load_n must be in [0, 1e6] N");
  if (!nonneg(shaft_damping_n_s_m, "shaft_damping_n_s_m")) return false;
  if (!nonneg(contact_damping_n_s_m, "contact_damping_n_s_m")) return false;
  if (!positive(cage_stiffness_n_m, "cage_stiffness_n_m")) return false;
  if (!nonneg(cage_damping_n_s_m, "cage_damping_n_s_m")) return false;
  if (!std::isfinite(cage_initial_angle_deg))
    return Fail(error, "cage_initial_angle_deg must be finite");
  if (!std::isfinite(sensor_angle_deg)) return Fail(error, "sensor_angle_deg must be finite");
  if (!nonneg(sensor_mount_hz, "sensor_mount_hz")) return false;
  if (!(cage_slip_jitter >= 0 && cage_slip_jitter <= 0.2))
    return Fail(error, "cage_slip_jitter must be in [0, 0.2]");
  if (!positive(cage_slip_correlation_s, "cage_slip_correlation_s")) return false;
  if (!(sensor_mount_damping_ratio > 0 && sensor_mount_damping_ratio <= 1))
    return Fail(error, "sensor_mount_damping_ratio must be in (0, 1]");
  if (!(max_step_s > 0 && max_step_s <= 1e-4))
    return Fail(error, "max_step_s must be in (0, 1e-4] s");
  if (defect_steps < 1) return Fail(error, "defect_steps must be >= 1");
  if (!nonneg(defect_resolution_min_drop_um, "defect_resolution_min_drop_um")) return false;
  if (mode_steps < 4) return Fail(error, "mode_steps must be >= 4 (stability needs > π)");
  if (!(transient_s >= 0 && transient_s <= 10))
    return Fail(error, "transient_s must be in [0, 10]");
  if (!(antialias_pass_fraction > 0 && antialias_pass_fraction < antialias_stop_fraction))
    return Fail(error, "antialias_pass_fraction must be in (0, antialias_stop_fraction)");
  if (!(antialias_stop_fraction <= 1)) return Fail(error, "antialias_stop_fraction must be <= 1");
  if (!(antialias_attenuation_db >= 20 && antialias_attenuation_db <= 200))
    return Fail(error, "antialias_attenuation_db must be in [20, 200]");
  return true;
}

Status SimulateAcceleration(const SimulationRequest& request, const SimulatorOptions& options,
                            std::vector<double>* accel_g) {
  BearingModel model;
  BDX_RETURN_IF_ERROR(BearingModel::Create(request, options, &model));
  SimulationState state(model);
  return RunSimulation(model, &state, accel_g);
}

Status CreateBearingStructure(const BearingGeometry& bearing, const SimulatorOptions& options,
                              std::shared_ptr<const BearingStructure>* out) {
  return BearingStructure::Create(bearing, options, out);
}

Status SimulateAcceleration(const std::shared_ptr<const BearingStructure>& structure,
                            const SimulationRequest& request, std::vector<double>* accel_g) {
  BearingModel model;
  BDX_RETURN_IF_ERROR(BearingModel::Create(structure, request, &model));
  SimulationState state(model);
  return RunSimulation(model, &state, accel_g);
}

Status StructureCache::Get(const BearingGeometry& bearing, const SimulatorOptions& options,
                           std::shared_ptr<const BearingStructure>* out) {
  std::lock_guard<std::mutex> lock(mu_);
  for (size_t i = 0; i < entries_.size(); ++i) {
    if (entries_[i].bearing.SameGeometry(bearing) && entries_[i].options == options) {
      *out = entries_[i].structure;
      if (i + 1 != entries_.size())
        std::rotate(entries_.begin() + i, entries_.begin() + i + 1, entries_.end());
      return Status::Ok();
    }
  }
  // Built under the lock: a second worker asking for the same bearing waits ≈ 10 ms once
  // instead of building it again.
  std::shared_ptr<const BearingStructure> built;
  BDX_RETURN_IF_ERROR(BearingStructure::Create(bearing, options, &built));
  ++built_;
  if (entries_.size() >= capacity_) entries_.erase(entries_.begin());
  entries_.push_back({bearing, options, built});
  *out = std::move(built);
  return Status::Ok();
}

Status StructureCache::Simulate(const SimulationRequest& request, const SimulatorOptions& options,
                                std::vector<double>* accel_g) {
  std::string err;
  if (!request.IsValid(&err)) return Status::InvalidArgument("simulation request: " + err);
  std::shared_ptr<const BearingStructure> structure;
  BDX_RETURN_IF_ERROR(Get(request.bearing, options, &structure));
  return SimulateAcceleration(structure, request, accel_g);
}

int64_t StructureCache::structures_built() const {
  std::lock_guard<std::mutex> lock(mu_);
  return built_;
}

Status SimulateAcceleration(const SimulationRequest& request, std::vector<double>* accel_g) {
  return SimulateAcceleration(request, SimulatorOptions(), accel_g);
}

}  // namespace bdx
