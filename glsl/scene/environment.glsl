// The environment: an equirectangular radiance map, rotated about +Y, sampled with an explicit
// LOD from ray differentials. C++ twin: src/scene/environment.cpp.
#include "mapping/equirect.glsl"
#include "common/texture.glsl"

uniform sampler2D u_env;
uniform vec2 u_envSize;
uniform float u_envMaxLevel;
uniform mat3 u_envFromWorld;

// Radiance arriving from world direction dir; ddx, ddy: its change to the next pixel.
vec3 environmentRadiance(vec3 dir, vec3 ddx, vec3 ddy) {
  vec3 d = u_envFromWorld * dir;
  vec2 uvdx = equirectUvDifferential(d, u_envFromWorld * ddx);
  vec2 uvdy = equirectUvDifferential(d, u_envFromWorld * ddy);
  float lod = lodFromUvDerivatives(uvdx, uvdy, u_envSize, u_envMaxLevel);
  return textureLod(u_env, equirectDirToUv(d), lod).rgb;
}
