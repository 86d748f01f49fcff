// Nearest-signature matching of a measured window's features against a build (paper §6.3,
// DESIGN §1.3).
//
// Method (all choices documented here, none hidden in the code):
//  0. Detection (kIndicesAndEnvelope, when the query carries the AR residual's kurtosis). A
//     local defect shows itself by impacts: they make the prewhitened (AR residual) signal
//     non-Gaussian and put a line at a characteristic frequency in the envelope spectrum.
//     When neither is there (residual kurtosis ≤ `detection_kurtosis` and no BPFO, BPFI or
//     2×BSF line reaching the line threshold of step 4), the answer is "none" whatever the
//     nearest signature: the simulated healthy rows do not carry the real machine's
//     background (a real healthy window's impulse factor and spectral kurtosis lie far from
//     every simulated healthy row's), so distances to them cannot tell healthy from faulty.
//     Otherwise a defect is present and steps 2–4 search the defect rows only. The
//     confidence of a "none" is (detection_kurtosis − κ) / (detection_kurtosis − 3).
//  0b. A looseness (detection on). An impulsive window with no race line whose lines' shaft
//     half orders stand as a comb (ShaftOrderComb::step_orders 0.5, engine/dsp/envelope.h step
//     4) is struck every second shaft turn: a part loose on its fit or mounting does that, no
//     bearing defect does (a ball's impacts come at 2×BSF, a race's at BPFO or BPFI), so the
//     answer is "none" (kImpactsEverySecondTurn), with step 4b's confidence, instead of the
//     ball that step 4b would take the impacts for. A race line still decides (step 4).
//  1. Operating condition. The conditions are searched by shaft speed first: the condition(s)
//     at the speed nearest the query's are taken (when the query names a load, only the
//     condition with the load nearest the query's among them; otherwise all conditions at
//     that speed). When the query's speed lies farther than `exact_rpm_tolerance` from that
//     speed and the build also has a speed on the other side of the query, the nearest
//     condition(s) on that side are merged in as well: the query is bracketed by the two
//     neighbouring speeds and its signature is searched among the rows of both (a
//     nearest-neighbour form of interpolation that needs no assumption about how a feature
//     varies with speed).
//  2. Normalisation. Each feature is transformed (envelope ratios by log, since they are
//     positive ratios spread over decades; indices as they are), then z-scored with the mean
//     and standard deviation of that feature over ALL rows of the build, computed once when
//     the Matcher is built. A feature that is constant over the build carries no information
//     and gets weight 0.
//  3. Distance. The root-mean-square of the z-score differences over the features used by the
//     mode (6 in kPaper, 12 in kIndicesAndEnvelope): d = sqrt(Σ (z_q − z_r)² / n). The
//     nearest row gives the location (its width and depth are refined in step 4c); the range
//     code and its bounds come from the build's range table (code 0 for a healthy row).
//     The lines the rules read (steps 0, 4, 4b, 5) are the window's own envelope lines (its
//     row features, from the analysis band), or, for a window also analysed above the
//     analysis band (MatchQuery::wideband, engine/dsp/wideband.h), those lines when their
//     strongest race line (BPFO, BPFI or 2×BSF) is stronger: a machine that rings its impacts
//     above 4.69 kHz shows its lines there only (MatchResult::lines_from_wideband). Either set's
//     race lines are read as its shaft-order combs left them (ShaftOrderComb,
//     engine/dsp/envelope.h step 4): where impacts every second turn (a looseness) or every
//     turn (a knock, a rub) put lines at the shaft's half or integer orders, one of those inside
//     a race family's slip search is the comb's, not the race's
//     (MatchResult::race_line_on_shaft_comb).
//  4. Envelope arbitration (kIndicesAndEnvelope only). A periodic impact train at a bearing's
//     characteristic frequency is physical evidence of a defect on that surface that no set
//     of dimensionless indices can overrule: when the query's strongest line among BPFI,
//     BPFO and 2×BSF stands out (its ratio is at least `envelope_line_min_ratio`, at least
//     the largest ratio of the same family in any healthy row of the build — that family's
//     noise ceiling measured on healthy signals; per family, since a simulated healthy bearing
//     can show a BPFO line of its own, its balls' varying compliance — and at least
//     `envelope_line_dominance` times each of the other two that is a line itself, i.e.
//     reaches the threshold and its own family's ceiling: a family below them is noise and
//     cannot make the strongest line ambiguous)
//     and the nearest row's location is another one, the line decides: the nearest row of the
//     line's location gives location, width and code, and the confidence is multiplied by
//     `envelope_override_confidence_factor` (the evidence disagreed). `envelope_overridden` in
//     the result says that this happened.
//  4b. Impacts without a race line (detection on): a window that step 0 found impulsive but
//     that shows no line at all is answered with the nearest ball row. A race defect struck
//     by every ball gives a regular train at BPFO or BPFI; a ball defect meets the races only
//     while it faces them, its spin axis wanders and it passes through the load zone at the
//     cage rate, so its train is irregular and 2×BSF is often smeared (Randall & Antoni 2011,
//     §4). Confidence: envelope_override_confidence_factor × (1 − detection_kurtosis / κ).
//     A ball answer without a race line whose f_r line stands out (the threshold and the
//     healthy rows' f_r ceiling) is flagged impacts_at_shaft_rate: once-per-turn impacts are
//     also a loose part's or a rub's, and an inner-race train modulated at f_r with its BPFI
//     smeared looks the same; the answer stands, the flag says what else to check. Likewise an
//     inner-race answer whose BPFI lies on the standing integer comb's orders
//     (ShaftOrderComb::bpfi_on_comb; the 6203's BPFI, 4.95 f_r) is flagged
//     inner_line_on_shaft_comb: a knock every turn makes the same lines in a short window.
//  4c. Size. The width is the median width of the `size_neighbours` rows of the answered
//     location nearest the query (in the searched conditions, same distance as step 3), and
//     [width_low_mm, width_high_mm] the smallest and largest width among them: where the
//     signatures of many widths look alike (the model's 12 kHz indices barely change past
//     ≈ 0.3 mm) one nearest row is a lottery over them, while the neighbours' median is a
//     stable estimate and their spread says how well the width is determined. An outer pit's
//     position is the answer's row's, and its neighbours are rows of that position only: a pit
//     away from the load centre looks like a smaller one at 6:00, and neighbours of several
//     positions would mix the widths of different pits. The interval then also spans every
//     row of that location (any position) within size_interval_distance_factor of its best
//     distance, so that a window no signature fits well (a real machine unlike the model) is
//     not given the neighbours' tight interval; the positions of those rows are the positions
//     spanned. The depth and the range code follow the median width (the code of its
//     interval).
//  4d. Model check. A window's best distance at its answered location is read against the
//     model's own scatter there (model_scatter.h: the `fit_quantile` of the distances at which
//     the rows of one condition and location meet their nearest other row, the largest over the
//     searched conditions): `fit_ratio` = distance / scatter. Above 1 the window lies farther
//     from every signature than the model's own windows do: the model does not describe it
//     (a machine unlike the model), the widths of its nearest rows say nothing about its size,
//     and the size is not determined whatever the interval (MatchResult::size_determined).
//  5. Confidence. With d1 the best distance and d2 the best distance among rows of ANY OTHER
//     location, confidence = 1 − d1 / d2, in [0, 1]: 1 when the query sits on a row and far
//     from every other location, 0 when another location is as close. A build with a single
//     location gives confidence 1 when d1 = 0 and 1 / (1 + d1) otherwise. When the nearest
//     signature and a dominant line (step 4) agree (kIndicesAndEnvelope), the confidence is at
//     least the line's, 1 − max(runner-up line, the family's healthy ceiling) / line: a window
//     far from every row has a small margin between locations, but the line is evidence of its
//     own, and an answer the two agree on is no less sure than one the line decided alone
//     (which gets envelope_override_confidence_factor × the same).
//
// Thread-safety: a Matcher is immutable after construction; Match may be called from any
// number of threads at once. Match allocates nothing but the result's small vectors.
#ifndef BEARINGDX_ENGINE_MATCH_MATCHER_H_
#define BEARINGDX_ENGINE_MATCH_MATCHER_H_

#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "engine/core/location.h"
#include "engine/core/signature.h"
#include "engine/core/status.h"
#include "engine/store/build.h"

namespace bdx {

namespace internal {
struct MatchSearch;  // match_search.h
}  // namespace internal

enum class MatchMode {
  kPaper,               // the six dimensionless indices only (the paper)
  kIndicesAndEnvelope,  // the six indices plus the six envelope-evidence ratios (default)
};

struct MatcherOptions {
  // Within this many rpm of a condition's speed the query is "at" that condition and no
  // bracketing neighbour is merged in.
  double exact_rpm_tolerance = 5.0;
  // Envelope ratios are floored at this before the log transform (a ratio is ≥ 0; a chain
  // that found nothing reports ~1).
  double envelope_floor = 1e-3;
  // Envelope arbitration (see the file comment, step 4). A line ratio is the line's peak over
  // the median of its local background (envelope.h): for a noise-only squared envelope the
  // bins are ~exponential, and the best of the few bins searched lies ~3 medians up (CWRU's
  // healthy baseline gives 1.8–2.6), so 6 is a line, not noise. 0 turns arbitration off.
  double envelope_line_min_ratio = 6.0;
  // The line must exceed each of the other two families that is a line too (step 4) by this
  // factor: harmonics of BPFO and BPFI nearly coincide (3·BPFO lies 0.7 % from 2·BPFI), so a
  // real BPFI train lifts BPFO too.
  double envelope_line_dominance = 1.5;
  // Confidence is multiplied by this when the line overrules the nearest row, in [0, 1].
  double envelope_override_confidence_factor = 0.5;
  // Detection (file comment, step 0): largest kurtosis of the AR residual with which a
  // window without a fault line is answered "none". A Gaussian 1-s window at 12 kHz has
  // kurtosis 3 ± 0.045 (√(24/N)); the CWRU healthy baseline (normal 97, the only healthy
  // recording, 0 hp) gives 3.19 in both of its windows. 3.5 leaves room for other healthy
  // machines and shorter windows (±0.14 at 0.1 s). 0 turns detection off.
  double detection_kurtosis = 3.5;
  // Size (file comment, step 4c): how many nearest rows of the answered location (and outer
  // position) the width is the median of, 1..kMaxSizeNeighbours; 1 = the nearest row's width
  // (the paper). 15 was chosen on held-out simulated windows against the shipped database (new
  // seeds, four speeds, 0.05–1.8 mm; tests/sizing_simulated_test.cc prints the figures). On the
  // shipped grid-9 (outer pits held out at its three positions): range code 94.1 % against
  // 88.2 % for the nearest row, 90.6 % for 3 rows and 84.7 % for 63, mean width error 0.052 mm
  // against 0.057, 0.050 and 0.057 mm (grid-8: 92.3 % against 88.2, 89.9 and 83.4 %). On grid-7
  // (calibration v4, 6:00 only): mean width error 0.048 mm against 0.051 mm for the nearest row,
  // 0.050 for 3 rows and 0.051 for 63, range code 95.2 % against 95.2, 96.0 and 94.4 % (grid-5:
  // 0.049 against 0.067 mm; grid-2 without slip, where 15 was chosen: 0.019 against 0.020 mm,
  // code 95.8 against 97.5 %).
  int size_neighbours = 15;
  static constexpr int kMaxSizeNeighbours = 256;
  // The width interval also spans every row of the answered location whose distance is within
  // this factor of that location's best (searched conditions; >= 1, 1 = the neighbours
  // alone). A window the model describes well (distance near 0) keeps the neighbours'
  // interval; one that no signature fits well — a real machine the model differs from —
  // gets an interval as wide as the widths that fit it nearly as badly, instead of the
  // neighbours' confident agreement on a size the machine may not have (issue 12).
  // 2 is the smallest of 1, 1.25, 1.5, 1.75, 2, 3 whose interval holds the truth in ≥ 80 % of
  // windows simulated by models other than the database's (load, clearance, preload, damping,
  // slip, support, background level within their a-priori ranges; outer pits at every position
  // the build simulates), with 95 % confidence (Wilson's lower bound): on grid-9, with outer
  // pits at 6:00, 3:00 and 12:00, 89.6 %, bound 84.8 % (1.75: 83.0 %, bound 77.4 %; grid-8
  // 89.7 %, bound 84.9 %). 1.75 had
  // been chosen the same way on grid-2, -5, -6 and -7 (6:00 only; grid-7: 91.8 %, bound
  // 86.2 %). Chosen on no recording (tests/sizing_simulated_test.cc).
  double size_interval_distance_factor = 2.0;
  // Model check (file comment, step 4d): the quantile of the model's own scatter a window's
  // distance is read against, in (0, 1); 0 turns the check off. 0.95: 95 % of the model's own
  // windows lie within it, so a window beyond it is answered with an undetermined size where
  // the model's own windows would be 1 in 20. Chosen a priori, on no recording.
  double fit_quantile = 0.95;
  bool IsValid(std::string* error) const;
};

struct MatchQuery {
  double shaft_speed_rpm = 0;  // > 0
  // Extra radial load, N; NaN when unknown (then load does not steer condition choice).
  double radial_load_n = std::numeric_limits<double>::quiet_NaN();
  MatchMode mode = MatchMode::kIndicesAndEnvelope;
  // Kurtosis of the window's AR residual (Features::kurtosis_ar, 3 for Gaussian); NaN:
  // unknown, detection (file comment, step 0) off.
  double residual_kurtosis = std::numeric_limits<double>::quiet_NaN();
  // Thresholds of this query's asset (engine/match/baseline_rule.h) in place of
  // MatcherOptions::detection_kurtosis and envelope_line_min_ratio (same meaning and
  // bounds); NaN: the options' own.
  double detection_kurtosis = std::numeric_limits<double>::quiet_NaN();
  double envelope_line_min_ratio = std::numeric_limits<double>::quiet_NaN();
  // The window's lines from above the analysis band (Features::wideband): the rules read them
  // instead of the row features' lines when their strongest race line is stronger (file
  // comment, step 0). Not analysed (rate 0): the row features' lines.
  WidebandEvidence wideband{};
  // The shaft-order combs of the window's analysis-band lines (Features::shaft_comb): the
  // rules read the race lines as the comb left them (file comment, step 0). Not measured
  // (NaN lines): the lines as they are.
  ShaftOrderComb shaft_comb{};
};

// What decided a result's location.
enum class DecisionBasis {
  kSignature,                // the nearest database row (steps 2–3)
  kEnvelopeLine,             // a dominant envelope line overruled the nearest row (step 4)
  kNoDefectEvidence,         // no impulsive content and no fault line (step 0)
  kImpulsesWithoutRaceLine,  // impulsive, but no line: a ball defect (step 4b)
  kImpactsEverySecondTurn,   // impulsive, no race line, a half-order comb: a looseness (step 0b)
};
// "signature", "envelope_line", "no_defect_evidence", "impulses_without_race_line",
// "impacts_every_second_turn".
const char* DecisionBasisToString(DecisionBasis b);

struct MatchResult {
  Location location = Location::kNone;
  double width_mm = 0;      // size estimate (step 4c), mm; 0 for healthy
  double width_low_mm = 0;  // smallest / largest width of the interval (step 4c), mm
  double width_high_mm = 0;
  double depth_mm = 0;        // of the nearest row (0 for healthy)
  int range_code = 0;         // from the build's range table; 0 healthy
  double range_lower_mm = 0;  // bounds of that code's interval, mm
  double range_upper_mm = 0;
  // The range codes that [width_low_mm, width_high_mm] touches, ascending ({0} for healthy).
  // More than one: the signatures do not tell the size apart across those codes, and the
  // answer's range_code is only the median's.
  std::vector<int> codes_spanned;
  // The answer's distance over the model's own scatter at its location (file comment, step
  // 4d): ≤ 1 the window lies as near the database as the model's own windows do; > 1 the
  // model does not describe it. NaN: not measured (a "none" decided by detection, a location
  // with fewer than two rows, or the check off).
  double fit_ratio = std::numeric_limits<double>::quiet_NaN();
  // One code spanned and, for a defect, a window the model describes.
  bool size_determined() const {
    return codes_spanned.size() == 1 && (location == Location::kNone || !(fit_ratio > 1));
  }
  // Outer answers of a build with outer pits at several positions (BuildSpec::outer_angles_deg):
  // the position of the answer's row, degrees from the load centre (0 = 6:00 under gravity,
  // 90 = 3:00, 180 = 12:00), and the distinct positions among the rows within the interval's
  // distance factor (step 4c), ascending. More than one: the signatures do not tell the
  // position apart, and since a pit away from the load centre looks smaller, the size is
  // uncertain with it. Other answers: 0 and {0}.
  double outer_angle_deg = 0;
  std::vector<double> outer_angles_spanned;
  // Outer answers: the number of distinct outer pit positions among the build's rows (1: the
  // position above is the build's only one, not measured). 0 for other answers.
  int outer_positions_in_build = 0;
  double distance = 0;    // RMS z-score distance to the nearest row (dimensionless)
  double confidence = 0;  // in [0, 1], see the file comment
  // True when the envelope line overruled the nearest row's location (file comment, step 4):
  // the indices and the envelope disagreed.
  bool envelope_overridden = false;
  // True when the rules read the lines from above the analysis band (MatchQuery::wideband).
  bool lines_from_wideband = false;
  // A ball answer with no race line (step 4b) whose lines show the shaft rate f_r reaching
  // the line threshold and the healthy rows' f_r ceiling: impacts once per turn are also what
  // a loose part, a rub or a coupling knock make (and an inner-race defect's train is
  // modulated at f_r), which no signature tells apart. The answer is not changed.
  bool impacts_at_shaft_rate = false;
  // A line that reached the line threshold inside a race family's slip search lay on a
  // standing comb of the shaft's orders (ShaftOrderComb: impacts every second turn, a
  // looseness, or every turn, a knock or a rub) and was not read as a race line (step 0). The
  // answer is then what the other evidence says.
  bool race_line_on_shaft_comb = false;
  // An inner-race answer whose BPFI lies on the standing integer comb of the lines the rules
  // read (ShaftOrderComb::bpfi_on_comb): a knock every turn makes the same lines in a window
  // this short. The answer is not changed.
  bool inner_line_on_shaft_comb = false;
  DecisionBasis basis = DecisionBasis::kSignature;
  // Best distance among rows of each location, indexed by static_cast<int>(Location) − 1
  // (none, inner, outer, ball); +infinity where the searched conditions have no such row.
  std::array<double, 4> best_distance_by_location{};
  // The same over the model's own scatter of each location (step 4d; fit_ratio is the
  // answer's entry): how well the model describes the window as each location. NaN where not
  // measured.
  std::array<double, 4> fit_ratio_by_location{};
  // The conditions searched (their rpm), and which condition/row won.
  std::vector<double> condition_rpms;
  size_t condition_index = 0;  // into build->conditions()
  size_t row_index = 0;        // into that condition's rows
};

class Matcher {
 public:
  // Computes the per-feature normalisation over all rows of `build` (non-null). With options
  // that fail IsValid every Match returns InvalidArgument naming the option.
  explicit Matcher(std::shared_ptr<const Build> build, const MatcherOptions& options = {});

  // InvalidArgument for a non-finite feature or a speed ≤ 0 / non-finite;
  // FailedPrecondition when the build has no rows.
  Status Match(const Indices& indices, const EnvelopeEvidence& envelope, const MatchQuery& query,
               MatchResult* out) const;
  // The same with the query's residual kurtosis taken from `features` when it is NaN, and its
  // wideband lines when the query has none.
  Status Match(const Features& features, const MatchQuery& query, MatchResult* out) const {
    MatchQuery q = query;
    if (std::isnan(q.residual_kurtosis)) q.residual_kurtosis = features.kurtosis_ar;
    if (!q.wideband.analysed()) q.wideband = features.wideband;
    if (std::isnan(q.shaft_comb.bpfo)) q.shaft_comb = features.shaft_comb;
    return Match(features.indices, features.envelope, q, out);
  }

  const Build& build() const { return *build_; }
  const std::shared_ptr<const Build>& build_ptr() const { return build_; }
  // Normalisation in the transformed space (see the file comment), per feature.
  const FeatureVector& feature_mean() const { return mean_; }
  const FeatureVector& feature_inverse_scale() const { return inv_scale_; }

 private:
  // Applies the per-feature transform (log for envelope ratios) in place.
  void Transform(double* f) const;

  // The steps of Match, in the order of the file comment (matcher.cc, match_decision.cc).
  Status CheckQuery(const internal::MatchSearch& search, const MatchQuery& query) const;
  std::vector<size_t> SelectConditions(const MatchQuery& query) const;  // step 1
  void ScanRows(internal::MatchSearch* search, MatchResult* r) const;   // steps 2–3
  bool NoDefectEvidence(const EnvelopeEvidence& envelope, const MatchQuery& query,
                        internal::MatchSearch* search) const;  // step 0
  // basis: kNoDefectEvidence (step 0) or kImpactsEverySecondTurn (step 0b).
  Status AnswerNoDefect(const MatchQuery& query, const internal::MatchSearch& search,
                        DecisionBasis basis, MatchResult* r) const;  // steps 0, 0b
  // The family (0 BPFO, 1 BPFI, 2 2×BSF) of `envelope`'s dominant line (step 4), or -1.
  int DominantLine(const EnvelopeEvidence& envelope, const internal::MatchSearch& search) const;
  // How much `family`'s line stands out: 1 − max(runner-up, its healthy ceiling) / line, in
  // [0, 1] (step 5).
  double LineConfidence(const EnvelopeEvidence& envelope, int family) const;
  // Steps 0b and 4b, which only the impulses decide: how far the residual kurtosis stands above
  // the detection threshold, scaled down like an overruled signature.
  double ImpulseConfidence(const MatchQuery& query, const internal::MatchSearch& search) const;
  void ArbitrateByEnvelope(const EnvelopeEvidence& envelope, internal::MatchSearch* search,
                           MatchResult* r) const;                                       // step 4
  void PreferBallWithoutRaceLine(internal::MatchSearch* search, MatchResult* r) const;  // step 4b
  // Step 4b: sets r->impacts_at_shaft_rate for a ball answer (after step 4c set the location).
  void FlagShaftRateImpacts(const EnvelopeEvidence& lines, const internal::MatchSearch& search,
                            MatchResult* r) const;
  Status AnswerWithSize(internal::MatchSearch* search, MatchResult* r) const;  // step 4c
  // Step 4c's interval widened by size_interval_distance_factor.
  void SizeFromRows(const internal::MatchSearch& search, MatchResult* r) const;  // step 4c
  void SetConfidence(const EnvelopeEvidence& envelope, const MatchQuery& query,
                     const internal::MatchSearch& search, MatchResult* r) const;  // step 5

  std::shared_ptr<const Build> build_;
  MatcherOptions options_;
  std::string invalid_options_;  // why the options given fail IsValid; empty when they pass
  FeatureVector mean_{};
  FeatureVector inv_scale_{};  // 1/σ, or 0 for a constant feature
  // Largest ratio of each line family (BPFO, BPFI, 2×BSF) over the build's healthy rows (0
  // without any): the noise ceiling of that family. Per family, because a healthy
  // bearing can carry a physical line of its own in one family (the varying compliance of the
  // balls passing the load zone, at BPFO) that says nothing about the noise at BPFI or 2×BSF.
  std::array<double, 3> healthy_line_ceiling_{};
  // The same for the shaft-rate line f_r (step 4b's flag).
  double healthy_shaft_ceiling_ = 0;
  // Normalised (transformed, z-scored) features of every row, per condition, row-major.
  std::vector<std::vector<double>> normalised_;
  // The model's own scatter (step 4d) per condition, mode (paper, indices and envelope) and
  // location slot (none, inner, outer, ball); NaN where it is not measured.
  std::vector<std::array<std::array<double, 4>, 2>> scatter_;
  int outer_positions_ = 0;  // distinct outer pit positions among the rows
  // Step 4d: r->fit_ratio_by_location from r->best_distance_by_location (after the row scan).
  void SetFitRatios(const internal::MatchSearch& search, MatchResult* r) const;
};

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_MATCH_MATCHER_H_
