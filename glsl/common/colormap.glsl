// A diverging colour map for signed values: blue < 0, white 0, red > 0, as linear radiance.
// C++ twin: src/core/colormap.h. Stops: ColorBrewer RdBu, linear between them in sRGB.
vec3 srgbToLinearColor(vec3 c) { return mix(c / 12.92, pow((c + 0.055) / 1.055, vec3(2.4)), step(vec3(0.04045), c)); }

vec3 divergingSrgb(float t) {
  const vec3 stops[5] = vec3[5](vec3(0.020, 0.188, 0.380), vec3(0.263, 0.576, 0.765), vec3(0.969, 0.969, 0.969),
                                vec3(0.839, 0.376, 0.302), vec3(0.404, 0.000, 0.122));
  float x = (clamp(t, -1.0, 1.0) + 1.0) * 2.0;
  int i = min(int(floor(x)), 3);
  return mix(stops[i], stops[i + 1], x - float(i));
}
vec3 divergingColor(float t) { return srgbToLinearColor(divergingSrgb(t)); }
