// What the mirror techniques share. C++ twin: src/reflection/mirror_common.h / .cpp.
uniform vec3 u_reflectance;
uniform int u_filter;         // FILTER_*
uniform int u_taps;
uniform int u_size;           // map mirrors: texels per face side / map height
uniform float u_mapMaxLevel;  // precomputed: the map's last mip level (map mirrors)

// The `filter` parameter (MirrorFilter in mirror_common.h), FILTER_* of technique/choices.glsl:
//   FILTER_NONE: one lookup at level 0 (aliasing);
//   FILTER_TRILINEAR: one lookup, isotropic LOD from the footprint's solid angle;
//   FILTER_ANISOTROPIC: `taps` lookups along the major axis (GL's anisotropic rule);
//   FILTER_SUPERSAMPLE: taps x taps reflected rays over the pixel.

// Each mirror defines it: the map's radiance towards world direction r for a footprint spanned
// by the direction changes dx, dy (zero: level 0).
vec3 mirrorLookup(vec3 r, vec3 dx, vec3 dy);

// The reflected direction at (a, b) in [-1/2, 1/2]^2 of the pixel (Igehy 1999 differentials).
vec3 footprintDirection(Surface s, float a, float b) {
  vec3 v = normalize(s.view + a * s.dVdx + b * s.dVdy);
  vec3 n = normalize(s.normal + a * s.dNdx + b * s.dNdy);
  return reflect(-v, n);
}

// The mirror reflection filtered over the pixel's footprint (see MirrorFilter).
vec3 filteredMirror(Surface s, int mode, int taps) {  // mode: FILTER_* ("filter" is reserved in GLSL)
  vec3 r = reflect(-s.view, s.normal);
  if (mode == FILTER_NONE) return mirrorLookup(r, vec3(0.0), vec3(0.0));
  vec3 dx = reflect(-(s.view + s.dVdx), normalize(s.normal + s.dNdx)) - r;
  vec3 dy = reflect(-(s.view + s.dVdy), normalize(s.normal + s.dNdy)) - r;
  float pMax = max(length(dx), length(dy));
  if (mode == FILTER_TRILINEAR || !(pMax > 1e-20)) return mirrorLookup(r, dx, dy);
  float k = float(taps);
  vec3 sum = vec3(0.0);
  if (mode == FILTER_ANISOTROPIC) {
    // GL's EXT_texture_filter_anisotropic rule, explicit: taps along the major axis, each with
    // the LOD of a square of side max(major / taps, minor).
    vec3 major = length(dx) >= length(dy) ? dx : dy;
    float pMin = length(cross(dx, dy)) / pMax;
    float side = max(pMax / k, pMin);
    vec3 u = major / pMax;
    vec3 w = normalize(cross(r, u));
    for (int i = 0; i < taps; ++i) {
      float t = (float(i) + 0.5) / k - 0.5;
      sum += mirrorLookup(normalize(r + t * major), u * side, w * side);
    }
    return sum / k;
  }
  for (int j = 0; j < taps; ++j)
    for (int i = 0; i < taps; ++i)
      sum += mirrorLookup(footprintDirection(s, (float(i) + 0.5) / k - 0.5, (float(j) + 0.5) / k - 0.5), dx / k, dy / k);
  return sum / (k * k);
}

// 0.5 log2(footprint / texel solid angle), clamped to the chain.
float footprintLod(float footprint, float texelSolidAngle, float maxLevel) {
  return clamp(0.5 * log2(max(footprint, 1e-20) / texelSolidAngle), 0.0, maxLevel);
}

// A map mirror's lookup: the map's radiance at `where` (a uv in a 2D layout, or the direction the
// cube hardware reads), its LOD from the footprint dx, dy against the texel solid angle there.
vec3 mapMirror(sampler2D map, vec2 where, float texelSolidAngle, vec3 dx, vec3 dy) {
  return textureLod(map, where, footprintLod(length(cross(dx, dy)), texelSolidAngle, u_mapMaxLevel)).rgb;
}
vec3 mapMirror(samplerCube map, vec3 where, float texelSolidAngle, vec3 dx, vec3 dy) {
  return textureLod(map, where, footprintLod(length(cross(dx, dy)), texelSolidAngle, u_mapMaxLevel)).rgb;
}
