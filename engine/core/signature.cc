#include "engine/core/signature.h"

#include <algorithm>

namespace bdx {

FeatureVector ToFeatureVector(const Indices& indices, const EnvelopeEvidence& envelope) {
  FeatureVector v{};
  const auto a = indices.AsArray();
  const auto b = envelope.AsArray();
  std::copy(a.begin(), a.end(), v.begin());
  std::copy(b.begin(), b.end(), v.begin() + kIndexFeatureCount);
  return v;
}

void FromFeatureVector(const double* f, Indices* indices, EnvelopeEvidence* envelope) {
  *indices = {f[0], f[1], f[2], f[3], f[4], f[5]};
  *envelope = {f[6], f[7], f[8], f[9], f[10], f[11]};
}

}  // namespace bdx
