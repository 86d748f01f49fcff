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

double StrongestRaceLine(const EnvelopeEvidence& e) { return std::max({e.bpfo, e.bpfi, e.bsf2}); }

bool ShaftOrderComb::TookRaceLine(const EnvelopeEvidence& lines, double threshold) const {
  // NaN compares false: an unmeasured comb takes nothing.
  return (lines.bpfo >= threshold && bpfo < threshold) ||
         (lines.bpfi >= threshold && bpfi < threshold) ||
         (lines.bsf2 >= threshold && bsf2 < threshold);
}

EnvelopeEvidence WithoutShaftComb(const EnvelopeEvidence& lines, const ShaftOrderComb& comb) {
  EnvelopeEvidence e = lines;
  // std::min(x, NaN) is x: an unmeasured comb leaves the line as it is.
  e.bpfo = std::min(e.bpfo, comb.bpfo);
  e.bpfi = std::min(e.bpfi, comb.bpfi);
  e.bsf2 = std::min(e.bsf2, comb.bsf2);
  return e;
}

EnvelopeEvidence RuleLines(const EnvelopeEvidence& envelope, const ShaftOrderComb& comb,
                           const WidebandEvidence& wideband, bool* from_wideband) {
  EnvelopeEvidence own = WithoutShaftComb(envelope, comb);
  // NaN never wins: a wideband set is read only when its top line is a number above ours.
  const bool wide = wideband.analysed();
  EnvelopeEvidence high = wide ? WithoutShaftComb(wideband.lines, wideband.shaft_comb) : own;
  const bool use_wide = wide && StrongestRaceLine(high) > StrongestRaceLine(own);
  if (from_wideband != nullptr) *from_wideband = use_wide;
  return use_wide ? high : own;
}

}  // namespace bdx
