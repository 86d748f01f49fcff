// An engine Diagnosis (engine/match/diagnoser.h) as the DiagnoseResponse the protos define.
#ifndef BEARINGDX_SERVER_DIAGNOSE_RESPONSE_H_
#define BEARINGDX_SERVER_DIAGNOSE_RESPONSE_H_

#include "bearingdx/v1/diagnosis.pb.h"
#include "engine/core/status.h"
#include "engine/dsp/features.h"
#include "engine/match/diagnoser.h"

namespace bdx {

// Sets every answer field of `response` from `diagnosis` (not sequence, database_version or
// processing_ms, which are the call's).
void FillDiagnoseResponse(const Diagnosis& diagnosis, bearingdx::v1::DiagnoseResponse* response);

// Sets response->evidence from the chain that produced `diagnosis` (its last Extract; call it
// before the extractor goes back to the pool), with EvidenceOptions' default bounds (the
// limits diagnosis.proto documents for Evidence).
Status FillEvidence(const FeatureExtractor& chain, const Diagnosis& diagnosis,
                    bearingdx::v1::DiagnoseResponse* response);

}  // namespace bdx

#endif  // BEARINGDX_SERVER_DIAGNOSE_RESPONSE_H_
