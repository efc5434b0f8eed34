// Harmonics over the last period (spectrum.hpp).
#include "report/spectrum.hpp"

#include <unsupported/Eigen/FFT>

#include <algorithm>
#include <cmath>
#include <complex>

namespace upanel::report {

namespace {
/// Steps per period may differ from a whole number by this fraction of a step (round-off of
/// dt and the rate); beyond it the window would not hold one period and harmonics would leak.
constexpr double kPeriodTolerance = 1e-3;
/// Samples must be equally spaced to this fraction of the step.
constexpr double kSpacingTolerance = 1e-6;
}  // namespace

Harmonics last_period_harmonics(const std::vector<double>& time, const std::vector<double>& value, double base_hz,
                                int max_harmonic) {
  Harmonics h;
  const std::size_t n = std::min(time.size(), value.size());
  if (!(base_hz > 0.0) || n < 4) {
    h.problem = "fewer than 4 samples";
    return h;
  }
  const double dt = time[n - 1] - time[n - 2];
  if (!(dt > 0.0)) {
    h.problem = "time does not increase";
    return h;
  }
  const double per_period = 1.0 / (base_hz * dt);
  const long m = std::lround(per_period);
  if (std::abs(per_period - static_cast<double>(m)) > kPeriodTolerance) {
    h.problem = "a period (" + std::to_string(per_period) + " steps) is not a whole number of steps";
    return h;
  }
  if (m < 4 || static_cast<std::size_t>(m) > n) {
    h.problem =
        "the run is shorter than one period (" + std::to_string(m) + " steps, " + std::to_string(n) + " written)";
    return h;
  }
  const std::size_t first = n - static_cast<std::size_t>(m);
  for (std::size_t i = first + 1; i < n; ++i)
    if (std::abs(time[i] - time[i - 1] - dt) > kSpacingTolerance * dt) {
      h.problem = "unequal time steps in the last period";
      return h;
    }
  std::vector<double> x(value.begin() + static_cast<std::ptrdiff_t>(first),
                        value.begin() + static_cast<std::ptrdiff_t>(n));
  for (double v : x)
    if (!std::isfinite(v)) {
      h.problem = "non-finite values in the last period";
      return h;
    }
  Eigen::FFT<double> fft;
  std::vector<std::complex<double>> spectrum;
  fft.fwd(spectrum, x);
  const int top = std::min<int>(max_harmonic, static_cast<int>(m / 2));
  const double t0 = time[first];
  for (int k = 0; k <= top; ++k) {
    // x_j = sum a_k cos(2 pi k j / M + phi_k): X_k = (M/2) a_k e^{i phi_k} for 0 < k < M/2;
    // the phase is referred to t = 0, not to the window's start.
    const std::complex<double> c = spectrum[static_cast<std::size_t>(k)];
    const double scale = (k == 0 || 2 * k == m) ? 1.0 / static_cast<double>(m) : 2.0 / static_cast<double>(m);
    h.amplitude.push_back(scale * std::abs(c));
    h.phase.push_back(std::arg(c) - 2.0 * M_PI * k * base_hz * t0);
  }
  h.samples = static_cast<int>(m);
  h.window_start = time[first];
  h.window_end = time[n - 1] + dt;
  return h;
}

}  // namespace upanel::report
