// Ground-truth irradiance by brute force: E(n) = sum over every texel of the lat-long map of
// L(w) max(0, n.w) dOmega, each texel with its exact solid angle (equirectTexelSolidAngle) and
// its centre direction in world axes. The reference of every irradiance technique. No GL.
#pragma once
#include <glm/glm.hpp>
#include <memory>
#include <vector>

#include "core/image.h"
#include "scene/direction_tree.h"
#include "scene/environment.h"
#include "technique/technique.h"

namespace shadelab::irradiance {

class GroundTruth {
 public:
  // Level 0 of the environment's map, turned into world axes by its rotation.
  explicit GroundTruth(const Environment& env);
  GroundTruth(const Image& latlong, const glm::mat3& worldFromMap);
  // Point sources: unit world directions and their flux L dOmega (a reduced map, for one).
  GroundTruth(const std::vector<glm::vec3>& dirs, const std::vector<glm::vec3>& flux);
  // One normal, serial: the same sum as the brute force, in another order. On a lat-long map each
  // row meets n's horizon at two azimuths, so the texels above it are one run of the row, summed
  // as n . (sum of L d dw) from per-row prefix sums over blocks (the clamped cosine is linear
  // there); only the texels next to the two crossings are clamped one by one. O(rows) a normal,
  // not O(texels). Point sources: their cone tree (scene/direction_tree.h).
  glm::dvec3 irradiance(glm::vec3 n) const;
  // The same by brute force, every texel (the slow check): each row summed in float SIMD, rows
  // accumulated in double.
  glm::dvec3 irradianceBrute(glm::vec3 n) const;
  // Many normals, in parallel (OpenMP over normals).
  std::vector<glm::dvec3> irradiance(const std::vector<glm::vec3>& normals) const;
  size_t texels() const { return x_.size(); }
 private:
  int w_ = 0, h_ = 0;
  std::vector<float> x_, y_, z_, r_, g_, b_;  // direction and L dOmega per texel (SoA for SIMD)
  // Lat-long rows: the map's frame, and per row the block prefix sums of L_c d dw (9 a block).
  static constexpr int kBlock = 4;
  bool rows_ = false;
  glm::dmat3 mapFromWorld_{1.0};
  int blocks_ = 0;
  std::vector<double> prefix_;  // h x (blocks + 1) x 9
  DirectionTree tree_;          // point sources only
  std::vector<double> cosTheta_, sinTheta_;  // per row, at its centres
  glm::dvec3 rowSum(int j, glm::dvec3 n, double my, double radial, double psi) const;
  glm::dvec3 linearSum(int j, int i0, int i1, glm::dvec3 n) const;  // texels [i0, i1) of row j, unclamped
  glm::dvec3 clampedSum(int j, int i0, int i1, glm::dvec3 n) const;  // the same clamped, i wrapped
};

// The `reference` CpuShader of every irradiance technique: brute force at each normal. The sum
// over texel centres is exact for a texel-constant source up to float summation; quality q
// (ShadeInputs::referenceQuality) sums the bilinear source on a sqrt(q) x finer grid instead, so
// that q = 1 against q = 4 measures the texel discretisation (the reference's own error).
CpuShader groundTruthShader(const Environment& env, int quality = 1);

// E at each world normal from the environment's SH projection of `order` bands convolved with
// the clamped cosine (Ramamoorthi & Hanrahan 2001), evaluated in float: the SH method of the
// irradiance map and cube.
std::vector<glm::dvec3> shIrradiance(const Environment& env, int order, const std::vector<glm::vec3>& normals);

// Mean radiance over the sphere, the upper (+Y) and lower hemispheres, solid-angle weighted
// (rows split at their centres' polar angle; exact when the height is even).
struct MeanRadiance {
  glm::vec3 all, upper, lower;
};
MeanRadiance meanRadiance(const Environment& env);

// Unit vectors spread evenly over the sphere (Fibonacci lattice), for error figures.
std::vector<glm::vec3> sphereDirections(int n);

}  // namespace shadelab::irradiance
