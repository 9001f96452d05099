// `prefilter --max-error`: per level, the cheapest fast-path setting that meets the budget
// against brute force (glossy::prefilterToError).
#include <doctest/doctest.h>

#include "glossy/prefilter.h"
#include "helpers.h"
#include "mapping/maps.h"

using namespace shadelab;

namespace {
CubeTexture boxCube(const Image& equirect, int n) {
  const mapping::MapImage src = mapping::makeMapImage(mapping::findMap("equirect"), equirect, "test");
  return CubeTexture::fromFaceList(mapping::resample(src, mapping::findMap("cube"), 6 * n, n), false);
}
}  // namespace

TEST_CASE("prefilter max-error: each level meets the budget with its cheapest setting - or says none does") {
  const Image city = readImage(test::mediaPath("world/city.exr"));
  const glossy::ChainSpec s{32, 5, glossy::Lobe::Phong, 2.0, true};
  const CubeTexture box = boxCube(city, 32);
  const glossy::Source src = glossy::equirectSource(city);
  // A budget the finer settings meet (measured: 1e-3 .. 1e-2 at 8 blocks per sigma on city).
  const glossy::TunedChain loose = glossy::prefilterToError(box, src, s, 0.05, 120);
  REQUIRE(loose.levels.size() == 4);
  for (const glossy::LevelChoice& c : loose.levels) {
    CAPTURE(c.level);
    CHECK(c.met);
    CHECK(c.relRmse[c.chosen] <= 0.05);
    for (size_t i = 0; i < c.seconds.size(); ++i)  // nothing cheaper also met it
      if (c.relRmse[i] <= 0.05) CHECK(c.seconds[c.chosen] <= c.seconds[i]);
  }
  CHECK(loose.chain.faces[0].levels.size() == 5);
  // A budget no setting meets: flagged, and the most accurate is kept.
  const glossy::TunedChain tight = glossy::prefilterToError(box, src, s, 1e-9, 60);
  for (const glossy::LevelChoice& c : tight.levels) {
    CHECK(!c.met);
    for (double e : c.relRmse) CHECK(c.relRmse[c.chosen] <= e);
  }
  CHECK(test::errorOf([&] { glossy::prefilterToError(box, src, s, 0.0); }).find("--max-error") != std::string::npos);
}
