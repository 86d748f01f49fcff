#include "engine/core/asset_baseline.h"

namespace bdx {

const std::array<const char*, kBaselineFeatureCount>& BaselineFeatureNames() {
  static const std::array<const char*, kBaselineFeatureCount> kNames = {"impulse_factor",
                                                                        "margin_factor",
                                                                        "mean_frequency",
                                                                        "spectral_skewness",
                                                                        "spectral_kurtosis",
                                                                        "rms_ratio",
                                                                        "bpfo",
                                                                        "bpfi",
                                                                        "bpfi_sidebands",
                                                                        "bsf2",
                                                                        "ftf",
                                                                        "shaft",
                                                                        "kurtosis_residual"};
  return kNames;
}

}  // namespace bdx
