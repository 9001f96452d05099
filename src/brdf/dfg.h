// The split sum's DFG table (Karis 2013), computed by the lab: (A, B) of ggx::splitSumDfg over
// n.v and the perceptual roughness, stored at the depth an engine ships it (8-bit as
// glTF-IBL-Sampler, half floats as filament's 128^2 RG16F and three.js's 32^2, or float). Used by
// the GGX split-sum technique and drawn by the dfg-table inspect technique (their twins look it up
// the same way); checked against the quadrature by tests/test_split_sum.cpp.
#pragma once
#include <string>

#include "core/texture.h"

namespace shadelab::dfg {

enum class Depth { Unorm8, Half, Float };
const char* depthName(Depth d);
// The depth depthName() names ("8-bit", "half", "float": the rows' depth choices); Error otherwise.
Depth parseDepth(const std::string& name);
// The value as a texture of that depth holds it: round(x 255) / 255 clamped to [0, 1] (RG8
// UNORM), the nearest half float, or x.
float quantize(float x, Depth d);
// Bytes per texel of a two-channel texture of that depth (RG8, RG16F, RG32F).
int bytesPerTexel(Depth d);

// size x size texels; texel (i, j) holds (A, B, 0) at n.v = i / (size - 1) (u, columns) and
// perceptual roughness j / (size - 1) (v, rows; alpha = roughness^2), quantised to `depth`: the
// first and last texels sit on the domain's edges, so its corners are read exactly. ClampToEdge
// both ways, one level (a lookup is bilinear at level 0). `nodes`: the quadrature's
// (ggx::splitSumDfg k).
Texture2D table(int size, Depth depth, int nodes = 48);
// The texture coordinate of (n.v, roughness) in a table of `size` texels a side: (x (size - 1) +
// 0.5) / size, both clamped to [0, 1], so x = 0 and 1 land on the edge texels' centres. GLSL
// twin: glsl/brdf/dfg.glsl (dfgTableUv).
glm::vec2 tableUv(float nv, float roughness, int size);

}  // namespace shadelab::dfg
