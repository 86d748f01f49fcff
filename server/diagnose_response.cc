#include "server/diagnose_response.h"

#include <cmath>

#include "engine/dsp/evidence.h"
#include "proto/evidence_convert.h"
#include "proto/location_convert.h"

namespace bdx {

namespace pb = bearingdx::v1;

namespace {

pb::DecisionBasis BasisToProto(DecisionBasis basis) {
  switch (basis) {
    case DecisionBasis::kSignature:
      return pb::DECISION_BASIS_SIGNATURE;
    case DecisionBasis::kEnvelopeLine:
      return pb::DECISION_BASIS_ENVELOPE_LINE;
    case DecisionBasis::kNoDefectEvidence:
      return pb::DECISION_BASIS_NO_DEFECT_EVIDENCE;
    case DecisionBasis::kImpulsesWithoutRaceLine:
      return pb::DECISION_BASIS_IMPULSES_WITHOUT_RACE_LINE;
    case DecisionBasis::kImpactsEverySecondTurn:
      return pb::DECISION_BASIS_IMPACTS_EVERY_SECOND_TURN;
  }
  return pb::DECISION_BASIS_UNSPECIFIED;
}

// Unmeasured race lines (NaN) are left unset (0).
void SetShaftComb(const ShaftOrderComb& c, pb::ShaftOrderComb* out) {
  out->set_integer_orders(c.integer_orders);
  out->set_half_orders(c.half_orders);
  out->set_step_orders(c.step_orders);
  out->set_bpfi_on_comb(c.bpfi_on_comb);
  if (!std::isnan(c.bpfo)) out->set_bpfo(c.bpfo);
  if (!std::isnan(c.bpfi)) out->set_bpfi(c.bpfi);
  if (!std::isnan(c.bsf2)) out->set_bsf2(c.bsf2);
}

}  // namespace

void FillDiagnoseResponse(const Diagnosis& diagnosis, pb::DiagnoseResponse* response) {
  const MatchResult& match = diagnosis.match;
  const Features& features = diagnosis.features;
  response->set_location(LocationToProto(match.location));
  response->set_range_code(match.range_code);
  response->set_width_mm(match.width_mm);
  response->set_width_low_mm(match.width_low_mm);
  response->set_width_high_mm(match.width_high_mm);
  response->set_size_determined(match.size_determined());
  if (std::isfinite(match.fit_ratio)) response->set_fit_ratio(match.fit_ratio);
  for (int code : match.codes_spanned) response->add_range_codes_spanned(code);
  if (match.location == Location::kOuterRace) {
    response->set_outer_position_deg(match.outer_angle_deg);
    for (double a : match.outer_angles_spanned) response->add_outer_positions_spanned_deg(a);
    response->set_outer_positions_in_build(match.outer_positions_in_build);
  }
  response->set_range_min_mm(match.range_lower_mm);
  response->set_range_max_mm(match.range_upper_mm);
  response->set_distance(match.distance);
  response->set_confidence(match.confidence);
  response->set_matched_shaft_speed_rpm(diagnosis.matched_shaft_speed_rpm);
  response->set_matched_load_n(diagnosis.matched_load_n);
  pb::Indices* ix = response->mutable_indices();
  ix->set_impulse_factor(features.indices.impulse_factor);
  ix->set_margin_factor(features.indices.margin_factor);
  ix->set_mean_frequency(features.indices.mean_frequency);
  ix->set_spectral_skewness(features.indices.spectral_skewness);
  ix->set_spectral_kurtosis(features.indices.spectral_kurtosis);
  ix->set_rms_ratio(features.indices.rms_ratio);
  pb::EnvelopeEvidence* ev = response->mutable_envelope();
  ev->set_bpfo(features.envelope.bpfo);
  ev->set_bpfi(features.envelope.bpfi);
  ev->set_bpfi_sidebands(features.envelope.bpfi_sidebands);
  ev->set_bsf2(features.envelope.bsf2);
  ev->set_ftf(features.envelope.ftf);
  ev->set_shaft(features.envelope.shaft);
  ev->set_shaft_hz(features.frequencies.shaft_hz);
  ev->set_ftf_hz(features.frequencies.ftf_hz);
  ev->set_bpfo_hz(features.frequencies.bpfo_hz);
  ev->set_bpfi_hz(features.frequencies.bpfi_hz);
  ev->set_bsf_hz(features.frequencies.bsf_hz);
  response->set_ar_order(features.ar_order);
  response->set_eva_filter_length(features.eva_filter_length);
  response->set_kurtosis_input(features.kurtosis_input);
  response->set_kurtosis_enhanced(features.kurtosis_enhanced);
  response->set_kurtosis_residual(features.kurtosis_ar);
  if (features.wideband.analysed()) {
    const WidebandEvidence& w = features.wideband;
    pb::WidebandEvidence* wb = response->mutable_wideband();
    wb->set_sample_rate_hz(w.sample_rate_hz);
    wb->set_band_low_hz(w.band_low_hz);
    wb->set_band_high_hz(w.band_high_hz);
    wb->set_kurtosis_residual(w.kurtosis_residual);
    wb->set_bpfo(w.lines.bpfo);
    wb->set_bpfi(w.lines.bpfi);
    wb->set_bpfi_sidebands(w.lines.bpfi_sidebands);
    wb->set_bsf2(w.lines.bsf2);
    wb->set_ftf(w.lines.ftf);
    wb->set_shaft(w.lines.shaft);
    SetShaftComb(w.shaft_comb, wb->mutable_shaft_comb());
  }
  SetShaftComb(features.shaft_comb, response->mutable_shaft_comb());
  response->set_race_line_on_shaft_comb(match.race_line_on_shaft_comb);
  response->set_inner_line_on_shaft_comb(match.inner_line_on_shaft_comb);
  response->set_lines_from_wideband(match.lines_from_wideband);
  response->set_impacts_at_shaft_rate(match.impacts_at_shaft_rate);
  response->set_evidence_disagrees(match.envelope_overridden);
  response->set_decision_basis(BasisToProto(match.basis));
}

Status FillEvidence(const FeatureExtractor& chain, const Diagnosis& diagnosis,
                    pb::DiagnoseResponse* response) {
  Evidence evidence;
  BDX_RETURN_IF_ERROR(CollectEvidence(chain, diagnosis.features, EvidenceOptions(), &evidence));
  EvidenceToProto(evidence, response->mutable_evidence());
  return Status::Ok();
}

}  // namespace bdx
