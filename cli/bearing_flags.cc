#include "cli/bearing_flags.h"

namespace bdx {

const std::vector<FlagSpec>& BearingGeometryFlags() {
  static const std::vector<FlagSpec> flags = {
      {"balls", "N", "number of rolling elements"},
      {"ball-diameter-mm", "D", "ball diameter, mm"},
      {"pitch-diameter-mm", "P", "pitch (ball-centre circle) diameter, mm"},
      {"contact-angle-deg", "A", "contact angle, degrees (default 0)"},
      {"bore-mm", "B", "inner-ring bore, mm (default: estimated)"},
      {"outside-diameter-mm", "O", "outer-ring outside diameter, mm (default: estimated)"},
      {"width-mm", "W", "ring width, mm (default: estimated)"}};
  return flags;
}

bool HasBearingGeometryFlags(const ParsedArgs& a) {
  for (const FlagSpec& f : BearingGeometryFlags())
    if (a.Has(f.name)) return true;
  return false;
}

Status BearingFlagValuesFromArgs(const ParsedArgs& a, BearingFlagValues* out) {
  for (const char* required : {"balls", "ball-diameter-mm", "pitch-diameter-mm"}) {
    if (!a.Has(required))
      return Status::InvalidArgument(std::string("--") + required + " is required");
  }
  BearingFlagValues v;
  for (const Status& s : {a.GetInt("balls", 0, 3, 64, &v.num_balls),
                          a.GetDouble("ball-diameter-mm", 0, 1e-3, 1e4, &v.ball_diameter_mm),
                          a.GetDouble("pitch-diameter-mm", 0, 1e-3, 1e5, &v.pitch_diameter_mm),
                          a.GetDouble("contact-angle-deg", 0, 0, 89.9, &v.contact_angle_deg),
                          a.GetDouble("bore-mm", 0, 0, 1e5, &v.bore_mm),
                          a.GetDouble("outside-diameter-mm", 0, 0, 1e5, &v.outside_diameter_mm),
                          a.GetDouble("width-mm", 0, 0, 1e5, &v.width_mm)}) {
    BDX_RETURN_IF_ERROR(s);
  }
  *out = v;
  return Status::Ok();
}

Status BearingGeometryFromFlagValues(const BearingFlagValues& v, const std::string& designation,
                                     BearingGeometry* out, bool* ring_dimensions_estimated) {
  BearingGeometry g;
  g.designation = designation;
  g.num_balls = v.num_balls;
  g.ball_diameter_mm = v.ball_diameter_mm;
  g.pitch_diameter_mm = v.pitch_diameter_mm;
  g.contact_angle_rad = ContactAngleRadFromDeg(v.contact_angle_deg);
  g.bore_mm = v.bore_mm;
  g.outside_diameter_mm = v.outside_diameter_mm;
  g.width_mm = v.width_mm;
  BDX_RETURN_IF_ERROR(CompleteUserBearing(&g, ring_dimensions_estimated));
  *out = g;
  return Status::Ok();
}

}  // namespace bdx
