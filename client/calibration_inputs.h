// What the calibrations on a manifest's recordings (diagctl calibrate-faults, calibrate-clearance)
// read before they fit, and how they hand their result back: one MANIFEST.tsv, a healthy --base
// calibration, the bearing; --out written atomically, then the report or its JSON.
#ifndef BEARINGDX_CLIENT_CALIBRATION_INPUTS_H_
#define BEARINGDX_CLIENT_CALIBRATION_INPUTS_H_

#include <ostream>
#include <string>
#include <vector>

#include "cli/command_line.h"
#include "engine/core/bearing.h"
#include "engine/io/manifest.h"

namespace bdx {

struct CalibrationInputs {
  BearingGeometry bearing;             // --bearing [6205-2RS]
  std::string base;                    // --base: the healthy calibration JSON it starts from
  std::string manifest_path;           // the one positional
  std::vector<ManifestEntry> entries;  // its recordings
  std::string data_dir;                // --data-dir, else the manifest's folder
};

// Checks for exactly one MANIFEST.tsv and a --base, resolves --bearing, reads --base and the
// manifest. kExitOk; otherwise writes "<name>: <why>" to err and returns kExitUsage (a usage
// error) or kExitFailure (a file that cannot be read).
int ReadCalibrationInputs(const ParsedArgs& a, const char* name, const BearingResolver& resolve,
                          std::ostream& err, CalibrationInputs* in);

// Writes `calibration` (+ newline) to --out atomically when given, then prints `summary_json`
// with --json, else `report` (and "wrote FILE"). kExitOk, or kExitFailure with the reason.
int WriteCalibrationOutputs(const ParsedArgs& a, const char* name, const std::string& calibration,
                            const std::string& summary_json, const std::string& report,
                            std::ostream& out, std::ostream& err);

}  // namespace bdx

#endif  // BEARINGDX_CLIENT_CALIBRATION_INPUTS_H_
