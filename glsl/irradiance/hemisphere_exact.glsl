// Hemisphere lighting, exact: a uniform sky over a uniform ground. C++ twin:
// src/irradiance/hemisphere_exact.cpp. RTR 4th ed. §10.6 (cos theta = n.up, up = +Y):
//   E = pi (L_sky (1 + cos theta) / 2 + L_ground (1 - cos theta) / 2)
uniform vec3 u_sky_radiance;
uniform vec3 u_ground_radiance;
uniform bool u_from_env;
uniform vec3 u_envSkyRadiance;     // precomputed: mean over the upper hemisphere
uniform vec3 u_envGroundRadiance;  // precomputed: mean over the lower hemisphere

vec3 hemisphereExact(vec3 n, vec3 sky, vec3 ground) {
  float c = n.y;
  return PI * (sky * (1.0 + c) * 0.5 + ground * (1.0 - c) * 0.5);
}

vec3 shade(Surface s) {
  return u_from_env ? hemisphereExact(s.normal, u_envSkyRadiance, u_envGroundRadiance)
                    : hemisphereExact(s.normal, u_sky_radiance, u_ground_radiance);
}
