// A small damage database for the service tests, built through the database API (never rows
// typed into SQL): the real build generator and FeatureExtractor, fed by a fast synthetic
// "simulator" whose impulse trains sit at each location's characteristic frequency with an
// amplitude growing with the defect width. Fast (about a second) and deterministic.
#ifndef BEARINGDX_TESTS_SERVICE_TEST_DB_H_
#define BEARINGDX_TESTS_SERVICE_TEST_DB_H_

#include <string>
#include <vector>

#include "engine/build/build_generator.h"
#include "engine/core/status.h"
#include "engine/sim/simulate.h"

namespace bdx::testing {

// The synthetic forward model: white noise (0.03 g RMS, seeded by request.seed) plus, per
// defect, decaying 3 kHz bursts at BPFO (outer), BPFI with shaft-rate modulation (inner) or
// 2·BSF (ball), peak 0.2 + 2·width_mm g. Values are rounded to float so that a window sent
// over the wire (float samples) is bit-identical to what the database was built from.
Status SyntheticSimulate(const SimulationRequest& request, std::vector<double>* accel_g);

// The spec of the test build: 6205-2RS at 1797 rpm, widths 0.1:0.5:0.2 mm for inner, outer and
// ball, two healthy rows, 0.5 s per row at 12 kHz.
BuildSpec TestBuildSpec(const std::string& version = "test-build-1");

// Creates `path` (must not exist) holding one complete, active build of TestBuildSpec().
Status MakeTestDatabase(const std::string& path, const std::string& version = "test-build-1");

}  // namespace bdx::testing

#endif  // BEARINGDX_TESTS_SERVICE_TEST_DB_H_
