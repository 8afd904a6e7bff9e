// support_hull.h: the support region of thesis 4.3.4: the convex hull of the supporting foot
// corners in the ground plane, and the signed distance of a point to it.
#pragma once

#include <array>

#include "hal/status.h"
#include "firmware/core/types.h"

namespace fw::safety {

inline constexpr int kMaxSupportPoints = 16;

// A convex polygon, vertices counter-clockwise (world x forward, y left, seen from above), no
// three collinear. Fewer than three vertices: a point or a segment (a degenerate support).
struct SupportHull {
  std::array<Vec2, kMaxSupportPoints> vertex{};
  int size = 0;
};

// Convex hull of points[0..n) (Andrew's monotone chain; collinear points dropped). kOk;
// kInvalidInput for n < 1, n > kMaxSupportPoints or non-finite points (hull empty).
Status ConvexHull(const Vec2* points, int n, SupportHull* hull);

// Signed distance of p to the hull, m: positive inside (distance to the nearest edge), negative
// outside (minus the distance to the polygon). A point or segment hull has no inside: always
// minus the distance to it. An empty hull gives -infinity.
double SignedDistance(const SupportHull& hull, const Vec2& p);

}  // namespace fw::safety
