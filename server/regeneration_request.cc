#include "server/regeneration_request.h"

#include <google/protobuf/util/json_util.h>

#include <cmath>

#include "engine/build/calibrated_spec.h"
#include "engine/core/bearing.h"
#include "proto/location_convert.h"

namespace bdx {
namespace {

namespace pb = bearingdx::v1;

// A defect location of the request (not none, not unspecified).
Status DefectLocationFromProto(int value, Location* out) {
  if (!LocationFromProto(value, out) || *out == Location::kNone) {
    return Status::InvalidArgument(
        "locations: only inner race, outer race and ball are defect locations, got " +
        std::to_string(value));
  }
  return Status::Ok();
}

}  // namespace

void FillRegenerationDefaults(pb::StartRegenerationRequest* r) {
  const BuildSpec defaults;
  if (r->bearing().empty()) r->set_bearing(defaults.bearing);
  if (r->locations_size() == 0) {
    r->add_locations(pb::LOCATION_INNER_RACE);
    r->add_locations(pb::LOCATION_OUTER_RACE);
    r->add_locations(pb::LOCATION_BALL);
  }
  if (r->duration_s() == 0) r->set_duration_s(defaults.duration_s);
  if (r->depth_mm() == 0) r->set_depth_mm(defaults.depth_mm);
  if (r->sample_rate_hz() == 0) r->set_sample_rate_hz(defaults.sample_rate_hz);
  if (r->seed() == 0) r->set_seed(defaults.seed);
  if (!r->has_healthy_rows()) r->set_healthy_rows(defaults.healthy_rows);
  if (r->calibration_json().empty()) r->set_calibration_json("{}");
  r->set_activate(true);
}

Status SpecFromRequest(const pb::StartRegenerationRequest& r, BuildSpec* spec) {
  BuildSpec s;
  // Resolved against the database's bearings by the job manager (NotFound there).
  s.bearing = r.bearing().empty() ? kDefaultBearing : r.bearing();
  s.locations.clear();
  for (int loc : r.locations()) {
    Location l;
    BDX_RETURN_IF_ERROR(DefectLocationFromProto(loc, &l));
    s.locations.push_back(l);
  }
  if (!r.has_widths()) return Status::InvalidArgument("widths: START:STOP:STEP is required");
  s.widths = {r.widths().start_mm(), r.widths().stop_mm(), r.widths().step_mm()};
  s.shaft_speeds_rpm.assign(r.shaft_speed_rpm().begin(), r.shaft_speed_rpm().end());
  if (r.radial_load_n_size() > 1) {
    return Status::InvalidArgument("radial_load_n: at most one load per regeneration, got " +
                                   std::to_string(r.radial_load_n_size()));
  }
  s.radial_load_n = r.radial_load_n_size() == 1 ? r.radial_load_n(0) : 0;
  s.duration_s = r.duration_s();
  s.depth_mm = r.depth_mm();
  s.outer_angles_deg.assign(r.outer_angles_deg().begin(), r.outer_angles_deg().end());
  s.sample_rate_hz = r.sample_rate_hz();
  s.noise_g_rms = r.noise_g_rms();
  s.seed = r.seed();
  s.healthy_rows = r.has_healthy_rows() ? r.healthy_rows() : s.healthy_rows;
  s.version = r.version();
  s.description = r.description();
  s.calibration_json = r.calibration_json().empty() ? "{}" : r.calibration_json();
  std::string error;
  if (!s.IsValid(&error)) return Status::InvalidArgument(error);
  BDX_RETURN_IF_ERROR(ApplyCalibrationBackground(&s));
  *spec = std::move(s);
  return Status::Ok();
}

std::string RequestToJson(const pb::StartRegenerationRequest& request) {
  std::string out;
  google::protobuf::util::JsonPrintOptions options;
  options.preserve_proto_field_names = true;
  (void)google::protobuf::util::MessageToJsonString(request, &out, options);
  return out;
}

Status RequestFromJson(const std::string& json, pb::StartRegenerationRequest* request) {
  request->Clear();
  auto st = google::protobuf::util::JsonStringToMessage(json, request);
  if (!st.ok()) {
    return Status::Corruption("stored regeneration request does not parse: " +
                              std::string(st.message()));
  }
  return Status::Ok();
}

}  // namespace bdx
