// The fast SH transform (sh::project): the azimuthal sums by a real FFT against the direct sums,
// both in double, and the float direct path that lower orders use against both.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include <glm/gtc/matrix_transform.hpp>

#include "helpers.h"
#include "sh/sh.h"
#include "sh/project.h"

using namespace shadelab;

namespace {

// max |a - b| over coefficients and channels, over max |b|.
double relDiff(const sh::Coeffs& a, const sh::Coeffs& b) {
  double d = 0, s = 0;
  for (size_t i = 0; i < b.size(); ++i)
    for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(a[i][c] - b[i][c])), s = std::max(s, std::abs(b[i][c]));
  return d / s;
}

// Noise over a smooth sky and a small bright sun: every band has power.
Image testMap(int w, int h) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  Image img(w, h);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i)
      img.at(i, j) = glm::vec3(0.2f + u(rng), 0.5f + 0.3f * std::sin(0.05f * i), 1.0f - float(j) / h) +
                     (std::abs(i - w / 3) < 3 && std::abs(j - h / 4) < 2 ? glm::vec3(500.0f, 400.0f, 300.0f) : glm::vec3(0.0f));
  return img;
}

glm::mat3 turn(float degrees) { return glm::mat3(glm::rotate(glm::mat4(1.0f), glm::radians(degrees), glm::vec3(0, 1, 0))); }

}  // namespace

// Tolerance 1e-10 (the figure): both sum in double; the FFT's rounding is ~1e-15 of
// the row's total, far below it, while a phase off by a millionth of a degree is far above.
TEST_CASE("sh fft: FFT azimuthal sums agree with the direct sums to 1e-10 relative at orders 3 9 20 32 64") {
  const Image img = testMap(256, 128);
  const glm::mat3 rot = turn(37.0f);
  for (int order : {3, 9, 20, 32, 64}) {
    CAPTURE(order);
    const sh::Coeffs fft = sh::project(img, order, rot, sh::Azimuthal::Fft);
    const sh::Coeffs direct = sh::project(img, order, rot, sh::Azimuthal::DirectDouble);
    CHECK(relDiff(fft, direct) < 1e-10);
  }
  // The test can fail: the same map turned by 1e-4 degrees is well outside the tolerance.
  CHECK(relDiff(sh::project(img, 20, turn(37.0001f), sh::Azimuthal::Fft),
                sh::project(img, 20, rot, sh::Azimuthal::DirectDouble)) > 1e-8);
}

TEST_CASE("sh fft: a mirrored map (azimuth decreasing with the column) - the FFT follows the sign") {
  const Image img = testMap(128, 64);
  const glm::mat3 mirror = glm::mat3(glm::scale(glm::mat4(1.0f), glm::vec3(-1, 1, 1)));
  CHECK(relDiff(sh::project(img, 12, mirror, sh::Azimuthal::Fft), sh::project(img, 12, mirror, sh::Azimuthal::DirectDouble)) < 1e-10);
}

// Tolerance 1e-5: the float path sums half rows (folded) of up to 128 texels in 8- or 16-lane float partial sums.
TEST_CASE("sh fft: the float direct sums - and Auto on either side of the crossover - match the double ones") {
  const Image img = testMap(256, 128);
  // The crossover is past the last order where the direct sums are AVX-512 (Auto: always direct).
  const int cross = std::min(sh::fftCrossoverOrder(img.width), sh::kMaxProjectOrder);
  for (int order : {1, 2, 3, 4, 5, 8, cross - 1, cross, 40, 64}) {
    CAPTURE(order);
    const sh::Coeffs ref = sh::project(img, order, turn(-80.0f), sh::Azimuthal::DirectDouble);
    CHECK(relDiff(sh::project(img, order, turn(-80.0f), sh::Azimuthal::Direct), ref) < 1e-5);
    CHECK(relDiff(sh::project(img, order, turn(-80.0f)), ref) < 1e-5);
  }
  CHECK(test::errorOf([&] { sh::project(img, 65); }).find("out of range [1, 64]") != std::string::npos);
  CHECK(test::errorOf([&] { sh::project(testMap(64, 32), 40, glm::mat3(1.0f), sh::Azimuthal::Fft); }).find("wider") != std::string::npos);
}
