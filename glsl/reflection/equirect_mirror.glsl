// Mirror reflection from an equirectangular map. C++ twin: src/reflection/equirect_mirror.cpp.
// Blinn & Newell 1976; RTR 4th ed. §10.4.1:
//   L = F0 * L_env(r), r = 2(n.v)n - v; seed lat-long: rho = arccos(-r_z), phi = atan2(r_y, r_x)
#include "reflection/mirror_common.glsl"

// The environment towards r, its LOD from the footprint's edges dx, dy (GL's isotropic rule).
vec3 equirectMirror(vec3 r, vec3 dx, vec3 dy) { return environmentRadiance(r, dx, dy); }

vec3 mirrorLookup(vec3 r, vec3 dx, vec3 dy) { return equirectMirror(r, dx, dy); }

vec3 shade(Surface s) { return u_reflectance * filteredMirror(s, u_filter, u_taps); }
