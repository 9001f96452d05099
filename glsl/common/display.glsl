// Display transform: exposure (EV), tone map, sRGB transfer. GLSL twin of displayTransform() in
// src/core/image.cpp (same operations in the same order); the classroom app shows frames with it
// and tests/view_test.sh checks it against the PNGs `shadelab render` writes.
// u_toneMap follows ToneMap in src/core/image.h: 0 clamp, 1 reinhard, 2 aces.

float srgbEncode(float c) {
  c = clamp(c, 0.0, 1.0);
  return c <= 0.0031308 ? 12.92 * c : 1.055 * pow(c, 1.0 / 2.4) - 0.055;
}

vec3 displayTransform(vec3 x, float exposureEV, int toneMap) {
  x = max(x, vec3(0.0)) * exp2(exposureEV);
  if (toneMap == 1) {
    x = x / (1.0 + x);
  } else if (toneMap == 2) {  // Narkowicz 2015, "ACES Filmic Tone Mapping Curve" (fit of the RRT+ODT)
    x = (x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14);
  }
  return vec3(srgbEncode(x.r), srgbEncode(x.g), srgbEncode(x.b));
}
