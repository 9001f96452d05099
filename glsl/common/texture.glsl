// GL's isotropic LOD from texture-coordinate derivatives (GL 4.6 spec eq. 8.7), computed in the
// shader and passed to textureLod so that the GPU and the CPU twin (src/core/texture.cpp) pick
// the same level.
float lodFromUvDerivatives(vec2 dx, vec2 dy, vec2 size, float maxLevel) {
  float rho = max(length(dx * size), length(dy * size));
  return clamp(log2(max(rho, 1e-8)), 0.0, maxLevel);
}
