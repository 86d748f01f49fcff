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

}  // namespace bdx
