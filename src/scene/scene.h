// The analytic scene: a pinhole camera and one object (sphere, square plane, torus), ray-cast
// with exact normals. GLSL twin: glsl/scene/scene.glsl (same function names, same arithmetic,
// so both paths hit the same pixels).
#pragma once
#include <glm/glm.hpp>
#include <string>

namespace shadelab {

struct Camera {
  glm::vec3 position{0.0f, 0.6f, 3.0f};
  glm::vec3 target{0.0f, 0.0f, 0.0f};
  float fovY = 45.0f;  // vertical field of view, degrees
};

// Orthonormal camera basis for one image size. Right-handed: right = forward x up.
struct CameraFrame {
  glm::vec3 origin, right, up, forward;
  float tanHalfFov, aspect;
  glm::vec2 size;
};
// Looking straight up or down leaves "up" undefined; the frame then uses -Z as the image's up
// (documented in config/default.toml).
CameraFrame cameraFrame(const Camera& cam, int width, int height);
// Unit ray direction through image point `pixel` (x right, y down, pixel centres at +0.5).
glm::vec3 cameraRay(const CameraFrame& f, glm::vec2 pixel);

enum class ObjectKind { Sphere = 0, Plane = 1, Torus = 2 };
ObjectKind parseObjectKind(const std::string& s);  // throws Error
const char* objectKindName(ObjectKind k);

struct SceneObject {
  ObjectKind kind = ObjectKind::Sphere;
  glm::vec3 center{0.0f};
  float radius = 1.0f;        // sphere radius; plane half-extent (a square); torus major radius
  float minorRadius = 0.35f;  // torus tube radius
};

// Nearest hit at t > 0 along unit rd, or false.
bool intersectSphere(glm::vec3 ro, glm::vec3 rd, glm::vec3 c, float r, float& t);
bool intersectPlane(glm::vec3 ro, glm::vec3 rd, glm::vec3 c, float halfExtent, float& t);
bool intersectTorus(glm::vec3 ro, glm::vec3 rd, glm::vec3 c, float R, float r, float& t);
bool intersectObject(const SceneObject& o, glm::vec3 ro, glm::vec3 rd, float& t);
// Exact analytic normal, defined near the surface too (ray differentials evaluate it at
// neighbouring points). The plane is two-sided: its normal faces the ray origin `eye`.
glm::vec3 normalAt(const SceneObject& o, glm::vec3 p, glm::vec3 eye);

// What a technique shades: a point with its normal and view vector, and how they change to the
// next pixel right (dx) and down (dy): ray differentials (Igehy 1999) through the tangent plane.
struct Surface {
  glm::vec3 position, normal, view;  // view points towards the eye; both unit
  glm::vec3 dPdx, dPdy, dNdx, dNdy, dVdx, dVdy;
};
Surface surfaceAt(const SceneObject& o, const CameraFrame& f, glm::vec2 pixel, glm::vec3 rd, float t);

}  // namespace shadelab
