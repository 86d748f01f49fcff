// A bounded copy of what the last FeatureExtractor::Extract computed (engine/core/evidence.h),
// for a person to look at: made only when asked (DiagnoseRequest.include_evidence, diagctl
// simulate --plot), so the chain itself copies nothing.
#ifndef BEARINGDX_ENGINE_DSP_EVIDENCE_H_
#define BEARINGDX_ENGINE_DSP_EVIDENCE_H_

#include <cstddef>
#include <string>

#include "engine/core/evidence.h"
#include "engine/core/signature.h"
#include "engine/core/status.h"
#include "engine/dsp/features.h"

namespace bdx {

struct EvidenceOptions {
  // The envelope spectrum is kept up to this multiple of the highest fault frequency
  // (max of BPFO, BPFI, 2×BSF), capped at the envelope's Nyquist. Default 5.
  double envelope_max_fault_multiple = 5.0;
  // At most this many envelope-spectrum points; more bins are reduced to the largest of each
  // run of bins. Default 2048.
  size_t max_envelope_points = 2048;
  // The waveform excerpt spans this many shaft revolutions... Default 5.
  double waveform_revolutions = 5.0;
  // ... but at most this many samples (at the analysis rate). Default 4096.
  size_t max_waveform_samples = 4096;

  bool IsValid(std::string* error) const;
};

// Copies the evidence of `chain`'s last successful Extract, which gave `features`.
// InvalidArgument (naming the field) for invalid options; FailedPrecondition when the chain
// holds no successful Extract.
Status CollectEvidence(const FeatureExtractor& chain, const Features& features,
                       const EvidenceOptions& options, Evidence* out);

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_DSP_EVIDENCE_H_
