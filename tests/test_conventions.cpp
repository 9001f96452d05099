// The conventions of core/conventions.h, and the equirect mapping's round trip and axes.
#include <doctest/doctest.h>

#include <cmath>
#include <random>

#include "core/conventions.h"
#include "mapping/equirect.h"
#include "scene/scene.h"

using namespace shadelab;

static void checkVec(glm::vec3 a, glm::vec3 b, float eps = 1e-6f) {
  CHECK(a.x == doctest::Approx(b.x).epsilon(eps));
  CHECK(a.y == doctest::Approx(b.y).epsilon(eps));
  CHECK(a.z == doctest::Approx(b.z).epsilon(eps));
}

TEST_CASE("conventions: right-handed - +Y up - camera looks down -Z") {
  checkVec(glm::cross(conv::kRight, conv::kUp), conv::kBack);
  const Camera cam{{0, 0, 5}, {0, 0, 0}, 60.0f};
  const CameraFrame f = cameraFrame(cam, 200, 100);
  checkVec(f.forward, conv::kCameraForward);
  checkVec(f.right, conv::kRight);
  checkVec(f.up, conv::kUp);
  // The centre of the image looks straight ahead; row 0 is the top, column 0 the left.
  checkVec(cameraRay(f, {100, 50}), {0, 0, -1});
  CHECK(cameraRay(f, {100, 0.5f}).y > 0.0f);
  CHECK(cameraRay(f, {0.5f, 50}).x < 0.0f);
  // The top edge of the image is fov/2 above the axis.
  const glm::vec3 top = cameraRay(f, {100, 0});
  CHECK(std::atan2(top.y, -top.z) == doctest::Approx(glm::radians(30.0f)).epsilon(1e-5));
}

TEST_CASE("conventions: looking straight down uses -Z as the image's up") {
  const CameraFrame f = cameraFrame(Camera{{0, 5, 0}, {0, 0, 0}, 45.0f}, 64, 64);
  checkVec(f.forward, {0, -1, 0});
  CHECK(std::abs(glm::dot(f.right, f.up)) < 1e-6f);
  CHECK(glm::dot(glm::cross(f.right, f.up), -f.forward) == doctest::Approx(1.0f));  // right-handed
  CHECK(f.up.z < -0.99f);
}

TEST_CASE("conventions: seed axes map by a proper rotation - seed -z pole = our +y") {
  const glm::mat3 m(conv::fromSeedAxes({1, 0, 0}), conv::fromSeedAxes({0, 1, 0}), conv::fromSeedAxes({0, 0, 1}));
  CHECK(glm::determinant(m) == doctest::Approx(1.0f));
  checkVec(conv::fromSeedAxes({0, 0, -1}), conv::kUp);
  checkVec(conv::toSeedAxes(conv::fromSeedAxes({0.3f, -0.2f, 0.9f})), {0.3f, -0.2f, 0.9f});
}

TEST_CASE("equirect: the seed's formula in seed axes equals ours") {
  std::mt19937 rng(7);
  std::normal_distribution<float> g;
  for (int i = 0; i < 1000; ++i) {
    const glm::vec3 d = glm::normalize(glm::vec3(g(rng), g(rng), g(rng)));
    const glm::vec3 s = conv::toSeedAxes(d);
    const float rho = std::acos(-s.z), phi = std::atan2(s.y, s.x);  // the seed's lat-long
    const glm::vec2 uv = mapping::equirectDirToUv(d);
    CHECK(uv.y == doctest::Approx(rho / conv::kPi).epsilon(1e-5));
    CHECK(uv.x == doctest::Approx(0.5f + phi / (2 * conv::kPi)).epsilon(1e-5));
  }
}

TEST_CASE("equirect: axes land where the header says") {
  CHECK(mapping::equirectDirToUv({0, 0, -1}).x == doctest::Approx(0.5f));
  CHECK(mapping::equirectDirToUv({1, 0, 0}).x == doctest::Approx(0.75f));
  CHECK(mapping::equirectDirToUv({0, 1, 0}).y == doctest::Approx(0.0f));
  CHECK(mapping::equirectDirToUv({0, -1, 0}).y == doctest::Approx(1.0f));
}

TEST_CASE("equirect: direction -> uv -> direction round trip < 1e-5 - poles and seam included") {
  std::vector<glm::vec3> dirs = {{0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {1e-7f, 0, 1}, {-1e-7f, 0, 1}, {0, 0, -1}};
  std::mt19937 rng(1);
  std::normal_distribution<float> g;
  for (int i = 0; i < 20000; ++i) dirs.push_back(glm::normalize(glm::vec3(g(rng), g(rng), g(rng))));
  float worst = 0;
  for (const glm::vec3& d : dirs) {
    const glm::vec2 uv = mapping::equirectDirToUv(d);
    CHECK(std::isfinite(uv.x));
    CHECK(std::isfinite(uv.y));
    worst = std::max(worst, glm::length(mapping::equirectUvToDir(uv) - d));
  }
  CHECK(worst < 1e-5f);
}

TEST_CASE("equirect: texel solid angles sum to 4 pi - the seam delta takes the short way") {
  double sum = 0;
  for (int j = 0; j < 256; ++j) sum += 512 * mapping::equirectTexelSolidAngle(j, 512, 256);
  CHECK(sum == doctest::Approx(4 * conv::kPiD).epsilon(1e-10));
  // The differential agrees with a finite difference away from the seam, and is small across it.
  const glm::vec3 a = glm::normalize(glm::vec3(0.3f, 0.4f, -0.8f)), b = glm::normalize(a + glm::vec3(1e-3f, -2e-3f, 1e-3f));
  const glm::vec2 fd = mapping::equirectDirToUv(b) - mapping::equirectDirToUv(a);
  const glm::vec2 an = mapping::equirectUvDifferential(a, b - a);
  CHECK(glm::length(fd - an) < 1e-2f * glm::length(fd));
  const glm::vec3 s0 = glm::normalize(glm::vec3(-0.001f, 0, 1)), s1 = glm::normalize(glm::vec3(0.001f, 0, 1));
  CHECK(std::abs(mapping::equirectUvDifferential(s0, s1 - s0).x) < 1e-3f);
  CHECK(std::isfinite(mapping::equirectUvDifferential({0, 1, 0}, {1e-3f, 0, 0}).x));  // at the pole
}
