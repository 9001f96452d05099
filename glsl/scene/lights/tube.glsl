// A tube light (a capsule). C++ twin: src/scene/lights/tube.cpp (same names). Its ends are
// vertices 0 and 1; direction is the unit axis (derived).

// Whether the origin lies strictly within radius of the segment L0 + t Ld, t in [0, 1]: inside a
// tube light (Ld = 0: a sphere light).
bool insideCapsule(vec3 L0, vec3 Ld, float radius) {
  float dd = dot(Ld, Ld);
  vec3 x = L0 + (dd > 0.0 ? clamp(-dot(L0, Ld) / dd, 0.0, 1.0) : 0.0) * Ld;
  return dot(x, x) < radius * radius;
}

// RTR 4th ed. §10.1's E_L = L Omega, the capsule's projected area over d^2, at most pi.
vec3 tubeCentreIrradiance(Light L, vec3 p, vec3 n, out vec3 l) {
  vec3 ba = lightVertex(L, 1) - lightVertex(L, 0);
  float len = length(ba);
  vec3 u = len > 0.0 ? ba / len : vec3(0.0, 1.0, 0.0);
  vec3 toLight = L.position - p;
  float d2 = dot(toLight, toLight);
  l = d2 > 1e-20 ? toLight / sqrt(d2) : n;
  float area = PI * L.radius * L.radius + 2.0 * L.radius * len * length(cross(l, u));
  return L.emission * (d2 > 0.0 ? min(area / d2, PI) : (area > 0.0 ? PI : 0.0));
}

// The nearest of the body's and the caps' roots at t > 1e-4 (from inside, the exit).
bool tubeIntersect(Light L, vec3 ro, vec3 rd, out float t, out vec3 radiance) {
  radiance = L.emission;
  t = 0.0;
  if (L.vertexCount != 2 || !(L.radius > 0.0)) return false;
  vec3 a = lightVertex(L, 0);
  vec3 ba = lightVertex(L, 1) - a;
  float len = length(ba);
  vec3 u = len > 0.0 ? ba / len : vec3(0.0, 1.0, 0.0);
  float r2 = L.radius * L.radius;
  float best = -1.0;
  vec3 oa = ro - a;
  float y0 = dot(oa, u);
  float yd = dot(rd, u);
  vec3 op = oa - y0 * u;
  vec3 dp = rd - yd * u;
  float A = dot(dp, dp);
  float B = dot(op, dp);
  float C = dot(op, op) - r2;
  if (A > 1e-12 && B * B - A * C >= 0.0) {
    float s = sqrt(B * B - A * C);
    for (int k = 0; k < 2; ++k) {
      float root = (-B + (k == 0 ? -s : s)) / A;
      float y = y0 + root * yd;
      if (y >= 0.0 && y <= len && root > 1e-4 && (best < 0.0 || root < best)) best = root;
    }
  }
  for (int end = 0; end < 2; ++end) {
    vec3 oc = ro - lightVertex(L, end);
    float b = dot(oc, rd);
    float h = b * b - (dot(oc, oc) - r2);
    if (h < 0.0) continue;
    for (int k = 0; k < 2; ++k) {
      float root = -b + (k == 0 ? -sqrt(h) : sqrt(h));
      float y = dot(oc + root * rd, u);
      bool onCap = end == 0 ? y <= 0.0 : y >= 0.0;
      if (onCap && root > 1e-4 && (best < 0.0 || root < best)) best = root;
    }
  }
  t = best;
  return best > 0.0;
}
