// kernels.h: the few dense loops the QP solver spends its time in, four columns at a time.
//
// Written with GCC/Clang vector extensions (two doubles per vector) so that the same source is
// SIMD on x86-64 (SSE2) and aarch64 (NEON), without Eigen's dynamic-size products (which pull in
// heap code). Columns are contiguous runs of `n` doubles, `ld` apart (column-major storage with
// leading dimension ld, or row-major rows). Loads and stores are unaligned-safe (memcpy).
#pragma once

#include <cstring>

namespace fw::qp::detail {

typedef double V2 __attribute__((vector_size(16)));

inline V2 Load2(const double* p) {
  V2 v;
  std::memcpy(&v, p, sizeof(v));
  return v;
}
inline void Store2(double* p, V2 v) { std::memcpy(p, &v, sizeof(v)); }
inline V2 Splat(double a) { return V2{a, a}; }
inline double Sum(V2 v) { return v[0] + v[1]; }

// out[k] = <A(:, k), x> for k in [0, m), each column of length n.
inline void DotColumns(const double* A, int ld, int m, const double* x, int n, double* out) {
  int k = 0;
  for (; k + 4 <= m; k += 4) {
    const double* c0 = A + static_cast<long>(k) * ld;
    const double* c1 = c0 + ld;
    const double* c2 = c1 + ld;
    const double* c3 = c2 + ld;
    V2 s0 = Splat(0.0), s1 = s0, s2 = s0, s3 = s0;
    int i = 0;
    for (; i + 2 <= n; i += 2) {
      const V2 xv = Load2(x + i);
      s0 += Load2(c0 + i) * xv;
      s1 += Load2(c1 + i) * xv;
      s2 += Load2(c2 + i) * xv;
      s3 += Load2(c3 + i) * xv;
    }
    double t0 = Sum(s0), t1 = Sum(s1), t2 = Sum(s2), t3 = Sum(s3);
    for (; i < n; ++i) {
      t0 += c0[i] * x[i];
      t1 += c1[i] * x[i];
      t2 += c2[i] * x[i];
      t3 += c3[i] * x[i];
    }
    out[k] = t0;
    out[k + 1] = t1;
    out[k + 2] = t2;
    out[k + 3] = t3;
  }
  for (; k < m; ++k) {
    const double* c = A + static_cast<long>(k) * ld;
    V2 s = Splat(0.0);
    int i = 0;
    for (; i + 2 <= n; i += 2) s += Load2(c + i) * Load2(x + i);
    double t = Sum(s);
    for (; i < n; ++i) t += c[i] * x[i];
    out[k] = t;
  }
}

// y[0:n] += sum_k a[k] A(:, k) for k in [0, m).
inline void AxpyColumns(const double* A, int ld, int m, const double* a, double* y, int n) {
  int k = 0;
  for (; k + 4 <= m; k += 4) {
    const double* c0 = A + static_cast<long>(k) * ld;
    const double* c1 = c0 + ld;
    const double* c2 = c1 + ld;
    const double* c3 = c2 + ld;
    const V2 a0 = Splat(a[k]), a1 = Splat(a[k + 1]), a2 = Splat(a[k + 2]), a3 = Splat(a[k + 3]);
    int i = 0;
    for (; i + 2 <= n; i += 2) {
      const V2 t = (a0 * Load2(c0 + i) + a1 * Load2(c1 + i)) + (a2 * Load2(c2 + i) + a3 * Load2(c3 + i));
      Store2(y + i, Load2(y + i) + t);
    }
    for (; i < n; ++i) y[i] += (a[k] * c0[i] + a[k + 1] * c1[i]) + (a[k + 2] * c2[i] + a[k + 3] * c3[i]);
  }
  for (; k < m; ++k) {
    const double* c = A + static_cast<long>(k) * ld;
    const V2 av = Splat(a[k]);
    int i = 0;
    for (; i + 2 <= n; i += 2) Store2(y + i, Load2(y + i) + av * Load2(c + i));
    for (; i < n; ++i) y[i] += a[k] * c[i];
  }
}

// A(:, k) -= b[k] w for k in [0, m) (a rank-one update, columns of length n).
inline void Rank1Columns(double* A, int ld, int m, const double* b, const double* w, int n) {
  for (int k = 0; k < m; ++k) {
    double* c = A + static_cast<long>(k) * ld;
    const V2 bv = Splat(b[k]);
    int i = 0;
    for (; i + 2 <= n; i += 2) Store2(c + i, Load2(c + i) - bv * Load2(w + i));
    for (; i < n; ++i) c[i] -= b[k] * w[i];
  }
}

}  // namespace fw::qp::detail
