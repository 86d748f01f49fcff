#include "engine/sim/calibration_json.h"

#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>

#include <cmath>
#include <cstdio>
#include <utility>

#include "engine/sim/background.h"

namespace bdx {
namespace {

Status ParseObject(const std::string& json, google::protobuf::Struct* root) {
  if (!google::protobuf::util::JsonStringToMessage(json.empty() ? "{}" : json, root).ok()) {
    return Status::InvalidArgument("calibration_json is not a JSON object");
  }
  return Status::Ok();
}

}  // namespace

Status SimulatorOptionsFromCalibration(const std::string& json, SimulatorOptions* out,
                                       bool* found) {
  *found = false;
  google::protobuf::Struct root;
  BDX_RETURN_IF_ERROR(ParseObject(json, &root));
  auto it = root.fields().find("simulator");
  if (it == root.fields().end()) return Status::Ok();
  if (!it->second.has_struct_value()) {
    return Status::InvalidArgument("calibration_json: \"simulator\" must be an object");
  }
  SimulatorOptions o = *out;
  for (const auto& [key, value] : it->second.struct_value().fields()) {
    // The one boolean model option: the pit against the Hertz contact ellipse.
    if (key == "pit_contact_ellipse") {
      if (value.kind_case() != google::protobuf::Value::kBoolValue) {
        return Status::InvalidArgument("calibration_json: simulator." + key +
                                       " must be true or false");
      }
      o.pit_contact_ellipse = value.bool_value();
      continue;
    }
    double* target = key == "rayleigh_alpha_1_s"             ? &o.rayleigh_alpha_1_s
                     : key == "rayleigh_beta_s"              ? &o.rayleigh_beta_s
                     : key == "support_radial_stiffness_n_m" ? &o.support_radial_stiffness_n_m
                     : key == "support_tangential_stiffness_n_m"
                         ? &o.support_tangential_stiffness_n_m
                     : key == "sensor_mount_hz"            ? &o.sensor_mount_hz
                     : key == "sensor_mount_damping_ratio" ? &o.sensor_mount_damping_ratio
                     // Not fitted: model options a calibration file may carry with its build.
                     : key == "cage_slip_jitter"        ? &o.cage_slip_jitter
                     : key == "cage_slip_correlation_s" ? &o.cage_slip_correlation_s
                     : key == "diametral_clearance_um"  ? &o.diametral_clearance_um
                     : key == "axial_preload_n"         ? &o.axial_preload_n
                     : key == "housing_outer_radius_mm" ? &o.housing_outer_radius_mm
                     // Fitted on reference faults (engine/build/fault_calibration.h).
                     : key == "machine_radial_load_n" ? &o.machine_radial_load_n
                     : key == "contact_damping_n_s_m" ? &o.contact_damping_n_s_m
                                                      : nullptr;
    if (target == nullptr) {
      return Status::InvalidArgument("calibration_json: simulator." + key +
                                     " is not a calibrated parameter");
    }
    // A preload of 0 is a bearing without a spring (a fit may choose it); every other
    // parameter is a stiffness, damping, frequency or load that must be positive.
    const bool zero_ok = key == "axial_preload_n";
    if (value.kind_case() != google::protobuf::Value::kNumberValue ||
        !std::isfinite(value.number_value()) || value.number_value() < 0 ||
        (value.number_value() == 0 && !zero_ok)) {
      return Status::InvalidArgument("calibration_json: simulator." + key + " must be a " +
                                     (zero_ok ? "number >= 0" : "positive number"));
    }
    *target = value.number_value();
  }
  *out = o;
  *found = true;
  return Status::Ok();
}

Status CalibrationNoiseGRms(const std::string& json, double* noise_g_rms, bool* found) {
  *found = false;
  google::protobuf::Struct root;
  BDX_RETURN_IF_ERROR(ParseObject(json, &root));
  auto it = root.fields().find("noise_g_rms");
  if (it == root.fields().end() ||
      it->second.kind_case() != google::protobuf::Value::kNumberValue) {
    return Status::Ok();
  }
  const double g = it->second.number_value();
  if (!std::isfinite(g) || g < 0) {
    return Status::InvalidArgument("calibration_json: noise_g_rms must be >= 0");
  }
  *noise_g_rms = g;
  *found = true;
  return Status::Ok();
}

Status CalibrationBackgroundAr(const std::string& json, std::vector<double>* ar,
                               double* sample_rate_hz, bool* found) {
  *found = false;
  google::protobuf::Struct root;
  BDX_RETURN_IF_ERROR(ParseObject(json, &root));
  auto it = root.fields().find("background");
  if (it == root.fields().end()) return Status::Ok();
  if (!it->second.has_struct_value()) {
    return Status::InvalidArgument("calibration_json: \"background\" must be an object");
  }
  const auto& f = it->second.struct_value().fields();
  auto model = f.find("model");
  if (model == f.end() || model->second.string_value() != "ar") {
    return Status::InvalidArgument("calibration_json: background.model must be \"ar\"");
  }
  auto rate = f.find("sample_rate_hz");
  if (rate == f.end() || rate->second.kind_case() != google::protobuf::Value::kNumberValue ||
      !(rate->second.number_value() > 0) || !std::isfinite(rate->second.number_value())) {
    return Status::InvalidArgument(
        "calibration_json: background.sample_rate_hz must be a positive number");
  }
  auto coeffs = f.find("ar_coefficients");
  if (coeffs == f.end() || !coeffs->second.has_list_value()) {
    return Status::InvalidArgument(
        "calibration_json: background.ar_coefficients must be a list of numbers");
  }
  std::vector<double> a;
  for (const auto& v : coeffs->second.list_value().values()) {
    if (v.kind_case() != google::protobuf::Value::kNumberValue) {
      return Status::InvalidArgument(
          "calibration_json: background.ar_coefficients must be a list of numbers");
    }
    a.push_back(v.number_value());
  }
  double gain = 0;
  if (Status s = ArProcessGain(a, &gain); !s.ok()) {
    return Status::InvalidArgument("calibration_json: background: " + s.message());
  }
  *ar = std::move(a);
  *sample_rate_hz = rate->second.number_value();
  *found = true;
  return Status::Ok();
}

Status CalibrationBackgroundForRate(const std::string& json, double sample_rate_hz,
                                    std::vector<double>* ar) {
  ar->clear();
  std::vector<double> a;
  double rate = 0;
  bool found = false;
  BDX_RETURN_IF_ERROR(CalibrationBackgroundAr(json, &a, &rate, &found));
  if (!found) return Status::Ok();
  if (std::fabs(rate - sample_rate_hz) > 1e-9 * sample_rate_hz) {
    char msg[240];
    std::snprintf(msg, sizeof msg,
                  "calibration_json: the background model was fitted at %g Hz, the simulation "
                  "runs at %g Hz (simulate at %g Hz, which is what databases are analysed at, "
                  "and resample the record if another rate is needed)",
                  rate, sample_rate_hz, rate);
    return Status::InvalidArgument(msg);
  }
  *ar = std::move(a);
  return Status::Ok();
}

Status ExtendCalibration(const std::string& base,
                         const std::vector<std::pair<std::string, double>>& simulator,
                         const std::string& fields, std::string* out) {
  google::protobuf::Struct root;
  BDX_RETURN_IF_ERROR(ParseObject(base, &root));
  google::protobuf::Struct extra;
  if (!google::protobuf::util::JsonStringToMessage(fields.empty() ? "{}" : fields, &extra).ok()) {
    return Status::InvalidArgument("calibration fields are not a JSON object");
  }
  for (const auto& [key, value] : extra.fields()) (*root.mutable_fields())[key] = value;
  google::protobuf::Value& sim = (*root.mutable_fields())["simulator"];
  if (!sim.has_struct_value()) sim.mutable_struct_value();
  for (const auto& [key, value] : simulator) {
    (*sim.mutable_struct_value()->mutable_fields())[key].set_number_value(value);
  }
  std::string json;
  if (!google::protobuf::util::MessageToJsonString(root, &json).ok()) {
    return Status::Internal("the extended calibration could not be written as JSON");
  }
  SimulatorOptions check;
  bool found = false;
  BDX_RETURN_IF_ERROR(SimulatorOptionsFromCalibration(json, &check, &found));
  *out = std::move(json);
  return Status::Ok();
}

}  // namespace bdx
