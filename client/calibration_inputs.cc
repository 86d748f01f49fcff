#include "client/calibration_inputs.h"

#include <filesystem>

#include "engine/io/file_util.h"

namespace bdx {

int ReadCalibrationInputs(const ParsedArgs& a, const char* name, const BearingResolver& resolve,
                          std::ostream& err, CalibrationInputs* in) {
  if (a.positionals().size() != 1) {
    err << name << "give exactly one MANIFEST.tsv (see --help)\n";
    return kExitUsage;
  }
  if (!a.Has("base")) {
    err << name << "--base CAL.json is required: the healthy calibration to start from "
        << "(diagctl calibrate HEALTHY_FILE --out CAL.json)\n";
    return kExitUsage;
  }
  if (Status s = resolve(a.Get("bearing", kDefaultBearing), &in->bearing); !s.ok()) {
    err << name << "--bearing: " << s.message() << "\n";
    return kExitUsage;
  }
  if (Status s = ReadWholeFile(a.Get("base"), &in->base); !s.ok()) {
    err << name << "--base: " << s.message() << "\n";
    return kExitFailure;
  }
  in->manifest_path = a.positionals()[0];
  if (Status s = ReadManifest(in->manifest_path, &in->entries); !s.ok()) {
    err << name << s.message() << "\n";
    return kExitFailure;
  }
  in->data_dir = a.Get("data-dir", std::filesystem::path(in->manifest_path).parent_path().string());
  return kExitOk;
}

int WriteCalibrationOutputs(const ParsedArgs& a, const char* name, const std::string& calibration,
                            const std::string& summary_json, const std::string& report,
                            std::ostream& out, std::ostream& err) {
  if (a.Has("out")) {
    if (Status s = WriteFileAtomically(a.Get("out"), calibration + "\n"); !s.ok()) {
      err << name << "--out: " << s.message() << "\n";
      return kExitFailure;
    }
  }
  if (a.Has("json")) {
    out << summary_json << "\n";
  } else {
    out << report;
    if (a.Has("out")) out << "wrote " << a.Get("out") << "\n";
  }
  return kExitOk;
}

}  // namespace bdx
