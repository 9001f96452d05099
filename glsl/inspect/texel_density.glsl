// Texel density of a map on the sphere, as a heatmap. C++ twin: src/inspect/texel_density.cpp.
//   colour = turbo((log2(dOmega_texel(n) / (4 pi / texels)) + 2) / 4), as linear radiance
uniform int u_map;  // MAP_* (technique/choices.glsl)

// Texel solid angle where d lands over the map's mean texel solid angle.
float texelDensity(int map, vec3 d) {
  d = normalize(d);
  if (map == MAP_EQUIRECT) return 0.5 * PI * sqrt(max(0.0, 1.0 - d.y * d.y));
  if (map == MAP_CUBE) {
    vec3 a = abs(d);
    float ma = max(a.x, max(a.y, a.z));
    float q = 1.0 / (ma * ma);
    return (6.0 / PI) / (q * sqrt(q));
  }
  if (map == MAP_PARABOLOID) {
    float z = abs(d.z);
    float q = (1.0 - z) / (1.0 + z);
    return 8.0 / (PI * (1.0 + q) * (1.0 + q));
  }
  if (map == MAP_OCTAHEDRAL) {
    float l = length(d / (abs(d.x) + abs(d.y) + abs(d.z)));
    return 1.0 / (PI * l * l * l);
  }
  return 1.0;  // sinusoidal, sphere map, isocube, equal-area octahedral
}

// Turbo colormap polynomial fit (Mikhailov 2019); twin: turbo() in src/core/diff.cpp.
vec3 turbo(float x) {
  x = clamp(x, 0.0, 1.0);
  vec4 v = vec4(1.0, x, x * x, x * x * x);
  vec2 w = v.zw * v.z;
  return clamp(vec3(
      dot(v, vec4(0.13572138, 4.61539260, -42.66032258, 132.13108234)) + dot(w, vec2(-152.94239396, 59.28637943)),
      dot(v, vec4(0.09140261, 2.19418839, 4.84296658, -14.18503333)) + dot(w, vec2(4.27729857, 2.82956604)),
      dot(v, vec4(0.10667330, 12.64194608, -60.58204836, 110.36276771)) + dot(w, vec2(-89.90310912, 27.34824973))),
      0.0, 1.0);
}

// The heatmap's sRGB colour as linear radiance (shown unchanged with tonemap "clamp", exposure 0).
vec3 srgbToLinear(vec3 c) { return mix(c / 12.92, pow((c + 0.055) / 1.055, vec3(2.4)), step(vec3(0.04045), c)); }

vec3 shade(Surface s) { return srgbToLinear(turbo((log2(texelDensity(u_map, s.normal)) + 2.0) / 4.0)); }
