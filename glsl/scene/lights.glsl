// The scene's lights as uniform arrays set by the renderer (C++: packLights() in
// src/scene/lights.cpp), and the dispatch by kind. Each kind's functions are in
// glsl/scene/lights/<name>.glsl (C++ twin: src/scene/lights/<name>.cpp, same names);
// scene/light_kinds.glsl is generated from the kinds' list (src/scene/light_kinds.h).
#include "common/constants.glsl"

const int MAX_LIGHTS = 8;           // kMaxLights in src/scene/lights.h
const int MAX_LIGHT_VERTICES = 8;   // kMaxLightVertices
const int LIGHT_VERTEX_SLOTS = 64;  // MAX_LIGHTS * MAX_LIGHT_VERTICES
const int LIGHT_OWN_FLOATS = 8;     // kLightOwnFloats
const int LIGHT_OWN_SLOTS = 64;     // MAX_LIGHTS * LIGHT_OWN_FLOATS

uniform int u_lightCount;
uniform int u_lightKind[MAX_LIGHTS];
uniform vec3 u_lightPosition[MAX_LIGHTS];
uniform vec3 u_lightDirection[MAX_LIGHTS];  // directional: towards the light; disc, rect, polygon: normal (unit)
uniform float u_lightRadius[MAX_LIGHTS];
uniform vec3 u_lightEmission[MAX_LIGHTS];   // I (point), E (directional), L (area lights)
uniform bool u_lightTwoSided[MAX_LIGHTS];
uniform int u_lightVertexCount[MAX_LIGHTS];
uniform vec3 u_lightVertex[LIGHT_VERTEX_SLOTS];  // light i's vertex k at i * MAX_LIGHT_VERTICES + k
uniform float u_lightOwn[LIGHT_OWN_SLOTS];       // light i's own parameters (Light::own) at i * LIGHT_OWN_FLOATS

struct Light { int kind; vec3 position; vec3 direction; float radius; vec3 emission; bool twoSided; int vertexCount; int index; };

Light lightAt(int i) {
  return Light(u_lightKind[i], u_lightPosition[i], u_lightDirection[i], u_lightRadius[i], u_lightEmission[i],
               u_lightTwoSided[i], u_lightVertexCount[i], i);
}

// Vertex k of light L (a polygon's vertices, a rect's corners, a tube's ends).
vec3 lightVertex(Light L, int k) { return u_lightVertex[L.index * MAX_LIGHT_VERTICES + k]; }

// Float k of light L's own parameters; read by name through the generated accessors
// (scene/light_kinds.glsl: <prefix><Name>(L), laid out by the kind's parameters).
float lightOwn(Light L, int k) { return u_lightOwn[L.index * LIGHT_OWN_FLOATS + k]; }

#include "scene/light_kinds.glsl"
