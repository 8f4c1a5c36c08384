#include "spectrum.hpp"

#include "levelice/error.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace levelice::cli {

double Spectrum::band_power(double f_lo, double f_hi) const {
  double p = 0;
  for (std::size_t i = 0; i < psd.size(); ++i) {
    // each bin stands for [f - df/2, f + df/2), the ends for half bins
    const double w = (i == 0 || i + 1 == psd.size()) ? 0.5 * df : df;
    if (frequency[i] >= f_lo && frequency[i] < f_hi) p += psd[i] * w;
  }
  return p;
}

double Spectrum::peak_frequency(double f_min) const {
  double best = -1, f = 0;
  for (std::size_t i = 0; i < psd.size(); ++i)
    if (frequency[i] >= f_min && psd[i] > best) {
      best = psd[i];
      f = frequency[i];
    }
  return f;
}

Spectrum welch_psd(const std::vector<double>& x, double fs, std::size_t segment_length) {
  require(x.size() >= 16, "spectrum", "samples", "needs at least 16 samples, got " + std::to_string(x.size()));
  require(std::isfinite(fs) && fs > 0, "spectrum", "fs", "sampling frequency must be > 0");
  const std::size_t n = std::clamp<std::size_t>(segment_length, 16, x.size());
  const std::size_t hop = n / 2;
  std::vector<double> window(n);
  double wss = 0;  // sum of squared window values
  for (std::size_t i = 0; i < n; ++i) {
    window[i] = 0.5 - 0.5 * std::cos(2 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n));
    wss += window[i] * window[i];
  }
  const std::size_t nf = n / 2 + 1;
  double* in = fftw_alloc_real(n);
  fftw_complex* out = fftw_alloc_complex(nf);
  // FFTW_ESTIMATE: the plan does not depend on timing, so results repeat.
  fftw_plan plan = fftw_plan_dft_r2c_1d(static_cast<int>(n), in, out, FFTW_ESTIMATE);
  Spectrum s;
  s.psd.assign(nf, 0.0);
  for (std::size_t start = 0; start + n <= x.size(); start += hop) {
    double mean = 0;
    for (std::size_t i = 0; i < n; ++i) mean += x[start + i];
    mean /= static_cast<double>(n);
    for (std::size_t i = 0; i < n; ++i) in[i] = (x[start + i] - mean) * window[i];
    fftw_execute(plan);
    for (std::size_t k = 0; k < nf; ++k) s.psd[k] += out[k][0] * out[k][0] + out[k][1] * out[k][1];
    ++s.segments;
  }
  fftw_destroy_plan(plan);
  fftw_free(in);
  fftw_free(out);
  const double scale = 1.0 / (fs * wss * s.segments);
  s.frequency.resize(nf);
  s.df = fs / static_cast<double>(n);
  for (std::size_t k = 0; k < nf; ++k) {
    s.frequency[k] = static_cast<double>(k) * s.df;
    // one-sided: double every bin except DC and (for even n) Nyquist
    const bool single = k == 0 || (n % 2 == 0 && k == nf - 1);
    s.psd[k] *= scale * (single ? 1.0 : 2.0);
  }
  return s;
}

}  // namespace levelice::cli
