// Harmonics of a periodic signal (a rotor's probe over its last revolution): the report's
// probe spectra. Built on Eigen's FFT module (kissfft).
#pragma once

#include <string>
#include <vector>

namespace upanel::report {

/// Amplitudes and phases of the harmonics n * base_hz, n = 0..max, of a signal over its last
/// whole period.
struct Harmonics {
  std::vector<double> amplitude;                ///< [n]: |a_n| (n = 0: the mean), in the signal's unit
  std::vector<double> phase;                    ///< [n]: of cos(2 pi n f t + phase) [rad]
  int samples = 0;                              ///< samples in the window (one period)
  double window_start = 0.0, window_end = 0.0;  ///< [s]
  std::string problem;                          ///< why there are none: too few samples, uneven steps, no whole period
};

/// The harmonics of `value` sampled at `time` (ascending, equally spaced to 1e-6 relative)
/// over its last whole period 1 / base_hz: the last M samples with M dt = 1 / base_hz to within
/// kPeriodTolerance of a step, so harmonics n * base_hz fall on bins exactly. max_harmonic is
/// capped by the Nyquist limit M/2.
[[nodiscard]] Harmonics last_period_harmonics(const std::vector<double>& time, const std::vector<double>& value,
                                              double base_hz, int max_harmonic);

}  // namespace upanel::report
