// The analytic scene, ray-cast per fragment. C++ twin: src/scene/scene.cpp (same names, same
// arithmetic). Camera: right-handed, +Y up, looks along forward; image y grows downwards.

struct CameraFrame {
  vec3 origin; vec3 right; vec3 up; vec3 forward;
  float tanHalfFov; float aspect; vec2 size;
};

vec3 cameraRay(CameraFrame f, vec2 pixel) {
  vec2 ndc = vec2(2.0 * pixel.x / f.size.x - 1.0, 1.0 - 2.0 * pixel.y / f.size.y);
  return normalize(f.forward + (ndc.x * f.tanHalfFov * f.aspect) * f.right + (ndc.y * f.tanHalfFov) * f.up);
}

const int OBJECT_SPHERE = 0;
const int OBJECT_PLANE = 1;
const int OBJECT_TORUS = 2;

struct SceneObject { int kind; vec3 center; float radius; float minorRadius; };

bool sphereRoots(vec3 ro, vec3 rd, vec3 c, float r, out float t0, out float t1) {
  vec3 oc = ro - c;
  float b = dot(oc, rd);
  float h = b * b - (dot(oc, oc) - r * r);
  t0 = 0.0; t1 = 0.0;
  if (h < 0.0) return false;
  float s = sqrt(h);
  t0 = -b - s;
  t1 = -b + s;
  return true;
}

bool intersectSphere(vec3 ro, vec3 rd, vec3 c, float r, out float t) {
  float t0, t1;
  t = 0.0;
  if (!sphereRoots(ro, rd, c, r, t0, t1)) return false;
  t = t0 > 1e-4 ? t0 : t1;
  return t > 1e-4;
}

bool intersectPlane(vec3 ro, vec3 rd, vec3 c, float halfExtent, out float t) {
  t = 0.0;
  if (abs(rd.y) < 1e-8) return false;
  t = (c.y - ro.y) / rd.y;
  if (t <= 1e-4) return false;
  vec3 p = ro + t * rd - c;
  return abs(p.x) <= halfExtent && abs(p.z) <= halfExtent;
}

float sdTorus(vec3 q, float R, float r) {
  vec2 p = vec2(sqrt(q.x * q.x + q.z * q.z) - R, q.y);
  return length(p) - r;
}

bool intersectTorus(vec3 ro, vec3 rd, vec3 c, float R, float r, out float t) {
  float t0, t1;
  t = 0.0;
  if (!sphereRoots(ro, rd, c, R + r, t0, t1) || t1 < 0.0) return false;
  t = max(t0, 0.0);
  float eps = 1e-5 * (R + r);
  for (int i = 0; i < 256; ++i) {
    float d = sdTorus(ro + t * rd - c, R, r);
    if (d < eps) return t > 1e-4;
    t += d;
    if (t > t1) return false;
  }
  // Grazing rays converge slowly: after the last step, a near miss counts as the silhouette.
  return sdTorus(ro + t * rd - c, R, r) < 100.0 * eps && t > 1e-4;
}

bool intersectObject(SceneObject o, vec3 ro, vec3 rd, out float t) {
  if (o.kind == OBJECT_SPHERE) return intersectSphere(ro, rd, o.center, o.radius, t);
  if (o.kind == OBJECT_PLANE) return intersectPlane(ro, rd, o.center, o.radius, t);
  return intersectTorus(ro, rd, o.center, o.radius, o.minorRadius, t);
}

vec3 normalAt(SceneObject o, vec3 p, vec3 eye) {
  vec3 q = p - o.center;
  if (o.kind == OBJECT_SPHERE) return normalize(q);
  if (o.kind == OBJECT_PLANE) return vec3(0.0, eye.y >= o.center.y ? 1.0 : -1.0, 0.0);
  float l = sqrt(q.x * q.x + q.z * q.z);
  vec3 ring = l > 0.0 ? vec3(q.x, 0.0, q.z) * (o.radius / l) : vec3(0.0);
  return normalize(q - ring);
}

// Ray differentials (Igehy 1999): what a technique shades, and its change to the next pixel.
struct Surface {
  vec3 position; vec3 normal; vec3 view;
  vec3 dPdx; vec3 dPdy; vec3 dNdx; vec3 dNdy; vec3 dVdx; vec3 dVdy;
};

vec3 transferToTangentPlane(vec3 o, vec3 rdNext, vec3 p, vec3 n) {
  float dn = dot(rdNext, n);
  if (abs(dn) < 1e-6) return p;
  return o + (dot(p - o, n) / dn) * rdNext;
}

Surface surfaceAt(SceneObject o, CameraFrame f, vec2 pixel, vec3 rd, float t) {
  Surface s;
  s.position = f.origin + t * rd;
  s.normal = normalAt(o, s.position, f.origin);
  s.view = -rd;
  vec3 rdx = cameraRay(f, pixel + vec2(1.0, 0.0));
  vec3 rdy = cameraRay(f, pixel + vec2(0.0, 1.0));
  vec3 px = transferToTangentPlane(f.origin, rdx, s.position, s.normal);
  vec3 py = transferToTangentPlane(f.origin, rdy, s.position, s.normal);
  s.dPdx = px - s.position;
  s.dPdy = py - s.position;
  s.dNdx = normalAt(o, px, f.origin) - s.normal;
  s.dNdy = normalAt(o, py, f.origin) - s.normal;
  s.dVdx = -rdx - s.view;
  s.dVdy = -rdy - s.view;
  return s;
}
