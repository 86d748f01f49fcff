#include "client/calibration_json.h"

#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>

#include <cmath>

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
    double* target = key == "rayleigh_alpha_1_s"             ? &o.rayleigh_alpha_1_s
                     : key == "rayleigh_beta_s"              ? &o.rayleigh_beta_s
                     : key == "support_radial_stiffness_n_m" ? &o.support_radial_stiffness_n_m
                     : key == "support_tangential_stiffness_n_m"
                         ? &o.support_tangential_stiffness_n_m
                         : nullptr;
    if (target == nullptr) {
      return Status::InvalidArgument("calibration_json: simulator." + key +
                                     " is not a calibrated parameter");
    }
    if (value.kind_case() != google::protobuf::Value::kNumberValue ||
        !std::isfinite(value.number_value()) || value.number_value() <= 0) {
      return Status::InvalidArgument("calibration_json: simulator." + key +
                                     " must be a positive number");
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

}  // namespace bdx
