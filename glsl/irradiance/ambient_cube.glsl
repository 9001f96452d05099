// Valve's ambient cube (McTaggart 2004, "Half-Life 2 / Source Shading"; common_vertexlitgeneric_dx9.h).
// C++ twin: src/irradiance/ambient_cube.cpp. Faces +X, -X, +Y, -Y, +Z, -Z:
//   E(n) = n_x^2 C[+-x] + n_y^2 C[+-y] + n_z^2 C[+-z], C[k] = sum L max(0, a_k.w) dOmega
uniform vec3 u_ambientCube[6];  // precomputed

vec3 ambientCube(vec3 n) {
  vec3 n2 = n * n;
  return n2.x * u_ambientCube[n.x < 0.0 ? 1 : 0] + n2.y * u_ambientCube[n.y < 0.0 ? 3 : 2] +
         n2.z * u_ambientCube[n.z < 0.0 ? 5 : 4];
}

vec3 shade(Surface s) { return ambientCube(s.normal); }
