// The CPU sampler follows GL's rules (GL 4.6 §8.14): texel centres, wrap, bilinear, mip levels.
#include <doctest/doctest.h>

#include "core/texture.h"

using namespace shadelab;

static Image ramp(int w, int h) {
  Image img(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) img.at(x, y) = glm::vec3(float(x), float(y), float(x + 10 * y));
  return img;
}

TEST_CASE("texture: bilinear hits texel centres exactly and interpolates between them") {
  const Texture2D t = Texture2D::fromImage(ramp(8, 4), Wrap::ClampToEdge, Wrap::ClampToEdge, false);
  CHECK(t.bilinear(0, {2.5f / 8, 1.5f / 4}).x == doctest::Approx(2.0f));
  CHECK(t.bilinear(0, {2.5f / 8, 1.5f / 4}).y == doctest::Approx(1.0f));
  CHECK(t.bilinear(0, {3.0f / 8, 1.5f / 4}).x == doctest::Approx(2.5f));
  // CLAMP_TO_EDGE: beyond the last centre the edge texel holds.
  CHECK(t.bilinear(0, {0.0f, 0.0f}).x == doctest::Approx(0.0f));
  CHECK(t.bilinear(0, {1.0f, 1.0f}).x == doctest::Approx(7.0f));
}

TEST_CASE("texture: REPEAT blends across the seam - as GL does") {
  const Texture2D t = Texture2D::fromImage(ramp(8, 4), Wrap::Repeat, Wrap::ClampToEdge, false);
  // u = 0: halfway between texel 7 and texel 0.
  CHECK(t.bilinear(0, {0.0f, 1.5f / 4}).x == doctest::Approx(3.5f));
  CHECK(t.bilinear(0, {1.0f, 1.5f / 4}).x == doctest::Approx(3.5f));
  CHECK(t.bilinear(0, {-0.75f + 2.5f / 8, 1.5f / 4}).x == doctest::Approx(t.bilinear(0, {0.25f + 2.5f / 8, 1.5f / 4}).x));
}

TEST_CASE("texture: mip chain is an area average down to 1x1 - odd sizes included") {
  const Texture2D t = Texture2D::fromImage(ramp(8, 4), Wrap::Repeat, Wrap::ClampToEdge, true);
  REQUIRE(t.levels.size() == 4);  // 8x4, 4x2, 2x1, 1x1
  CHECK(t.levels[1].at(0, 0).x == doctest::Approx(0.5f));
  CHECK(t.levels[3].at(0, 0).x == doctest::Approx(3.5f));
  CHECK(t.levels[3].at(0, 0).y == doctest::Approx(1.5f));
  const Image odd = boxResize(ramp(5, 3), 2, 1);
  CHECK((odd.at(0, 0).x + odd.at(1, 0).x) / 2 == doctest::Approx(2.0f));  // the mean is kept
  CHECK(t.bytes() == (32 + 8 + 2 + 1) * 16);
}

TEST_CASE("texture: LINEAR_MIPMAP_LINEAR between floor(lod) and the next level") {
  const Texture2D t = Texture2D::fromImage(ramp(8, 8), Wrap::Repeat, Wrap::Repeat, true);
  const glm::vec2 uv(0.3f, 0.6f);
  CHECK(t.sampleLod(uv, 0.0f).x == doctest::Approx(t.bilinear(0, uv).x));
  CHECK(t.sampleLod(uv, -2.0f).x == doctest::Approx(t.bilinear(0, uv).x));  // magnification
  const float mixed = 0.75f * t.bilinear(1, uv).z + 0.25f * t.bilinear(2, uv).z;
  CHECK(t.sampleLod(uv, 1.25f).z == doctest::Approx(mixed));
  CHECK(t.sampleLod(uv, 99.0f).z == doctest::Approx(t.bilinear(3, uv).z));  // clamped to the last level
}

TEST_CASE("texture: lod is log2 of the larger footprint in texels") {
  const glm::vec2 size(1024, 512);
  CHECK(lodFromUvDerivatives({1.0f / 1024, 0}, {0, 1.0f / 512}, size, 10) == doctest::Approx(0.0f));
  CHECK(lodFromUvDerivatives({4.0f / 1024, 0}, {0, 1.0f / 512}, size, 10) == doctest::Approx(2.0f));
  CHECK(lodFromUvDerivatives({0, 0}, {0, 0}, size, 10) == doctest::Approx(0.0f));
  CHECK(lodFromUvDerivatives({1, 1}, {1, 1}, size, 10) == doctest::Approx(10.0f));
}
