// The sphere light's exact irradiance (Snyder 1996), which sphere-light-exact shades with and the
// tests hold to the quadrature. GLSL twin: glsl/scene/lights/sphere.glsl.
#pragma once

namespace shadelab {

// Exact irradiance / L from a sphere of angular radius sigma (sin2Sigma = sin^2 sigma = r^2/d^2)
// whose centre is at angle theta from the normal, horizon clipped (Snyder 1996, in the form of
// Frostbite 2014 §4.7.2). sin2Sigma = 1: on the sphere, a half-space of light, pi (1+cos)/2;
// > 1: inside, pi (light from every direction); <= 0 (zero radius): 0. Double: the 1e-5 test.
double sphereIrradianceExact(double sin2Sigma, double cosTheta);

}  // namespace shadelab
