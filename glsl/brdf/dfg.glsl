// The split sum's DFG table as the shaders read it. C++ twin: src/brdf/dfg.cpp (tableUv): texel
// i of n holds x = i / (n - 1), so x = 0 and 1 land on the edge texels' centres.
vec2 dfgTableUv(float nv, float roughness, vec2 size) {
  return (clamp(vec2(nv, roughness), 0.0, 1.0) * (size - 1.0) + 0.5) / size;
}
