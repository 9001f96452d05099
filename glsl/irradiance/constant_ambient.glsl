// Constant ambient: the same irradiance from every direction. C++ twin:
// src/irradiance/constant_ambient.cpp. RTR 4th ed. §10.6 (a material shows c_amb L_A = c_amb E / pi):
//   E = pi L_A, L_A = the environment's mean radiance or given
uniform vec3 u_ambient_radiance;
uniform bool u_from_env;
uniform vec3 u_envMeanRadiance;  // precomputed

vec3 constantAmbient(vec3 la) { return PI * la; }

vec3 shade(Surface s) { return constantAmbient(u_from_env ? u_envMeanRadiance : u_ambient_radiance); }
