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
  out.contact_angle_rad = ContactAngleRadFromDeg(in.contact_angle_deg());
  out.bore_mm = in.bore_mm();
  out.outside_diameter_mm = in.outside_diameter_mm();
  out.width_mm = in.width_mm();
  BDX_RETURN_IF_ERROR(CompleteUserBearing(&out, ring_dimensions_estimated));
  *g = out;
  return Status::Ok();
}

}  // namespace bdx
