// The reference of both glossy chains (glossy-cube, glossy-map; not a technique): the brute-force
// convolution (prefilter.h: bruteForce) over every texel of the environment (the equirect map,
// double) with the same lobe of exponent `exponent` around the reflected direction, times
// `reflectance`. Slow: small frames. Exact for a texel-constant source up to float summation;
// quality q sums the bilinear source on a sqrt(q) x finer grid, so q = 1 against 4 measures the
// texel discretisation.
#pragma once
#include <memory>

#include "glossy/prefilter.h"
#include "technique/technique.h"

namespace shadelab::glossy {

inline CpuShader glossyReference(const ShadeInputs& in, Lobe lobe) {
  const glm::vec3 f0 = in.params.vec("reflectance");
  const double e = in.params.real("exponent");
  const auto src = std::make_shared<const Source>(equirectSource(bilinearUpsample(in.env.map, referenceUpsampling(in.referenceQuality))));
  const glm::mat3 envFromWorld = in.env.envFromWorld;
  return [=](const Surface& s) {
    const glm::dvec3 r = glm::normalize(glm::dvec3(envFromWorld * glm::reflect(-s.view, s.normal)));
    return f0 * glm::vec3(bruteForce(*src, r, lobe, e));
  };
}

}  // namespace shadelab::glossy
