// butterworth.cc: second-order Butterworth design (bilinear, pre-warped) and its filter step.
#include "firmware/estimation/butterworth.h"

#include <cmath>
#include <numbers>

namespace fw::estimation {

Status DesignButterworth2(double cutoff_Hz, double dt_s, BiquadCoefficients* c) {
  *c = BiquadCoefficients{};
  if (!std::isfinite(cutoff_Hz) || !std::isfinite(dt_s) || !(dt_s > 0.0) || !(cutoff_Hz > 0.0) ||
      !(cutoff_Hz * dt_s < 0.5)) {
    return Status::kInvalidInput;
  }
  // K = wc T / 2 with the pre-warped wc: K = tan(pi fc T).
  const double k = std::tan(std::numbers::pi * cutoff_Hz * dt_s);
  const double k2 = k * k;
  const double norm = 1.0 / (1.0 + std::numbers::sqrt2 * k + k2);
  c->b0 = k2 * norm;
  c->b1 = 2.0 * c->b0;
  c->b2 = c->b0;
  c->a1 = 2.0 * (k2 - 1.0) * norm;
  c->a2 = (1.0 - std::numbers::sqrt2 * k + k2) * norm;
  return Status::kOk;
}

double Butterworth2::Step(double x) {
  if (!std::isfinite(x)) return y1_;
  if (!primed_) {
    x1_ = x2_ = y1_ = y2_ = x;
    primed_ = true;
  }
  const double y = c_.b0 * x + c_.b1 * x1_ + c_.b2 * x2_ - c_.a1 * y1_ - c_.a2 * y2_;
  x2_ = x1_;
  x1_ = x;
  y2_ = y1_;
  y1_ = y;
  return y;
}

}  // namespace fw::estimation
