// Ambient Dice: irradiance at the icosahedron's twelve vertices. C++ twin: src/irradiance/ambient_dice.cpp.
// Iwanicki & Sloan, "Ambient Dice", EGSR 2017: six vertex axes a_i, a colour for either side of each,
//   E(n) = sum_i w(n.a_i) C[i, sign(n.a_i)], w(t) = 0.35 t^2 + 0.25 t^4, a_i the icosahedron's 6 vertex axes,
//   C = argmin int |E - sum w C|^2
uniform vec3 u_ambientDice[12];  // slot 2i: the side n.a_i >= 0, 2i + 1 the other (precomputed)

// One vertex up (+Y), five at elevation atan(1/2), azimuth 2 pi k / 5 from +X towards +Z.
vec3 diceAxis(int i) {
  if (i == 0) return vec3(0.0, 1.0, 0.0);
  float phi = 2.0 * PI * float(i - 1) / 5.0;
  float c = 2.0 / sqrt(5.0), y = 1.0 / sqrt(5.0);
  return vec3(c * cos(phi), y, c * sin(phi));
}

float diceWeight(float t) {
  float t2 = t * t;
  return 0.35 * t2 + 0.25 * t2 * t2;
}

vec3 ambientDice(vec3 n) {
  vec3 e = vec3(0.0);
  for (int i = 0; i < 6; ++i) {
    float t = dot(n, diceAxis(i));
    e += diceWeight(t) * u_ambientDice[t >= 0.0 ? 2 * i : 2 * i + 1];
  }
  return e;
}

vec3 shade(Surface s) { return ambientDice(s.normal); }
