// A directional light: irradiance E from one direction. C++ twin: src/scene/lights/directional.cpp.

vec3 directionalCentreIrradiance(Light L, vec3 p, vec3 n, out vec3 l) {
  l = L.direction;
  return L.emission;
}
