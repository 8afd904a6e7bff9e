// support_hull.cc: convex hull (monotone chain) and signed point distance of the support region.
#include "firmware/safety/support_hull.h"

#include <cmath>
#include <limits>

namespace fw::safety {
namespace {

// z of (b - a) x (c - a): > 0 for a counter-clockwise turn a -> b -> c.
double Cross(const Vec2& a, const Vec2& b, const Vec2& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

double DistanceToSegment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 d = b - a;
  const double dd = d.squaredNorm();
  double t = dd > 0.0 ? (p - a).dot(d) / dd : 0.0;
  t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
  return (p - (a + t * d)).norm();
}

}  // namespace

Status ConvexHull(const Vec2* points, int n, SupportHull* hull) {
  hull->size = 0;
  if (n < 1 || n > kMaxSupportPoints) return Status::kInvalidInput;
  std::array<Vec2, kMaxSupportPoints> p{};
  for (int i = 0; i < n; ++i) {
    if (!points[i].allFinite()) return Status::kInvalidInput;
    p[static_cast<std::size_t>(i)] = points[i];
  }
  // Insertion sort by (x, y): n <= 16.
  for (int i = 1; i < n; ++i) {
    const Vec2 key = p[static_cast<std::size_t>(i)];
    int j = i - 1;
    while (j >= 0 && (p[static_cast<std::size_t>(j)].x() > key.x() ||
                      (p[static_cast<std::size_t>(j)].x() == key.x() && p[static_cast<std::size_t>(j)].y() > key.y()))) {
      p[static_cast<std::size_t>(j + 1)] = p[static_cast<std::size_t>(j)];
      --j;
    }
    p[static_cast<std::size_t>(j + 1)] = key;
  }
  // Lower then upper chain; at most 2n entries before the final one is dropped.
  std::array<Vec2, 2 * kMaxSupportPoints + 1> h{};
  int k = 0;
  for (int i = 0; i < n; ++i) {
    while (k >= 2 && Cross(h[static_cast<std::size_t>(k - 2)], h[static_cast<std::size_t>(k - 1)], p[static_cast<std::size_t>(i)]) <= 0.0) --k;
    h[static_cast<std::size_t>(k++)] = p[static_cast<std::size_t>(i)];
  }
  const int lower = k + 1;
  for (int i = n - 2; i >= 0; --i) {
    while (k >= lower && Cross(h[static_cast<std::size_t>(k - 2)], h[static_cast<std::size_t>(k - 1)], p[static_cast<std::size_t>(i)]) <= 0.0) --k;
    h[static_cast<std::size_t>(k++)] = p[static_cast<std::size_t>(i)];
  }
  int size = k > 1 ? k - 1 : k;  // the last point repeats the first
  // All points equal: one vertex.
  if (size == 2 && h[0] == h[1]) size = 1;
  for (int i = 0; i < size; ++i) hull->vertex[static_cast<std::size_t>(i)] = h[static_cast<std::size_t>(i)];
  hull->size = size;
  return Status::kOk;
}

double SignedDistance(const SupportHull& hull, const Vec2& p) {
  const int n = hull.size;
  if (n < 1) return -std::numeric_limits<double>::infinity();
  if (n == 1) return -(p - hull.vertex[0]).norm();
  double nearest = std::numeric_limits<double>::infinity();
  bool inside = n >= 3;
  for (int i = 0; i < n; ++i) {
    const Vec2& a = hull.vertex[static_cast<std::size_t>(i)];
    const Vec2& b = hull.vertex[static_cast<std::size_t>((i + 1) % n)];
    nearest = std::fmin(nearest, DistanceToSegment(p, a, b));
    if (Cross(a, b, p) < 0.0) inside = false;  // right of a counter-clockwise edge
  }
  return inside ? nearest : -nearest;
}

}  // namespace fw::safety
