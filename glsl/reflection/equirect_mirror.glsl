// Mirror reflection from an equirectangular map. C++ twin: src/reflection/equirect_mirror.cpp.
// Blinn & Newell 1976; RTR 4th ed. §10.4.1:
//   L = F0 * L_env(r), r = 2(n.v)n - v; seed lat-long: rho = arccos(-r_z), phi = atan2(r_y, r_x)
uniform vec3 u_reflectance;
uniform bool u_filtered;

vec3 equirectMirror(Surface s, bool filtered) {
  vec3 r = reflect(-s.view, s.normal);
  if (!filtered) return environmentRadiance(r, vec3(0.0), vec3(0.0));
  vec3 rx = reflect(-(s.view + s.dVdx), normalize(s.normal + s.dNdx));
  vec3 ry = reflect(-(s.view + s.dVdy), normalize(s.normal + s.dNdy));
  return environmentRadiance(r, rx - r, ry - r);
}

vec3 shade(Surface s) { return u_reflectance * equirectMirror(s, u_filtered); }
