#include "render/job.h"

#include <algorithm>

namespace shadelab {

RenderJob jobFromConfig(const LabConfig& c, const Technique& t, const Environment& env) {
  RenderJob j;
  j.technique = &t;
  j.params = c.params.at(t.name);
  j.camera = c.camera;
  j.object = c.sceneObject();
  j.width = c.output.width;
  j.height = c.output.height;
  j.env = &env;
  j.lights = c.lights;
  j.drawLights = c.drawLights;
  return j;
}

PixelMask surfaceMask(const RenderJob& job) {
  const CameraFrame f = cameraFrame(job.camera, job.width, job.height);
  PixelMask m{job.width, job.height, std::vector<uint8_t>(size_t(job.width) * job.height, 0)};
#pragma omp parallel for schedule(static)
  for (int y = 0; y < job.height; ++y)
    for (int x = 0; x < job.width; ++x) {
      float t;
      m.on[size_t(y) * job.width + x] = intersectObject(job.object, f.origin, cameraRay(f, glm::vec2(x + 0.5f, y + 0.5f)), t);
    }
  return m;
}

std::vector<DomainCount> domainCounts(const RenderJob& job, const PixelMask& m) {
  std::vector<DomainCount> out;
  const Technique& t = *job.technique;
  if (!t.domain) return out;
  const CameraFrame f = cameraFrame(job.camera, job.width, job.height);
  for (int y = 0; y < job.height; ++y)
    for (int x = 0; x < job.width; ++x) {
      if (!m.on[size_t(y) * job.width + x]) continue;
      const glm::vec2 pixel(x + 0.5f, y + 0.5f);
      const glm::vec3 rd = cameraRay(f, pixel);
      float hit;
      if (!intersectObject(job.object, f.origin, rd, hit)) continue;
      for (const DomainHit& h : domainHits(t, job.params, job.lights, surfaceAt(job.object, f, pixel, rd, hit))) {
        auto it = std::find_if(out.begin(), out.end(), [&](const DomainCount& c) { return c.light == h.light && c.domainCase == h.domainCase; });
        if (it == out.end()) out.push_back({h.light, h.domainCase, 1});
        else ++it->pixels;
      }
    }
  return out;
}

PixelMask onLattice(const PixelMask& m, int stride) {
  PixelMask out = m;
  for (int y = 0; y < m.height; ++y)
    for (int x = 0; x < m.width; ++x)
      if (x % stride || y % stride) out.on[size_t(y) * m.width + x] = 0;
  return out;
}

}  // namespace shadelab
