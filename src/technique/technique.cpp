#include "technique/technique.h"
#include <algorithm>

#include "core/conventions.h"

namespace shadelab {

const char* quantityName(Quantity q) { return q == Quantity::Radiance ? "radiance" : "irradiance"; }
float quantityToRadiance(Quantity q) { return q == Quantity::Radiance ? 1.0f : 1.0f / conv::kPi; }

size_t Precomputed::bytes() const {
  size_t n = 0;
  auto counted = [&](const std::string& name) { return !derived.count(name); };
  for (const auto& [name, v] : vec3s) n += counted(name) ? sizeof(glm::vec3) : 0;
  for (const auto& [name, v] : floats) n += counted(name) ? sizeof(float) : 0;
  for (const auto& [name, tex] : textures) n += counted(name) ? tex.bytes() : 0;
  for (const auto& [name, tex] : cubes) n += counted(name) ? tex.bytes() : 0;
  for (const auto& [name, a] : vec3Arrays) n += counted(name) ? a.size() * sizeof(glm::vec3) : 0;
  return n;
}

Precomputed Technique::prepare(const Environment& env, const ParamValues& values, const PrecomputeParts* parts) const {
  const ParamValues read = values.only(precomputeNames(values));  // no more than its key holds
  Precomputed p = precomputeShared && parts ? precomputeShared(env, read, *parts) : precompute ? precompute(env, read) : Precomputed{};
  p.technique = name;
  return p;
}

std::vector<std::string> Technique::precomputeNames(const ParamValues& values) const {
  std::vector<std::string> names;
  if (precomputeReads) names = precomputeReads(values);
  else
    for (const ParamSpec& p : params)
      if (!p.shadingOnly) names.push_back(p.name);
  return names;
}

std::string Technique::precomputeKey(const ParamValues& values) const {
  std::string key;
  for (const std::string& n : precomputeNames(values)) {
    const ParamSpec* p = param(n);
    if (!p) throw Error(name + ": precomputeReads names the unknown parameter " + n);
    key += n + "=" + formatValue(*p, values.all().at(n)) + ";";
  }
  return key;
}

UnreadParams Technique::unreadGiven(const ParamValues& values) const {
  UnreadParams u;
  if (!precomputeReads) return u;  // precompute reads every parameter that is not shading-only
  const auto reads = [&](const ParamValues& v, const std::string& n) {
    const std::vector<std::string> r = precomputeReads(v);
    return std::find(r.begin(), r.end(), n) != r.end();
  };
  for (const ParamSpec& p : params)
    if (values.given(p.name) && !p.shadingOnly && !reads(values, p.name)) u.names.push_back(p.name);
  if (u.names.empty()) return u;
  // The choice that decides it: another of its options reads the first unread parameter.
  for (const ParamSpec& c : params) {
    if (c.type != ParamType::Choice) continue;
    std::string readWith;
    for (const std::string& option : c.choices) {
      ParamValues other = values;
      other.set(c.name, c.choiceIndex(option));
      if (option != values.choice(c.name) && reads(other, u.names[0])) readWith += (readWith.empty() ? "'" : " or '") + option + "'";
    }
    if (!readWith.empty()) {
      u.choice = c.name, u.readWith = readWith;
      break;
    }
  }
  return u;
}

const ParamSpec* Technique::param(const std::string& n) const {
  for (const ParamSpec& p : params)
    if (p.name == n) return &p;
  return nullptr;
}

std::vector<DomainHit> domainHits(const Technique& t, const ParamValues& values, std::span<const Light> lights, const Surface& s) {
  std::vector<DomainHit> out;
  if (!t.domain) return out;
  for (size_t i = 0; i < lights.size(); ++i)
    if (t.lights.shades(lights[i].kind) && !lightHasNoSize(lights[i]))
      if (const DomainCase* c = t.domain(values, lights[i], s)) out.push_back({int(i), c});
  return out;
}

bool EnvironmentUse::needed(const ParamValues& values) const {
  return kind == Kind::Always || kind == Kind::Shaded || (kind == Kind::WhenFlag && values.flag(flag));
}

bool LightUse::shades(LightKind k) const {
  return kinds.empty() || std::find(kinds.begin(), kinds.end(), k) != kinds.end();
}

std::vector<Light> LightUse::filter(std::span<const Light> lights) const {
  std::vector<Light> out;
  for (const Light& L : lights)
    if (shades(L.kind) && !lightHasNoSize(L)) out.push_back(L);
  return out;
}

const Tolerance& Technique::toleranceFor(const ParamValues& values) const {
  for (const BranchTolerance& b : branchTolerances) {
    const ParamSpec* spec = param(b.param);
    const auto v = values.all().find(b.param);
    if (!spec || v == values.all().end()) continue;
    std::string text = formatValue(*spec, v->second);  // a choice comes quoted
    if (text.size() >= 2 && text.front() == '"') text = text.substr(1, text.size() - 2);
    if (text == b.value) return b.tolerance;
  }
  return tolerance;
}

}  // namespace shadelab
