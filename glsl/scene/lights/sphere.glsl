// A sphere light: the seed's E_L at its centre and the exact horizon-clipped irradiance.
// C++ twin: src/scene/lights/sphere.cpp (same names).

// RTR 4th ed. §10.1: E_L = pi r^2/d^2 L (r^2/d^2 capped at 1 on or inside the sphere).
vec3 sphereCentreIrradiance(Light L, vec3 p, vec3 n, out vec3 l) {
  vec3 toLight = L.position - p;
  float d2 = dot(toLight, toLight);
  l = d2 > 1e-20 ? toLight / sqrt(d2) : n;
  float r2 = L.radius * L.radius;
  return PI * L.emission * (d2 > r2 ? r2 / d2 : (r2 > 0.0 ? 1.0 : 0.0));
}

bool sphereIntersect(Light L, vec3 ro, vec3 rd, out float t, out vec3 radiance) {
  radiance = L.emission;
  return intersectSphere(ro, rd, L.position, L.radius, t);
}

// atan(z) to about 1 ulp relative, for the sphere's terminator: Mesa's atan is a polynomial whose
// slope at 0 is 0.99998 (2e-5 relative) and its acos is worse (2e-4 near 1); Snyder's form
// cancels its terms there (E is O(eps^1.5) from O(eps^0.5) terms), which multiplies those
// errors (up to 100% off where E < 1e-2 of its peak). Reduced to |z| <= tan(pi/8), then the
// Taylor series to z^19 (remainder < 3e-9 |z|).
float atanSeries(float z) {
  float z2 = z * z;
  float r = -1.0 / 19.0;
  r = 1.0 / 17.0 + z2 * r;
  r = -1.0 / 15.0 + z2 * r;
  r = 1.0 / 13.0 + z2 * r;
  r = -1.0 / 11.0 + z2 * r;
  r = 1.0 / 9.0 + z2 * r;
  r = -1.0 / 7.0 + z2 * r;
  r = 1.0 / 5.0 + z2 * r;
  r = -1.0 / 3.0 + z2 * r;
  r = 1.0 + z2 * r;
  return z * r;
}
float atanAccurate(float z) {
  float a = abs(z);
  float q = a > 1.0 ? 1.0 / a : a;
  float t = q > 0.41421356 ? 0.25 * PI + atanSeries((q - 1.0) / (q + 1.0)) : atanSeries(q);
  return sign(z) * (a > 1.0 ? 0.5 * PI - t : t);
}
// atan(y, x) for y >= 0 (an angle in [0, pi]), through atanAccurate.
float atan2Accurate(float y, float x) {
  if (x > 0.0) return atanAccurate(y / x);
  if (x == 0.0) return 0.5 * PI;
  return PI - atanAccurate(y / -x);
}

// Snyder 1996, "Area light sources for real-time graphics"; Frostbite 2014 §4.7.2 form.
// acos(y) as atan(sqrt((1 - y)(1 + y)), y) and both atans through atanAccurate (see there).
float sphereIrradianceExact(float sin2Sigma, float cosTheta) {
  if (!(sin2Sigma > 0.0)) return 0.0;
  if (sin2Sigma > 1.0) return PI;
  if (sin2Sigma == 1.0) return PI * (1.0 + cosTheta) / 2.0;
  if (cosTheta * cosTheta > sin2Sigma) return PI * sin2Sigma * max(cosTheta, 0.0);
  float sinTheta = sqrt(max(1.0 - cosTheta * cosTheta, 0.0));
  float x = max(sqrt(1.0 / sin2Sigma - 1.0), 1e-7);
  float y = clamp(-x * cosTheta / sinTheta, -1.0, 1.0);
  float q = sqrt((1.0 - y) * (1.0 + y));
  float s = sinTheta * q;
  return max((cosTheta * atan2Accurate(q, y) - x * s) * sin2Sigma + atanAccurate(s / x), 0.0);
}
