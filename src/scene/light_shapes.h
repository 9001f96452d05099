// The scene's sphere and disc lights drawn as emissive shapes (RenderJob::drawLights).
// GLSL twin: glsl/scene/light_shapes.glsl.
#pragma once
#include <span>

#include "scene/lights.h"

namespace shadelab {

// The nearest sphere or disc light along the ray closer than tMax: its radiance (a disc's unlit
// back is black). Point and directional lights have no surface to draw.
bool nearestLightSurface(std::span<const Light> lights, glm::vec3 ro, glm::vec3 rd, float tMax, glm::vec3& radiance);

}  // namespace shadelab
