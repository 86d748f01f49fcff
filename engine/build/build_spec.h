// What a damage database build contains: the grid of defect widths, the locations, the
// operating conditions and the simulated record of every row (BuildSpec), with its validation
// and the canonical JSON stored with the build (and compared when a build is resumed). Needs
// only engine/core (and the AR stability check of engine/sim), so that flag parsing (cli/) and the
// protos' adapters can use it.
#ifndef BEARINGDX_ENGINE_BUILD_BUILD_SPEC_H_
#define BEARINGDX_ENGINE_BUILD_BUILD_SPEC_H_

#include <cstdint>
#include <string>
#include <vector>

#include "engine/core/bearing.h"
#include "engine/core/location.h"
#include "engine/core/range_table.h"
#include "engine/core/status.h"

namespace bdx {

// An inclusive grid START:STOP:STEP of defect widths, mm. Values are start + i·step for
// i = 0.. while ≤ stop (+ a tolerance of step·1e-9 so 0.05:0.7:0.05 ends at 0.7).
struct WidthGrid {
  double start_mm = 0.05;
  double stop_mm = 0.7;
  double step_mm = 0.05;
  bool IsValid(std::string* error) const;
  std::vector<double> Values() const;
  // Parses "0.05:0.7:0.05" (or a single value "0.1"). InvalidArgument saying what is wrong.
  static Status Parse(const std::string& text, WidthGrid* out);
};

// What to build.
struct BuildSpec {
  std::string bearing = kDefaultBearing;  // designation in the database's bearings table
  // Defect locations simulated at every width (kInnerRace, kOuterRace, kBall).
  std::vector<Location> locations = {Location::kInnerRace, Location::kOuterRace, Location::kBall};
  WidthGrid widths;             // defect widths, mm
  double depth_mm = 0.2794;     // defect depth, mm (CWRU EDM: 0.011 inch)
  double defect_angle_deg = 0;  // outer: position from the load centre; inner/ball: phase
  // Positions of the outer pits simulated, degrees from the load centre in [0, 360) (0 = 6:00
  // under gravity, 90 = 3:00, 180 = 12:00): an outer pit away from the load centre strikes
  // softer and looks smaller, so a machine whose pit may sit anywhere needs them all. Every
  // outer width is simulated at each. Empty: one position, defect_angle_deg.
  std::vector<double> outer_angles_deg;
  // The outer positions the grid uses: outer_angles_deg, or {defect_angle_deg} when empty.
  std::vector<double> OuterAngles() const;
  std::vector<double> shaft_speeds_rpm = {1797, 1772, 1750, 1730};  // one condition each
  double radial_load_n = 0;       // extra radial load for every condition, N
  double duration_s = 1.0;        // simulated record length per row, s
  double sample_rate_hz = 12000;  // simulated output rate, Hz
  double noise_g_rms = 0;         // additive background, g RMS
  // AR colouring of that background at sample_rate_hz (SimulationRequest::noise_ar; from the
  // calibration's "background"); empty: white.
  std::vector<double> noise_ar;
  uint64_t seed = 1;                    // base of the per-row seeds
  int healthy_rows = 2;                 // healthy (no defect) rows per condition, distinct seeds
  std::string version;                  // build version; empty: "<bearing>-<UTC timestamp>"
  std::string calibration_json = "{}";  // calibration applied (recorded with the build)
  std::string description;              // free text stored with the build (not in ToJson)
  RangeTable range_table = RangeTable::PaperDefault();

  bool IsValid(std::string* error) const;
  // Canonical JSON of every field that changes the rows (not `version`): stored with the
  // build, compared on resume.
  std::string ToJson() const;
  // Number of rows the spec produces: conditions × (healthy + locations × widths, outer
  // counted once per outer angle); with
  // shard_count > 1, the rows of shard `shard_index` only.
  int64_t RowCount(int shard_index = 0, int shard_count = 1) const;
};

// The version of a sharded build: spec.version, or when empty "<bearing>-<16 hex digits of a
// hash of spec.ToJson()>", the same in every shard process of one spec. The shard builds
// themselves are named "<version>.shard-<index>-of-<count>".
std::string ShardedBuildVersion(const BuildSpec& spec);

// A number as the spec's JSON writes it (%.17g: it reads back bit for bit), and as messages
// show it (%.6g: "0.3", not "0.29999999999999999").
std::string SpecNumber(double v);
// A JSON string literal (quotes, backslashes and control characters escaped), as the spec's
// JSON writes strings.
std::string JsonString(const std::string& v);
std::string ShortNumber(double v);

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_BUILD_BUILD_SPEC_H_
