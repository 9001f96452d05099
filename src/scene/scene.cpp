#include "scene/scene.h"

#include <cmath>

#include "core/conventions.h"
#include "core/error.h"

namespace shadelab {

CameraFrame cameraFrame(const Camera& cam, int width, int height) {
  CameraFrame f;
  f.origin = cam.position;
  f.forward = glm::normalize(cam.target - cam.position);
  glm::vec3 r = glm::cross(f.forward, conv::kUp);
  if (glm::dot(r, r) < 1e-10f) r = glm::cross(f.forward, conv::kCameraForward);
  f.right = glm::normalize(r);
  f.up = glm::cross(f.right, f.forward);
  f.tanHalfFov = std::tan(glm::radians(cam.fovY) * 0.5f);
  f.aspect = float(width) / float(height);
  f.size = glm::vec2(width, height);
  return f;
}

glm::vec3 cameraRay(const CameraFrame& f, glm::vec2 pixel) {
  const glm::vec2 ndc(2.0f * pixel.x / f.size.x - 1.0f, 1.0f - 2.0f * pixel.y / f.size.y);
  return glm::normalize(f.forward + (ndc.x * f.tanHalfFov * f.aspect) * f.right + (ndc.y * f.tanHalfFov) * f.up);
}

ObjectKind parseObjectKind(const std::string& s) {
  if (s == "sphere") return ObjectKind::Sphere;
  if (s == "plane") return ObjectKind::Plane;
  if (s == "torus") return ObjectKind::Torus;
  throw Error("unknown object '" + s + "' (known: sphere, plane, torus)");
}

const char* objectKindName(ObjectKind k) {
  switch (k) {
    case ObjectKind::Sphere: return "sphere";
    case ObjectKind::Plane: return "plane";
    case ObjectKind::Torus: return "torus";
  }
  return "?";
}

// Both roots of |ro + t rd - c| = r; false when the line misses.
static bool sphereRoots(glm::vec3 ro, glm::vec3 rd, glm::vec3 c, float r, float& t0, float& t1) {
  const glm::vec3 oc = ro - c;
  const float b = glm::dot(oc, rd);
  const float h = b * b - (glm::dot(oc, oc) - r * r);
  if (h < 0.0f) return false;
  const float s = std::sqrt(h);
  t0 = -b - s;
  t1 = -b + s;
  return true;
}

bool intersectSphere(glm::vec3 ro, glm::vec3 rd, glm::vec3 c, float r, float& t) {
  float t0, t1;
  if (!sphereRoots(ro, rd, c, r, t0, t1)) return false;
  t = t0 > 1e-4f ? t0 : t1;
  return t > 1e-4f;
}

bool intersectPlane(glm::vec3 ro, glm::vec3 rd, glm::vec3 c, float halfExtent, float& t) {
  if (std::abs(rd.y) < 1e-8f) return false;
  t = (c.y - ro.y) / rd.y;
  if (t <= 1e-4f) return false;
  const glm::vec3 p = ro + t * rd - c;
  return std::abs(p.x) <= halfExtent && std::abs(p.z) <= halfExtent;
}

// Torus about +Y: exact distance |(|q.xz| - R, q.y)| - r. Sphere tracing inside the bounding
// sphere, a fixed number of steps: the same loop runs on the GPU.
static float sdTorus(glm::vec3 q, float R, float r) {
  const glm::vec2 p(std::sqrt(q.x * q.x + q.z * q.z) - R, q.y);
  return glm::length(p) - r;
}

bool intersectTorus(glm::vec3 ro, glm::vec3 rd, glm::vec3 c, float R, float r, float& t) {
  float t0, t1;
  if (!sphereRoots(ro, rd, c, R + r, t0, t1) || t1 < 0.0f) return false;
  t = std::max(t0, 0.0f);
  const float eps = 1e-5f * (R + r);
  for (int i = 0; i < 256; ++i) {
    const float d = sdTorus(ro + t * rd - c, R, r);
    if (d < eps) return t > 1e-4f;
    t += d;
    if (t > t1) return false;
  }
  // Grazing rays converge slowly: after the last step, a near miss counts as the silhouette.
  return sdTorus(ro + t * rd - c, R, r) < 100.0f * eps && t > 1e-4f;
}

bool intersectObject(const SceneObject& o, glm::vec3 ro, glm::vec3 rd, float& t) {
  switch (o.kind) {
    case ObjectKind::Sphere: return intersectSphere(ro, rd, o.center, o.radius, t);
    case ObjectKind::Plane: return intersectPlane(ro, rd, o.center, o.radius, t);
    case ObjectKind::Torus: return intersectTorus(ro, rd, o.center, o.radius, o.minorRadius, t);
  }
  return false;
}

glm::vec3 normalAt(const SceneObject& o, glm::vec3 p, glm::vec3 eye) {
  const glm::vec3 q = p - o.center;
  switch (o.kind) {
    case ObjectKind::Sphere: return glm::normalize(q);
    case ObjectKind::Plane: return glm::vec3(0.0f, eye.y >= o.center.y ? 1.0f : -1.0f, 0.0f);
    case ObjectKind::Torus: {
      const float l = std::sqrt(q.x * q.x + q.z * q.z);
      const glm::vec3 ring = l > 0.0f ? glm::vec3(q.x, 0.0f, q.z) * (o.radius / l) : glm::vec3(0.0f);
      return glm::normalize(q - ring);
    }
  }
  return conv::kUp;
}

// The neighbouring pixel's ray, cut with the tangent plane at the hit (Igehy 1999, eq. 10).
static glm::vec3 transferToTangentPlane(glm::vec3 o, glm::vec3 rdNext, glm::vec3 p, glm::vec3 n) {
  const float dn = glm::dot(rdNext, n);
  if (std::abs(dn) < 1e-6f) return p;
  return o + (glm::dot(p - o, n) / dn) * rdNext;
}

Surface surfaceAt(const SceneObject& o, const CameraFrame& f, glm::vec2 pixel, glm::vec3 rd, float t) {
  Surface s;
  s.position = f.origin + t * rd;
  s.normal = normalAt(o, s.position, f.origin);
  s.view = -rd;
  const glm::vec3 rdx = cameraRay(f, pixel + glm::vec2(1.0f, 0.0f));
  const glm::vec3 rdy = cameraRay(f, pixel + glm::vec2(0.0f, 1.0f));
  const glm::vec3 px = transferToTangentPlane(f.origin, rdx, s.position, s.normal);
  const glm::vec3 py = transferToTangentPlane(f.origin, rdy, s.position, s.normal);
  s.dPdx = px - s.position;
  s.dPdy = py - s.position;
  s.dNdx = normalAt(o, px, f.origin) - s.normal;
  s.dNdy = normalAt(o, py, f.origin) - s.normal;
  s.dVdx = -rdx - s.view;
  s.dVdy = -rdy - s.view;
  return s;
}

}  // namespace shadelab
