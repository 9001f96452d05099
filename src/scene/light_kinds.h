// The light kinds, one line each. A kind is a unit, as a technique is: its description (typed
// parameters, strength, checks) and C++ twin in src/scene/lights/<name>.cpp, its GLSL twin in
// glsl/scene/lights/<name>.glsl (same function names). Everything else (config parsing and
// checking, uniform packing, the GLSL dispatch, drawing, the reference integration, the panel,
// saving) reads the description. X(Enum, name): the enumerator and the config's `kind = "name"`;
// a kind's GLSL may call those of kinds above it (a rect is a polygon).
#pragma once

#define SHADELAB_LIGHT_KINDS(X) \
  X(Point, point)               \
  X(Directional, directional)   \
  X(Sphere, sphere)             \
  X(Disc, disc)                 \
  X(Polygon, polygon)           \
  X(Rect, rect)                 \
  X(Tube, tube)                 \
  X(Spot, spot)
