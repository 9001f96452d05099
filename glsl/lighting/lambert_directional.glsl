// One directional light on a Lambert surface plus constant ambient.
// C++ twin: src/lighting/lambert_directional.cpp. RTR 4th ed. §10.6 and §5.2, f = rho / pi:
//   L_o(v) = c_amb * L_A + (rho / pi) * E_L * max(n.l, 0)
uniform vec3 u_albedo;
uniform vec3 u_light_direction;  // normalised on the CPU
uniform vec3 u_light_irradiance;
uniform vec3 u_ambient_reflectance;
uniform vec3 u_ambient_radiance;
uniform bool u_ambient_from_env;
uniform vec3 u_envMeanRadiance;  // precomputed

vec3 lambertDirectional(vec3 n, vec3 l, vec3 albedo, vec3 irradiance, vec3 ambientReflectance,
                        vec3 ambientRadiance) {
  return ambientReflectance * ambientRadiance + (albedo / PI) * irradiance * max(dot(n, l), 0.0);
}

vec3 shade(Surface s) {
  vec3 la = u_ambient_from_env ? u_envMeanRadiance : u_ambient_radiance;
  return lambertDirectional(s.normal, u_light_direction, u_albedo, u_light_irradiance,
                            u_ambient_reflectance, la);
}
