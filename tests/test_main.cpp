// doctest's main, after the tests generated from the technique registry are registered (the
// registry is read here, once every static is made).
#define DOCTEST_CONFIG_IMPLEMENT
#include <doctest/doctest.h>

namespace shadelab::test {
void registerBranchTests();  // tests/test_pixel_diff.cpp
}

int main(int argc, char** argv) {
  shadelab::test::registerBranchTests();
  return doctest::Context(argc, argv).run();
}
