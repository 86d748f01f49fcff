// Bearing geometry, the catalog of known designations, and the kinematic (characteristic)
// fault frequencies of Harris, *Rolling Bearing Analysis* (reference/formulas.md).
#ifndef BEARINGDX_ENGINE_CORE_BEARING_H_
#define BEARINGDX_ENGINE_CORE_BEARING_H_

#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/core/status.h"

namespace bdx {

// The bearing an empty designation means (the CWRU drive-end bearing).
inline constexpr char kDefaultBearing[] = "6205-2RS";

// Geometry of a deep-groove (or angular-contact) ball bearing.
struct BearingGeometry {
  std::string designation;            // e.g. "6205-2RS"
  int num_balls = 9;                  // Z
  double ball_diameter_mm = 7.94;     // d
  double pitch_diameter_mm = 39.04;   // D (mean of bore and outside diameter for DGBB)
  double contact_angle_rad = 0.0;     // α; 0 for a radially loaded deep-groove bearing
  double bore_mm = 25.0;              // inner-ring bore
  double outside_diameter_mm = 52.0;  // outer-ring outside diameter
  double width_mm = 15.0;             // axial width of the rings

  // Checks that every field is physically possible; names the field on failure.
  bool IsValid(std::string* error) const;
  // γ = (d/D)·cos α, dimensionless.
  double Gamma() const;
  // Every dimension equal (the designation is not compared).
  bool SameGeometry(const BearingGeometry& o) const {
    return num_balls == o.num_balls && ball_diameter_mm == o.ball_diameter_mm &&
           pitch_diameter_mm == o.pitch_diameter_mm && contact_angle_rad == o.contact_angle_rad &&
           bore_mm == o.bore_mm && outside_diameter_mm == o.outside_diameter_mm &&
           width_mm == o.width_mm;
  }
};

// Ring dimensions for a user who knows only the ball set (Z, d, D, α): fills bore_mm,
// outside_diameter_mm and width_mm from d and D by the proportions of the 62xx deep-groove
// series — radial section (OD − bore)/2 = 1.70·d centred on the pitch circle, width 1.83·d
// (SKF 6203 and 6205 are within 4 % of both). The simulator uses them for the outer ring's
// FE section and mass (engine/sim), so a guessed value shifts its modes: say so to the user.
void EstimateRingDimensions(BearingGeometry* g);
inline constexpr double kEstimatedRadialSectionPerBall = 1.70;  // (OD − bore)/2 ÷ d
inline constexpr double kEstimatedWidthPerBall = 1.83;          // width ÷ d

// A user's bearing made whole, wherever it is given (the AddBearing RPC, bdxtool build-shard's
// flags): the designation checked (1–64 characters, no control characters), each ring
// dimension left 0 estimated (EstimateRingDimensions; *ring_dimensions_estimated says whether
// any was), then IsValid. InvalidArgument "bearing.<field> ..." naming the field; the
// contact angle as contact_angle_deg, the unit users give it in.
Status CompleteUserBearing(BearingGeometry* g, bool* ring_dimensions_estimated);
// α in radians from degrees, the one conversion every path uses (so that a geometry given
// twice in degrees compares SameGeometry).
inline double ContactAngleRadFromDeg(double deg) { return deg / (180.0 / 3.14159265358979323846); }

// Characteristic frequencies, Hz, for a fixed outer ring and a rotating shaft.
struct FaultFrequencies {
  double shaft_hz = 0;  // f_r
  double ftf_hz = 0;    // cage: f_r/2 (1 − γ)
  double bpfo_hz = 0;   // outer race pass: Z f_r/2 (1 − γ)
  double bpfi_hz = 0;   // inner race pass: Z f_r/2 (1 + γ)
  double bsf_hz = 0;    // ball spin: D f_r/(2d) (1 − γ²); a ball defect strikes at 2·BSF
};

FaultFrequencies ComputeFaultFrequencies(const BearingGeometry& g, double shaft_speed_rpm);

// A race line (BPFO, BPFI, 2×BSF) within `tolerance` (relative) of an integer or half order of
// the shaft: there a knock every turn, or a looseness's every second turn, puts a line of its own
// inside the race's slip search (engine/dsp/envelope.h, step 4, says what the chain does then).
struct ShaftOrderCoincidence {
  const char* line = "";    // "BPFO", "BPFI" or "2xBSF"
  double order = 0;         // the line, shaft orders
  double shaft_order = 0;   // the nearest integer or half order
  double relative_gap = 0;  // |order − shaft_order| / order
};
// The coincidences of g's race lines (speed-free: orders), in the order BPFO, BPFI, 2×BSF.
std::vector<ShaftOrderCoincidence> ShaftOrderCoincidences(const BearingGeometry& g,
                                                          double tolerance);

// Finds a catalog bearing by designation (case-insensitive; "" means "6205-2RS").
// NotFound with the list of known designations when absent.
Status FindBearing(std::string_view designation, BearingGeometry* out);
// Every designation the catalog knows, in catalog order.
std::vector<std::string> CatalogDesignations();

// Finds a designation's geometry somewhere (FindBearing: the compiled catalog; diagctl: the
// catalog, then the server's bearings table). NotFound saying where it looked.
using BearingResolver = std::function<Status(std::string_view designation, BearingGeometry* out)>;

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_CORE_BEARING_H_
