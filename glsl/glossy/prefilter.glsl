// The glossy chains' level for a lobe exponent. C++ twin: glossy::lodForExponent (src/glossy/prefilter.cpp).
// Level for exponent e: exact at e_k = e_1 / 4^(k-1); level 0 is the mirror.
float lodForExponent(float e, float levelOneExponent, float maxLevel) {
  return clamp(1.0 + 0.5 * log2(levelOneExponent / e), 0.0, maxLevel);
}
