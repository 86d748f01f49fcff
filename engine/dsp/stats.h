// Moments of a sampled signal, used by every stage of the chain.
#ifndef BEARINGDX_ENGINE_DSP_STATS_H_
#define BEARINGDX_ENGINE_DSP_STATS_H_

#include <array>
#include <cstddef>
#include <vector>

namespace bdx {

double Mean(const double* x, size_t n);
// Root-mean-square about the mean (population standard deviation); 0 when n == 0.
double StandardDeviation(const double* x, size_t n);
// Kurtosis E[(x − μ)⁴] / E[(x − μ)²]², 3 for a Gaussian, 1.5 for a sine; 0 when n < 2 or the
// signal is constant.
double Kurtosis(const double* x, size_t n);
// The same from the raw sums Σx, Σx², Σx³, Σx⁴ of n samples (one pass, no stored signal):
// exact algebra, accurate while |mean| ≪ standard deviation (a mean-removed or filtered signal).
double KurtosisFromRawSums(const double* raw_sums, size_t n);
// Subtracts the mean in place; returns it.
double RemoveMean(double* x, size_t n);
// Median of the values that are not NaN, infinities included (the mean of the two middle ones
// for an even count); NaN when there is none.
double Median(std::vector<double> values);
// Median of the finite values; NaN when there is none.
double FiniteMedian(std::vector<double> values);
// Running median: out[i] is the FiniteMedian of x[i − half_width … i + half_width], the window
// cut at the ends. Keeps a spectrum's continuous part and drops lines narrower than the window.
std::vector<double> RunningMedian(const std::vector<double>& x, size_t half_width);
// FiniteMedian of each column of rows[0..count) (all NaN when count is 0).
template <size_t N>
std::array<double, N> ColumnMedians(const std::array<double, N>* rows, size_t count) {
  std::array<double, N> out;
  std::vector<double> column(count);
  for (size_t k = 0; k < N; ++k) {
    for (size_t i = 0; i < count; ++i) column[i] = rows[i][k];
    out[k] = FiniteMedian(column);
  }
  return out;
}

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_DSP_STATS_H_
