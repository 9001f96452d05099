#include "scene/light_shapes.h"

#include <cmath>

#include "scene/scene.h"

namespace shadelab {

bool nearestLightSurface(std::span<const Light> lights, glm::vec3 ro, glm::vec3 rd, float tMax, glm::vec3& radiance) {
  radiance = glm::vec3(0.0f);
  bool found = false;
  for (const Light& L : lights) {
    float t = 0.0f;
    bool hit = false;
    const glm::vec3 m = glm::normalize(L.direction);  // as the renderer uploads it
    if (L.kind == LightKind::Sphere) hit = intersectSphere(ro, rd, L.position, L.radius, t);
    else if (L.kind == LightKind::Disc) {
      const float dn = glm::dot(rd, m);
      if (std::abs(dn) > 1e-8f) {
        t = glm::dot(L.position - ro, m) / dn;
        const glm::vec3 q = ro + t * rd - L.position;
        hit = t > 1e-4f && glm::dot(q, q) <= L.radius * L.radius;
      }
    }
    if (hit && t < tMax) {
      tMax = t;
      found = true;
      radiance = (L.kind == LightKind::Disc && glm::dot(rd, m) > 0.0f) ? glm::vec3(0.0f) : L.emission;
    }
  }
  return found;
}

}  // namespace shadelab
