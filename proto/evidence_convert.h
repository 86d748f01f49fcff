// engine Evidence (engine/core/evidence.h) <-> bearingdx.v1.Evidence: diagd sends it, diagctl
// plots what it received. Samples travel as float (their precision is a plot's).
#ifndef BEARINGDX_PROTO_EVIDENCE_CONVERT_H_
#define BEARINGDX_PROTO_EVIDENCE_CONVERT_H_

#include "bearingdx/v1/diagnosis.pb.h"
#include "engine/core/evidence.h"

namespace bdx {

void EvidenceToProto(const Evidence& evidence, bearingdx::v1::Evidence* out);
void EvidenceFromProto(const bearingdx::v1::Evidence& evidence, Evidence* out);

}  // namespace bdx

#endif  // BEARINGDX_PROTO_EVIDENCE_CONVERT_H_
