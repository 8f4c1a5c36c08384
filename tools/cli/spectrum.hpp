// Power spectral density of a force record (the paper's Fig. 7, 21, 24):
// Welch's method -- Hann-windowed segments with 50 % overlap, the mean of
// each segment removed, one-sided, density scaling so that the integral of
// the PSD over frequency equals the variance of the record (Parseval).
// FFTW does the transforms.
#pragma once

#include <cstddef>
#include <vector>

namespace levelice::cli {

struct Spectrum {
  std::vector<double> frequency;  ///< Hz, 0 .. fs/2
  std::vector<double> psd;        ///< one-sided, (unit of x)^2 / Hz
  double df = 0;                  ///< frequency resolution, Hz
  int segments = 0;               ///< segments averaged
  /// integral of psd over [f_lo, f_hi) (trapezoids on the grid), unit^2
  double band_power(double f_lo, double f_hi) const;
  /// frequency of the largest psd above f_min, Hz
  double peak_frequency(double f_min) const;
};

/// Welch PSD of `x` sampled at `fs` Hz with segments of `segment_length`
/// samples (clamped to x.size()).  Needs at least 16 samples.
Spectrum welch_psd(const std::vector<double>& x, double fs, std::size_t segment_length);

}  // namespace levelice::cli
