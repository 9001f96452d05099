// Hemisphere lighting, the seed's sine form (Orange Book §12.1, after Boyd, Baker and Taylor).
// C++ twin: src/irradiance/hemisphere_sine.cpp. theta = angle from up (+Y):
//   a = 1 - sin(theta)/2 (theta <= 90 deg), sin(theta)/2 beyond; E = pi (a L_sky + (1 - a) L_ground)
// The seed's second line leaves pi off the ground term; pi multiplies both here (white furnace).
uniform vec3 u_sky_radiance;
uniform vec3 u_ground_radiance;
uniform bool u_from_env;
uniform vec3 u_envSkyRadiance;     // precomputed: mean over the upper hemisphere
uniform vec3 u_envGroundRadiance;  // precomputed: mean over the lower hemisphere

vec3 hemisphereSine(vec3 n, vec3 sky, vec3 ground) {
  float sinTheta = sqrt(max(1.0 - n.y * n.y, 0.0));
  float a = n.y >= 0.0 ? 1.0 - 0.5 * sinTheta : 0.5 * sinTheta;
  return PI * (a * sky + (1.0 - a) * ground);
}

vec3 shade(Surface s) {
  return u_from_env ? hemisphereSine(s.normal, u_envSkyRadiance, u_envGroundRadiance)
                    : hemisphereSine(s.normal, u_sky_radiance, u_ground_radiance);
}
