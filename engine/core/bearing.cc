#include "engine/core/bearing.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <string>
#include <utility>

namespace bdx {
namespace {

// Catalog entries. Ball set from the CWRU data centre's bearing tables (data/cwru/README.md);
// bore, OD and width from SKF's catalogue for the 62xx series.
const std::array<BearingGeometry, 2>& Catalog() {
  static const std::array<BearingGeometry, 2> kCatalog = {{
      {"6205-2RS", 9, 7.94, 39.04, 0.0, 25.0, 52.0, 15.0},
      {"6203-2RS", 8, 6.75, 28.50, 0.0, 17.0, 40.0, 12.0},
  }};
  return kCatalog;
}

std::string Upper(std::string_view s) {
  std::string u(s);
  std::transform(u.begin(), u.end(), u.begin(),
                 [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
  return u;
}

}  // namespace

bool BearingGeometry::IsValid(std::string* error) const {
  auto fail = [error](const char* msg) {
    if (error) *error = msg;
    return false;
  };
  if (num_balls < 3 || num_balls > 64) return fail("num_balls must be in [3, 64]");
  if (!(ball_diameter_mm > 0)) return fail("ball_diameter_mm must be > 0");
  if (!(pitch_diameter_mm > ball_diameter_mm))
    return fail("pitch_diameter_mm must be > ball_diameter_mm");
  if (!(contact_angle_rad >= 0 && contact_angle_rad < M_PI / 2))
    return fail("contact_angle_rad must be in [0, pi/2)");
  if (!(bore_mm > 0 && bore_mm < pitch_diameter_mm - ball_diameter_mm))
    return fail("bore_mm must be in (0, pitch_diameter_mm - ball_diameter_mm)");
  if (!(outside_diameter_mm > pitch_diameter_mm + ball_diameter_mm))
    return fail("outside_diameter_mm must be > pitch_diameter_mm + ball_diameter_mm");
  if (!(width_mm > 0)) return fail("width_mm must be > 0");
  // Balls must fit around the pitch circle without overlapping.
  if (num_balls * ball_diameter_mm >= M_PI * pitch_diameter_mm)
    return fail("num_balls * ball_diameter_mm must be < pi * pitch_diameter_mm");
  return true;
}

double BearingGeometry::Gamma() const {
  return ball_diameter_mm / pitch_diameter_mm * std::cos(contact_angle_rad);
}

Status CompleteUserBearing(BearingGeometry* g, bool* ring_dimensions_estimated) {
  if (g->designation.empty()) return Status::InvalidArgument("bearing.designation is empty");
  for (char c : g->designation) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      return Status::InvalidArgument("bearing.designation holds a control character");
    }
  }
  if (g->designation.size() > 64) {
    return Status::InvalidArgument("bearing.designation is longer than 64 characters");
  }
  // Each unknown ring dimension from the rule; the given ones stay.
  BearingGeometry estimate = *g;
  EstimateRingDimensions(&estimate);
  *ring_dimensions_estimated = false;
  for (auto [given, estimated] : {std::pair{&g->bore_mm, estimate.bore_mm},
                                  std::pair{&g->outside_diameter_mm, estimate.outside_diameter_mm},
                                  std::pair{&g->width_mm, estimate.width_mm}}) {
    if (*given != 0) continue;
    *given = estimated;
    *ring_dimensions_estimated = true;
  }
  std::string error;
  if (!g->IsValid(&error)) {
    if (error.rfind("contact_angle_rad", 0) == 0) error = "contact_angle_deg must be in [0, 90)";
    return Status::InvalidArgument("bearing." + error);
  }
  return Status::Ok();
}

void EstimateRingDimensions(BearingGeometry* g) {
  const double section_mm = kEstimatedRadialSectionPerBall * g->ball_diameter_mm;
  g->bore_mm = g->pitch_diameter_mm - section_mm;
  g->outside_diameter_mm = g->pitch_diameter_mm + section_mm;
  g->width_mm = kEstimatedWidthPerBall * g->ball_diameter_mm;
}

FaultFrequencies ComputeFaultFrequencies(const BearingGeometry& g, double shaft_speed_rpm) {
  const double fr = shaft_speed_rpm / 60.0;
  const double gam = g.Gamma();
  FaultFrequencies f;
  f.shaft_hz = fr;
  f.ftf_hz = fr / 2.0 * (1.0 - gam);
  f.bpfo_hz = g.num_balls * fr / 2.0 * (1.0 - gam);
  f.bpfi_hz = g.num_balls * fr / 2.0 * (1.0 + gam);
  f.bsf_hz = g.pitch_diameter_mm * fr / (2.0 * g.ball_diameter_mm) * (1.0 - gam * gam);
  return f;
}

std::vector<ShaftOrderCoincidence> ShaftOrderCoincidences(const BearingGeometry& g,
                                                          double tolerance) {
  const FaultFrequencies f = ComputeFaultFrequencies(g, 60.0);  // f_r = 1 Hz: orders
  std::vector<ShaftOrderCoincidence> out;
  for (const auto& [name, order] : {std::pair<const char*, double>{"BPFO", f.bpfo_hz},
                                    {"BPFI", f.bpfi_hz},
                                    {"2xBSF", 2 * f.bsf_hz}}) {
    const double nearest = std::round(2 * order) / 2;
    const double gap = std::abs(order - nearest) / order;
    if (nearest >= 1 && gap <= tolerance) out.push_back({name, order, nearest, gap});
  }
  return out;
}

Status FindBearing(std::string_view designation, BearingGeometry* out) {
  const std::string want = designation.empty() ? std::string(kDefaultBearing) : Upper(designation);
  for (const BearingGeometry& g : Catalog()) {
    if (Upper(g.designation) == want) {
      *out = g;
      return Status::Ok();
    }
  }
  std::string known;
  for (const BearingGeometry& g : Catalog()) known += (known.empty() ? "" : ", ") + g.designation;
  return Status::NotFound("unknown bearing '" + std::string(designation) + "' (known: " + known +
                          ")");
}

std::vector<std::string> CatalogDesignations() {
  std::vector<std::string> names;
  for (const BearingGeometry& g : Catalog()) names.push_back(g.designation);
  return names;
}

}  // namespace bdx
