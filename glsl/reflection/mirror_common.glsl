// What the map mirror techniques share. C++ twin: src/reflection/mirror_common.cpp.
uniform float u_mapMaxLevel;  // precomputed: the map's last mip level

struct Reflection { vec3 r; float footprint; };

// Reflection with ray differentials (Igehy 1999); footprint |dR/dx x dR/dy| in steradians.
Reflection mirrorReflection(Surface s, bool filtered) {
  vec3 r = reflect(-s.view, s.normal);
  if (!filtered) return Reflection(r, 0.0);
  vec3 rx = reflect(-(s.view + s.dVdx), normalize(s.normal + s.dNdx));
  vec3 ry = reflect(-(s.view + s.dVdy), normalize(s.normal + s.dNdy));
  return Reflection(r, length(cross(rx - r, ry - r)));
}

// 0.5 log2(footprint / texel solid angle), clamped to the chain.
float footprintLod(float footprint, float texelSolidAngle, float maxLevel) {
  return clamp(0.5 * log2(max(footprint, 1e-20) / texelSolidAngle), 0.0, maxLevel);
}
