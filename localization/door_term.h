#ifndef DOORNAV_LOCALIZATION_DOOR_TERM_H_
#define DOORNAV_LOCALIZATION_DOOR_TERM_H_

// The door term of the importance step (paper Eqs. 5-6) in float, written
// so that GCC vectorises a loop over many of them: no branches, polynomial
// exp, log, cos and sin. Used by DoorParticleFilter; here so tests can check
// each piece against the exact functions.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace doornav::localization {

// Polynomials below are evaluated by Estrin's scheme (pairs, then pairs of
// pairs) rather than Horner's: the door term's latency, not its arithmetic,
// bounds the vectorised loop.

// ln y for normal y > 0 in float, without libm or a division: the exponent
// of y, and ln m for its mantissa m in [1, 2) by a degree-6 polynomial in
// t = m - 1 interpolating at the Chebyshev nodes (absolute error < 2e-6).
[[gnu::always_inline]] inline float FastLog(float y) {
  uint32_t bits;
  std::memcpy(&bits, &y, sizeof bits);
  const int e = static_cast<int>(bits >> 23) - 127;
  bits = (bits & 0x007fffffu) | 0x3f800000u;
  float m;
  std::memcpy(&m, &bits, sizeof m);
  const float t = m - 1.0f, t2 = t * t, t4 = t2 * t2;
  const float p01 = 1.69366266e-6f + 0.999832595f * t;
  const float p23 = -0.497203331f + 0.315041280f * t;
  const float p45 = -0.189019548f + 0.0815231776f * t;
  const float p = (p01 + p23 * t2) + (p45 - 0.0170296106f * t2) * t4;
  return static_cast<float>(e) * 0.69314718f + p;
}

// e^-z for z >= 0 in float (z clamped at 60, ~1e-26, short of the slow
// subnormals): 2^y with y = -z log2(e) split into an integer k and f in
// (-1/2, 1/2], 2^f by its Taylor series to degree 5 (relative error < 3e-6).
[[gnu::always_inline]] inline float FastExpNeg(float z) {
  const float y = -1.44269504f * std::min(z, 60.0f);
  const int k = static_cast<int>(y - 0.5f);  // truncation: ceil(y - 1/2) as y <= 0
  const float f = (y - static_cast<float>(k)) * 0.693147181f, f2 = f * f;
  const float p = ((1.0f + f) + (0.5f + f * (1.0f / 6)) * f2) +
                  ((1.0f / 24) + f * (1.0f / 120)) * (f2 * f2);
  const uint32_t bits = static_cast<uint32_t>(k + 127) << 23;
  float scale;
  std::memcpy(&scale, &bits, sizeof scale);
  return p * scale;
}

// cos a and sin a for |a| <= pi in float: those of a / 2 by their Taylor
// series (to degree 10 and 9: error < 5e-6 at pi / 2), then the double-angle
// formulas.
[[gnu::always_inline]] inline void CosSin(float a, float* c, float* s) {
  const float h = 0.5f * a, h2 = h * h, h4 = h2 * h2, h8 = h4 * h4;
  const float ch = ((1.0f - 0.5f * h2) + (1.0f / 24 - (1.0f / 720) * h2) * h4) +
                   ((1.0f / 40320 - (1.0f / 3628800) * h2) * h8);
  const float sh = h * (((1.0f - (1.0f / 6) * h2) + (1.0f / 120 - (1.0f / 5040) * h2) * h4) +
                        (1.0f / 362880) * h8);
  *c = ch * ch - sh * sh;
  *s = 2.0f * sh * ch;
}

// The distance from a point v (relative to the hinge) to the face of a leaf
// of length len along unit direction u, boards 2 half_thick thick, and
// (d dist / d angle)^2 for the leaf turning about the hinge. Without
// branches: the nearest point of the leaf's centre line is the hinge, a point
// along it or its free end as the projection t falls before, on or beyond it;
// with the clamped projection tc the distance is |v - tc u|, and
// (d dist / d a)^2 = tc^2 s^2 / |v - tc u|^2 for the cross product s (beside
// the leaf |v - tc u| = |s|, leaving the lever arm tc^2). Inside the board the
// distance is 0 (the derivative is kept).
[[gnu::always_inline]] inline void LeafGeometry(float vx, float vy, float ux, float uy, float len,
                                                float half_thick, float* dist, float* dd2) {
  const float t = ux * vx + uy * vy;
  const float s = ux * vy - uy * vx;
  const float tc = std::min(std::max(t, 0.0f), len);
  const float wx = vx - tc * ux, wy = vy - tc * uy;
  const float d2 = wx * wx + wy * wy;
  *dd2 = tc * tc * std::min(1.0f, s * s / std::max(d2, 1e-30f));
  *dist = std::max(0.0f, std::sqrt(d2) - half_thick);
}

// The door term: with var = sigma_hit^2 (1 + x), x = (d dist / d a)^2
// var(a) / sigma_hit^2, and q = dist^2 / (2 var), the end-point model
// log(z_hit sqrt(sigma_hit^2 / var) exp(-q) + z_rand / z_max) (error < 1e-5;
// the static field itself is quantised in steps of ~0.02).
struct DoorTermModel {
  float z_hit = 0, floor = 0, half_thick = 0, inv_sigma2 = 0;
  // log p, and q, for an endpoint dist from the leaf face where dd2 =
  // (d dist / d a)^2 and var = var(a).
  [[gnu::always_inline]] float LogLikelihood(float dist, float dd2, float var, float* q) const {
    // z_hit exp(-q) / sqrt(1 + x): the exponential and the square root are
    // independent, which shortens the chain the loop waits on.
    // One division: r = 1 / (1 + x) gives both q and the square root.
    const float x = dd2 * var * inv_sigma2;
    const float r = 1.0f / (1.0f + x);
    *q = 0.5f * dist * dist * inv_sigma2 * r;
    return FastLog(z_hit * FastExpNeg(*q) * std::sqrt(r) + floor);
  }
};

}  // namespace doornav::localization

#endif  // DOORNAV_LOCALIZATION_DOOR_TERM_H_
