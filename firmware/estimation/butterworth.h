// butterworth.h: second-order Butterworth low-pass, discretised by the bilinear transform with
// the cut-off pre-warped (thesis 3.8.2 / Table 3.5: joint velocity filters).
#pragma once

#include "hal/status.h"

namespace fw::estimation {

// Coefficients of y_k = b0 x_k + b1 x_{k-1} + b2 x_{k-2} - a1 y_{k-1} - a2 y_{k-2}.
// Continuous prototype H(s) = wc^2 / (s^2 + sqrt(2) wc s + wc^2); s = (2/T)(z-1)/(z+1) with
// wc = (2/T) tan(pi fc T), so the discrete filter has exactly -3 dB at fc and unit DC gain.
struct BiquadCoefficients {
  double b0 = 1.0, b1 = 0.0, b2 = 0.0;
  double a1 = 0.0, a2 = 0.0;
};

// kOk; kInvalidInput (coefficients of the identity filter) when dt_s or cutoff_Hz is not a
// positive finite number or cutoff_Hz >= the Nyquist frequency 1 / (2 dt_s).
Status DesignButterworth2(double cutoff_Hz, double dt_s, BiquadCoefficients* c);

// One filter channel (direct form I). The first sample primes the state to steady state at
// that value, so a constant input passes without a start-up transient.
class Butterworth2 {
 public:
  void SetCoefficients(const BiquadCoefficients& c) { c_ = c; }
  const BiquadCoefficients& coefficients() const { return c_; }
  void Reset() { primed_ = false; }
  // Returns the filtered value. A non-finite x is not absorbed: the state is kept and the last
  // output returned (the caller flags the input).
  double Step(double x);
  double last() const { return y1_; }

 private:
  BiquadCoefficients c_;
  bool primed_ = false;
  double x1_ = 0.0, x2_ = 0.0, y1_ = 0.0, y2_ = 0.0;
};

}  // namespace fw::estimation
