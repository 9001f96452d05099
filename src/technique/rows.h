// What the registry rows share. Each technique's row is defined in its twin's file
// (src/<family>/<name>.cpp: twin::<name>::row()) and listed in technique/registry.cpp, which
// defines these: the named GPU-vs-CPU tolerances with their measured reasons, the report's
// questions (one chart each) and the parameter groups several rows have.
#pragma once
#include <vector>

#include "technique/technique.h"

namespace shadelab::twin {

using P = ParamSpec;

// Tolerances (tests/test_pixel_diff.cpp proves each one catches a shader 1% off, and a realistic slip).
extern const Tolerance kTexturedTolerance;    // texture filtering: llvmpipe's fixed-point LOD and weights
extern const Tolerance kAnalyticTolerance;    // float maths only
extern const Tolerance kTerminatorTolerance;  // Snyder's form cancels near the terminator
extern const Tolerance kShTolerance;          // float sums of many SH terms
extern const Tolerance kTableTolerance;       // bilinear lookups in smooth tables
extern const BranchTolerance kAnisotropicMirrorTolerance;  // every map mirror's filter = anisotropic
extern const BranchTolerance kSharpBlinnPhongTolerance;    // blinn-phong at exponent 1e4

// The report's questions (technique.h: Question).
extern const Question kMirrorQuestion, kGlossyQuestion, kIrradianceQuestion, kAmbientReflectanceQuestion,
    kSphereLightsQuestion, kBrdfLightsQuestion, kSplitSumQuestion, kAreaSpecularQuestion;

// Parameter groups.
std::vector<ParamSpec> mirrorFilterParams();  // reflectance, filter, taps: every mirror
// mirrorFilterParams(), size (default `size`), then `extra`: every map mirror.
std::vector<ParamSpec> mirrorParams(int size, std::vector<ParamSpec> extra = {});
std::vector<ParamSpec> brdfParams(bool specular, float exponent);  // the BRDF rows' material
std::vector<ParamSpec> ambientParams();                              // c_amb, L_A: the lit rows' ambient
std::vector<ParamSpec> ggxAreaMaterialParams();                      // albedo, f0, roughness: GGX area lights
extern const std::vector<ParamSpec> kHemisphereParams;              // sky, ground, from_env
std::vector<ParamSpec> glossyLobeParams();                           // both glossy chains' lobe
std::vector<ParamSpec> glossyChainParams(const char* sizeHelp);      // both glossy chains' levels
std::vector<ParamSpec> concat(std::vector<std::vector<ParamSpec>> groups);

// Domain cases (technique.h: DomainCase) the lit rows share.
extern const DomainCase kInsideSeenAtCentre;  // inside a sphere or tube light seen at its centre: marked
extern const DomainCase kAtPointLight;        // a point light at the shading point: 0, marked
extern const DomainCase kInLightPlane;        // in a planar light's plane: 0, the limit
// Every light seen at its centre (lightCentreIrradiance: lambert, phong, blinn-phong, ggx,
// wrap-lighting, sphere-light-seed, light-vector): inside, at a point light, in a light's plane.
const DomainCase* centreDomain(const ParamValues&, const Light& L, const Surface& s);

}  // namespace shadelab::twin
