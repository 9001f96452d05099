// What a technique is: one registry row (its twin's row(), listed in registry.cpp) joining its
// GLSL file and its C++ twin.
#pragma once
#include <functional>
#include <map>
#include <set>
#include <span>
#include <string>
#include <vector>

#include "core/diff.h"
#include "core/error.h"
#include "core/params.h"
#include "core/texture.h"
#include "core/cube_texture.h"
#include "scene/environment.h"
#include "scene/lights.h"
#include "scene/scene.h"

namespace shadelab {

// What shade() returns. Frames show radiance: irradiance E is shown as the radiance of a white
// Lambert surface, E / pi (both paths apply quantityToRadiance()).
enum class Quantity { Radiance, Irradiance };
const char* quantityName(Quantity q);
float quantityToRadiance(Quantity q);

// What a precompute step hands to both paths: textures (GLSL sampler2D uniforms) and values
// (uniforms), keyed by their GLSL uniform names. Twins read them through the checked lookups
// (texture(), cube(), ...): a key the precompute did not set is a programmer's error that names
// the technique and the key (SHADELAB_ASSERT), not a bare "map::at".
struct Precomputed {
  std::string technique;  // set by Technique::prepare(), for the lookups' messages
  std::map<std::string, Texture2D> textures;       // sampler2D
  std::map<std::string, CubeTexture> cubes;  // samplerCube
  std::map<std::string, glm::vec3> vec3s;
  std::map<std::string, float> floats;
  std::map<std::string, std::vector<glm::vec3>> vec3Arrays;  // uniform vec3 name[N]: the first size() set
  // Values derived from the others for the shader's speed (R&H's n^T M n from SH9's 27 floats):
  // handed to both paths, but not part of the representation, so bytes() leaves them out.
  std::set<std::string> derived;
  size_t bytes() const;  // the representation's size, for the speed/accuracy chart

  const Texture2D& texture(const std::string& key) const { return lookup(textures, key, "sampler2D"); }
  const CubeTexture& cube(const std::string& key) const { return lookup(cubes, key, "samplerCube"); }
  glm::vec3 vec3(const std::string& key) const { return lookup(vec3s, key, "vec3"); }
  float real(const std::string& key) const { return lookup(floats, key, "float"); }
  const std::vector<glm::vec3>& vec3Array(const std::string& key) const { return lookup(vec3Arrays, key, "vec3[]"); }

 private:
  template <class M>
  const typename M::mapped_type& lookup(const M& m, const std::string& key, const char* kind) const {
    const auto it = m.find(key);
    SHADELAB_ASSERT(it != m.end(), "technique '" + (technique.empty() ? std::string("?") : technique) + "': no precomputed " +
                                       kind + " '" + key + "' (its precompute does not set it)");
    return it->second;
  }
};

// Inputs of a CPU twin for one render: read parameters once, then shade every pixel.
struct ShadeInputs {
  const ParamValues& params;
  const Precomputed& pre;
  const Environment& env;
  std::span<const Light> lights = {};  // the scene's lights (at most kMaxLights)
  // A reference's sample multiplier (1: its default; 4: four times the samples or nodes), so
  // that its own error can be measured as the difference between quality 1 and 4. Twins ignore it.
  int referenceQuality = 1;
};
using CpuShader = std::function<glm::vec3(const Surface&)>;
using CpuTwin = CpuShader (*)(const ShadeInputs&);
using PrecomputeFn = Precomputed (*)(const Environment&, const ParamValues&);
// A part that several precomputes share (glossy-cube's lobes: the same at every mirror size):
// the part kept under key (which names all the part depends on beside the technique and the
// environment), else make()'s, kept. A kept part is input: check(part) says why it is not one
// make() gives ("" when it is), and a store discards one that fails as damaged and makes it
// again. A store passes its own (report/precompute_store.h); without one each part is made on the spot.
using PartCheck = std::function<std::string(const Precomputed&)>;
using PrecomputeParts = std::function<Precomputed(const std::string& key, const std::function<Precomputed()>& make, const PartCheck& check)>;
using SharedPrecomputeFn = Precomputed (*)(const Environment&, const ParamValues&, const PrecomputeParts&);

// A branch that needs another tolerance than its technique's (a named constant beside the row,
// with its measured reason): applies where parameter `param` has the value `value`, written as
// formatValue(spec, v) writes it, a choice unquoted ("box-mip", "true", "64").
struct BranchTolerance {
  std::string param, value;
  Tolerance tolerance;
};

// Whether a technique's precompute and CPU twin (what `eval` runs) read the environment map:
// always (Always: through its precompute; Shaded: its shader looks the map up itself, so the map
// counts in the representation's size), never (the reference neither), or when one of its flag
// parameters is true (the reference may still integrate the map: the ambients' exact
// irradiance). Registry data, checked by tests/test_techniques.cpp against two environments;
// `eval` opens the file only when needed.
struct EnvironmentUse {
  enum class Kind { Always, Shaded, Never, WhenFlag } kind = Kind::Always;
  std::string flag;  // WhenFlag: the parameter
  bool needed(const ParamValues& values) const;
  bool shadesFromMap() const { return kind == Kind::Shaded; }
  static EnvironmentUse shaded() { return {Kind::Shaded, ""}; }
  static EnvironmentUse never() { return {Kind::Never, ""}; }
  static EnvironmentUse whenFlag(std::string flag) { return {Kind::WhenFlag, std::move(flag)}; }
};

// The question a technique's measurements answer: the report draws one chart per question (its
// title) on one quantity (its measure), so techniques that answer different questions are never
// on one Pareto front. Named constants (technique/rows.h, defined in registry.cpp); a technique
// without one (id null) is listed, not charted.
struct Question {
  const char* id = nullptr;     // the charts' file key: "sphere-lights"
  const char* title = nullptr;  // "irradiance from sphere lights: ..."; {exponent} is the glossy default
  const char* measure = nullptr;  // "display_rmse" (what the eye judges) or "rel_rmse" (irradiance)
};

// Which of the scene's lights a technique shades, and its reference integrates: every kind (the
// default) or the kinds named. Both render paths hand it only those (render/frame.h:
// shadedLights()), and draw only those, so its shader and twin loop over what they get. A light
// of no size (lightHasNoSize) gives no light: none shades it.
struct LightUse {
  std::vector<LightKind> kinds;  // empty: every kind
  bool shades(LightKind k) const;
  std::vector<Light> filter(std::span<const Light> lights) const;  // those it shades, in order, less those of no size
  static LightUse only(std::vector<LightKind> k) { return {std::move(k)}; }
};

// A case where a method is used outside its domain (the shading point inside a light, a light in
// its plane, ...) and what the lab returns there: the defined limit (the physical value), or the
// method's own value, marked as outside. A row's domain() names its cases; `eval --json` and
// `compare` report them (domainHits, render/job.h: domainCounts).
struct DomainCase {
  const char* id;      // stable: "inside-light", "in-light-plane", "at-point-light", "below-horizon"
  const char* reason;  // what the method assumes that fails there, and what the lab returns
  bool limit;          // true: the defined limit is returned; false: the method's own value
};
// The case of one light at one shading point, or null where the method is within its domain.
using DomainFn = const DomainCase* (*)(const ParamValues&, const Light&, const Surface&);

struct Technique {
  std::string name, family;
  Question question = {};  // the chart it is measured on (bench's report)
  std::string summary;
  const char* formula;  // the seed formula, quoted in the twin's .cpp
  Quantity quantity;
  std::vector<ParamSpec> params{};
  PrecomputeFn precompute = nullptr;  // may be null
  // The same precompute with its shared parts asked of a store (PrecomputeParts); null: none.
  SharedPrecomputeFn precomputeShared = nullptr;
  std::string glsl;         // under glsl/, defines vec3 shade(Surface s) returning `quantity`
  CpuTwin cpu;
  Tolerance tolerance;
  // The exact value this technique approximates (CPU, slow: quadrature, brute force), for
  // `compare --against reference` and the speed/accuracy figures; null when it is exact.
  CpuTwin reference = nullptr;
  // Tolerances for branches that need their own (the first that matches applies).
  std::vector<BranchTolerance> branchTolerances = {};
  // What `eval` reports when it is not the shaded colour (a visualisation's signed value, as
  // sh-basis's Y_l^m); null: eval reports shade().
  CpuTwin value = nullptr;
  // EnvironmentUse::shaded() / never() / whenFlag("flag") in the registry row; the default is the
  // safe one.
  EnvironmentUse environment = {};
  LightUse lights = {};  // LightUse::only({LightKind::Sphere}) in the row; the default: every kind
  // The parameters precompute reads at these values, where a choice picks what it makes (glossy-
  // cube's chain); null: every parameter that is not shading-only (ParamSpec::shading()).
  std::function<std::vector<std::string>(const ParamValues&)> precomputeReads = nullptr;
  // Where it is outside its domain (DomainCase); null: nowhere, under the lights it shades.
  DomainFn domain = nullptr;

  const ParamSpec* param(const std::string& n) const;
  // The parameters precompute reads at these values (precomputeReads, else every one not shading-only).
  std::vector<std::string> precomputeNames(const ParamValues& values) const;
  // The values precompute reads, as text: values with equal keys have equal precomputes.
  std::string precomputeKey(const ParamValues& values) const;
  // The given parameters that nothing reads at these values (neither precompute, by
  // precomputeReads, nor the shading, as shading-only ones): a config that sets one is refused
  // (config.h), never silently ignored.
  UnreadParams unreadGiven(const ParamValues& values) const;
  // Runs precompute (an empty Precomputed when there is none), stamped with the technique's name;
  // with parts, precomputeShared where the row has one. It is given only the values its key holds
  // (precomputeNames): reading another is a bug that fails here, not a stale precompute.
  Precomputed prepare(const Environment& env, const ParamValues& values, const PrecomputeParts* parts = nullptr) const;
  // The tolerance of a render with these values: a matching branch's, else `tolerance`.
  const Tolerance& toleranceFor(const ParamValues& values) const;
};

// One light where technique t at these values is outside its domain at s: the light's index in
// `lights` and its case.
struct DomainHit {
  int light;
  const DomainCase* domainCase;
};
// Every such light of `lights` (the scene's, in config order) that t shades.
std::vector<DomainHit> domainHits(const Technique& t, const ParamValues& values, std::span<const Light> lights, const Surface& s);

}  // namespace shadelab
