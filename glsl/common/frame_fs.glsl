// One frame: a camera ray per pixel, the analytic object or the environment behind it, and the
// technique's shade(). C++ twin: renderPixel() in src/render/cpu_renderer.cpp.
#include "scene/scene.glsl"
#include "scene/environment.glsl"
#include "scene/light_shapes.glsl"
#include "technique/choices.glsl"
#include "@technique"

uniform vec3 u_camOrigin;
uniform vec3 u_camRight;
uniform vec3 u_camUp;
uniform vec3 u_camForward;
uniform float u_tanHalfFov;
uniform float u_aspect;
uniform vec2 u_resolution;
uniform int u_objectKind;
uniform vec3 u_objectCenter;
uniform float u_objectRadius;
uniform float u_objectMinorRadius;
uniform bool u_drawLights;           // every light with a shape drawn as emissive (scene/light_shapes.glsl)
uniform float u_quantityToRadiance;  // 1 for radiance, 1/pi for irradiance (white Lambert)

out vec4 fragColor;

vec3 renderPixel(CameraFrame f, SceneObject o, vec2 pixel) {
  vec3 rd = cameraRay(f, pixel);
  float t;
  bool hit = intersectObject(o, f.origin, rd, t);
  vec3 light;
  if (u_drawLights && nearestLightSurface(f.origin, rd, hit ? t : 1e30, light)) return light;
  if (hit) return u_quantityToRadiance * shade(surfaceAt(o, f, pixel, rd, t));
  vec3 rdx = cameraRay(f, pixel + vec2(1.0, 0.0));
  vec3 rdy = cameraRay(f, pixel + vec2(0.0, 1.0));
  return environmentRadiance(rd, rdx - rd, rdy - rd);
}

void main() {
  CameraFrame f = CameraFrame(u_camOrigin, u_camRight, u_camUp, u_camForward, u_tanHalfFov, u_aspect, u_resolution);
  SceneObject o = SceneObject(u_objectKind, u_objectCenter, u_objectRadius, u_objectMinorRadius);
  // Image coordinates: y down from the top row, as on the CPU (read-back flips GL's rows).
  vec2 pixel = vec2(gl_FragCoord.x, u_resolution.y - gl_FragCoord.y);
  fragColor = vec4(renderPixel(f, o, pixel), 1.0);
}
