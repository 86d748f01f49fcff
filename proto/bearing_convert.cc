#include "proto/bearing_convert.h"

#include <cmath>
#include <string>

namespace bdx {
namespace {

constexpr double kDegPerRad = 180.0 / M_PI;

}  // namespace

void BearingToProto(const BearingGeometry& g, bearingdx::v1::Bearing* out) {
  out->set_designation(g.designation);
  out->set_num_balls(g.num_balls);
  out->set_ball_diameter_mm(g.ball_diameter_mm);
  out->set_pitch_diameter_mm(g.pitch_diameter_mm);
  out->set_contact_angle_deg(g.contact_angle_rad * kDegPerRad);
  out->set_bore_mm(g.bore_mm);
  out->set_outside_diameter_mm(g.outside_diameter_mm);
  out->set_width_mm(g.width_mm);
}

Status BearingFromProto(const bearingdx::v1::Bearing& in, BearingGeometry* g,
                        bool* ring_dimensions_estimated) {
  BearingGeometry out;
  out.designation = in.designation();
  out.num_balls = in.num_balls();
  out.ball_diameter_mm = in.ball_diameter_mm();
  out.pitch_diameter_mm = in.pitch_diameter_mm();
  out.contact_angle_rad = in.contact_angle_deg() / kDegPerRad;
  if (out.designation.empty()) return Status::InvalidArgument("bearing.designation is empty");
  for (char c : out.designation) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      return Status::InvalidArgument("bearing.designation holds a control character");
    }
  }
  if (out.designation.size() > 64) {
    return Status::InvalidArgument("bearing.designation is longer than 64 characters");
  }
  // Each unknown ring dimension from the rule; the given ones stay.
  BearingGeometry estimate = out;
  EstimateRingDimensions(&estimate);
  *ring_dimensions_estimated = false;
  auto pick = [&](double given, double estimated) {
    if (given != 0) return given;
    *ring_dimensions_estimated = true;
    return estimated;
  };
  out.bore_mm = pick(in.bore_mm(), estimate.bore_mm);
  out.outside_diameter_mm = pick(in.outside_diameter_mm(), estimate.outside_diameter_mm);
  out.width_mm = pick(in.width_mm(), estimate.width_mm);
  std::string error;
  if (!out.IsValid(&error)) {
    // IsValid names the engine field; the proto's differ only for the contact angle.
    if (error.rfind("contact_angle_rad", 0) == 0) {
      error = "contact_angle_deg must be in [0, 90)";
    }
    return Status::InvalidArgument("bearing." + error);
  }
  *g = out;
  return Status::Ok();
}

}  // namespace bdx
