// Linearly transformed cosines (Heitz, Dupuy, Hill, Neubelt 2016, "Real-Time Polygonal-Light
// Shading with Linearly Transformed Cosines"): the lab's own fit of GGX (ggx_microfacet.h, F = 1, alpha =
// roughness^2) by a clamped cosine under a 3x3 matrix, per (roughness, view angle) texel, in double,
// and the tables `shadelab ltc fit` writes and the `ltc` technique reads.
//
// A lobe D(w) = D_o(w_o) |det M^-1| / |M^-1 w|^3, w_o = M^-1 w / |M^-1 w|, D_o(w_o) = max(w_o.z, 0) / pi,
// in the frame n = +z, v = (sin theta, 0, cos theta). M = R [[m11, 0, m13], [0, m22, 0], [0, 0, 1]],
// R the rotation of +z onto the lobe's mean direction in the x-z plane. The fit minimises the paper's
// measure, the integral of |f - A D|^3 (f = f_s cos, A = the integral of f), estimated by multiple
// importance sampling of D and of f on a stratified grid, by Nelder-Mead on (m11, m22, m13) seeded
// from the neighbouring texel (normal incidence: isotropic, seeded from the next rougher texel).
#pragma once
#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "core/params.h"
#include "core/texture.h"

namespace shadelab::ltc {

// Texel (i, j) of an n x n table: roughness i / (n - 1) and y = j / (n - 1), the view's
// cos theta = 1 - y^2 (three.js's parameter sqrt(1 - n.v): resolution at grazing angles), theta
// at most kMaxTheta. Texture lookup: u = r (n - 1)/n + 0.5/n, likewise v = sqrt(1 - n.v).
inline constexpr double kMaxTheta = 1.5707;
inline constexpr double kMinAlpha = 1e-4;  // alpha at roughness 0: a finite lobe (the fit's matrix stays invertible)
double texelRoughness(int i, int n);
double texelCosTheta(int j, int n);

// A transformed cosine: the matrix, its inverse and |det M^-1|.
struct Lobe {
  glm::dmat3 m{1.0}, inv{1.0};
  double detInv = 1.0;
  static Lobe fromParams(double m11, double m22, double m13, glm::dvec3 meanDir);
  double eval(glm::dvec3 w) const;                // D(w), integrates to 1 over the sphere
  glm::dvec3 sample(double u1, double u2) const;  // w drawn from D
};

// One fitted texel.
struct Texel {
  double m11 = 1, m22 = 1, m13 = 0;  // the fitted parameters
  glm::dvec3 meanDir{0, 0, 1};       // the frame's z
  // M^-1 divided by its (y, y) entry (the integral is invariant to the scale): x' = a w.x + b w.z,
  // y' = w.y, z' = c w.x + d w.z.
  double a = 1, b = 0, c = 0, d = 1;
  double norm = 1;     // A: the integral of f_s cos over the sphere (F = 1)
  double fresnel = 0;  // the integral of f_s cos (1 - v.h)^5: Schlick's F gives F0 (norm - fresnel) + fresnel
  double objective = 0;  // the fit's measure at the optimum (the integral of |f - A D|^3)
  double residual = 0;   // the integral of |f - A D| over the integral of f: the share of the lobe misplaced
  int evaluations = 0;
};

struct FitOptions {
  int size = 64;
  int samples = 32;  // the error's grid per axis (samples^2 of each of the two strategies)
  int maxEvaluations = 400;  // Nelder-Mead, per texel
  // A subset (tests): only these roughness columns are fitted past normal incidence (empty: all);
  // normal incidence is fitted for every roughness, which the seeds need.
  std::vector<int> columns;
};

struct Table {
  int size = 0;
  std::vector<Texel> texels;  // index j * size + i (row j: one view angle; column i: one roughness)
  const Texel& at(int i, int j) const { return texels[size_t(j) * size + i]; }
};

// The error measure of the paper at a lobe (MIS estimate on the stratified grid), with f = f_s cos.
double fitObjective(const Lobe& lobe, double norm, glm::dvec3 v, double alpha, int samples);
// Fits the table (OpenMP over roughness columns; the result does not depend on the thread count).
Table fitTable(const FitOptions& options);

// The shipped layout: one RGB image 2n x n (row j, column i): left half (a, b, c), right half
// (d, norm, fresnel). As floats in that order, row-major, for codec::writePackedRgb.
std::vector<float> packTable(const Table& t);
// The shipped tables' file name under media/ltc/: "ggx-64.slf" (float) or "ggx-64.slh" (half).
std::string tableFileName(int size, bool half);

}  // namespace shadelab::ltc

namespace shadelab::ltc {
// Reads a shipped table (packTable's layout, 2 size x size, half or float): throws Error naming
// the file when it is missing, of another size, truncated, or holds a NaN or an infinity.
std::vector<float> readTableFile(const std::string& path, int size);

// The shipped sides.
inline constexpr int kTableSizes[] = {32, 64};
// A shipped table (media/ltc/, readTableFile's checks) as the shaders sample it: u_ltcMatrix holds
// M^-1's (a, b, c), u_ltcAmplitude (d, A, A_F); one texel per fitted texel, bilinear, clamped.
struct TableTextures {
  Texture2D matrix, amplitude;
};
TableTextures loadTableTextures(int size, bool half);
// The parameters that pick a shipped table, in every row that reads one: table_size (a side of
// kTableSizes) and precision (float | half).
std::vector<ParamSpec> tableParams();
// The table those parameters name (values made from a row with tableParams()).
TableTextures loadTableTextures(const ParamValues& p);
// M^-1 (scaled to (y, y) = 1; glm's columns) at (roughness, n.v), and (d, A, A_F) in dnf: the
// bilinear lookup at u = r (n - 1)/n + 0.5/n, v = sqrt(1 - n.v) likewise. GLSL twin:
// glsl/brdf/ltc_table.glsl (same name).
glm::mat3 ltcLookup(const Texture2D& matrix, const Texture2D& amplitude, float roughness, float nv, glm::vec3& dnf);
}  // namespace shadelab::ltc
