#include "core/params.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.h"

namespace shadelab {

const char* paramTypeName(ParamType t) {
  switch (t) {
    case ParamType::Float: return "float";
    case ParamType::Int: return "int";
    case ParamType::Bool: return "bool";
    case ParamType::Color: return "color";
    case ParamType::Direction: return "direction";
    case ParamType::Choice: return "choice";
  }
  return "?";
}

namespace {
// Every field named: the ones a kind does not use stay empty (choices, sweep).
ParamSpec make(std::string n, ParamType t, ParamValue d, double lo, double hi, std::string u, std::string h,
               std::vector<std::string> choices = {}) {
  ParamSpec p;
  p.name = std::move(n), p.type = t, p.def = d, p.min = lo, p.max = hi, p.unit = std::move(u), p.help = std::move(h);
  p.choices = std::move(choices);
  return p;
}
}  // namespace

ParamSpec ParamSpec::real(std::string n, float d, double lo, double hi, std::string u, std::string h) {
  return make(std::move(n), ParamType::Float, d, lo, hi, std::move(u), std::move(h));
}
ParamSpec ParamSpec::integer(std::string n, int d, int lo, int hi, std::string u, std::string h) {
  return make(std::move(n), ParamType::Int, d, double(lo), double(hi), std::move(u), std::move(h));
}
ParamSpec ParamSpec::flag(std::string n, bool d, std::string h) {
  return make(std::move(n), ParamType::Bool, d, 0, 1, "", std::move(h));
}
ParamSpec ParamSpec::color(std::string n, glm::vec3 d, double lo, double hi, std::string u, std::string h) {
  return make(std::move(n), ParamType::Color, d, lo, hi, std::move(u), std::move(h));
}
ParamSpec ParamSpec::direction(std::string n, glm::vec3 d, std::string h) {
  return make(std::move(n), ParamType::Direction, d, 0, 0, "", std::move(h));
}
ParamSpec ParamSpec::choice(std::string n, std::vector<std::string> options, int d, std::string h) {
  const double hi = double(options.size()) - 1;
  return make(std::move(n), ParamType::Choice, d, 0, hi, "", std::move(h), std::move(options));
}
int ParamSpec::choiceIndex(const std::string& option) const {
  for (size_t i = 0; i < choices.size(); ++i)
    if (choices[i] == option) return int(i);
  return -1;
}

static std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

// "[" + s: GCC 12 warns (-Wrestrict) on the inlined copy of a literal prefixed to a string.
static std::string bracketed(const std::string& s) {
  std::string r;
  r.reserve(s.size() + 2);
  r += '[';
  r += s;
  r += ']';
  return r;
}

std::string formatValue(const ParamValue& v) {
  if (auto f = std::get_if<float>(&v)) return num(*f);
  if (auto i = std::get_if<int>(&v)) return std::to_string(*i);
  if (auto b = std::get_if<bool>(&v)) return *b ? "true" : "false";
  const glm::vec3& c = std::get<glm::vec3>(v);
  return bracketed(num(c.x) + ", " + num(c.y) + ", " + num(c.z));
}

std::string formatValue(const ParamSpec& spec, const ParamValue& v) {
  if (spec.type == ParamType::Choice && std::holds_alternative<int>(v)) {
    const int i = std::get<int>(v);
    if (i >= 0 && i < int(spec.choices.size())) return "\"" + spec.choices[i] + "\"";
  }
  return formatValue(v);
}

std::string ParamSpec::rangeText() const {
  std::string r;
  switch (type) {
    case ParamType::Bool: r = "true|false"; break;
    case ParamType::Direction: r = "any non-zero [x, y, z]"; break;
    case ParamType::Choice:
      for (const std::string& c : choices) r += (r.empty() ? "" : " | ") + c;
      break;
    case ParamType::Color: r = bracketed(num(min) + ", " + num(max)) + " per channel"; break;
    default: r = bracketed(num(min) + ", " + num(max)); break;
  }
  return unit.empty() ? r : r + " " + unit;
}

std::string ParamSpec::check(const ParamValue& v) const {
  // A float value is compared with the bounds as floats: -0.999 in a file is -0.999f, which
  // lies below the double -0.999, and the documented minimum must be accepted.
  const bool asFloat = type == ParamType::Float || type == ParamType::Color;
  const double lo = asFloat ? double(float(min)) : min, hi = asFloat ? double(float(max)) : max;
  auto inRange = [&](double x) { return std::isfinite(x) && x >= lo && x <= hi; };
  switch (type) {
    case ParamType::Float:
      if (!std::holds_alternative<float>(v)) return "expects a number";
      return inRange(std::get<float>(v)) ? "" : "is out of range " + rangeText();
    case ParamType::Choice:
      if (!std::holds_alternative<int>(v)) return "expects one of " + rangeText();
      return inRange(std::get<int>(v)) ? "" : "is not one of " + rangeText();
    case ParamType::Int:
      if (!std::holds_alternative<int>(v)) return "expects an integer";
      return inRange(std::get<int>(v)) ? "" : "is out of range " + rangeText();
    case ParamType::Bool:
      return std::holds_alternative<bool>(v) ? "" : "expects true or false";
    case ParamType::Color: {
      if (!std::holds_alternative<glm::vec3>(v)) return "expects [r, g, b]";
      glm::vec3 c = std::get<glm::vec3>(v);
      return inRange(c.x) && inRange(c.y) && inRange(c.z) ? "" : "is out of range " + rangeText();
    }
    case ParamType::Direction: {
      if (!std::holds_alternative<glm::vec3>(v)) return "expects [x, y, z]";
      glm::vec3 d = std::get<glm::vec3>(v);
      if (!std::isfinite(d.x) || !std::isfinite(d.y) || !std::isfinite(d.z)) return "must be finite";
      return glm::dot(d, d) > 1e-12f ? "" : "must not be the zero vector";
    }
  }
  return "has an unknown type";
}

ParamValues::ParamValues(const std::vector<ParamSpec>& specs) {
  for (const ParamSpec& s : specs) {
    values_[s.name] = s.def;
    if (s.type == ParamType::Choice) options_[s.name] = s.choices;
  }
}

ParamValues ParamValues::only(const std::vector<std::string>& names) const {
  ParamValues o;
  for (const std::string& n : names) {
    o.values_[n] = get(n);
    if (const auto c = options_.find(n); c != options_.end()) o.options_[n] = c->second;
    if (given(n)) o.given_.insert(n);
  }
  return o;
}

const std::string& ParamValues::choice(const std::string& n) const {
  const auto it = options_.find(n);
  SHADELAB_ASSERT(it != options_.end(), "parameter '" + n + "' is not a choice of the values' specs");
  const int i = integer(n);
  SHADELAB_ASSERT(i >= 0 && size_t(i) < it->second.size(), "parameter '" + n + "': option " + std::to_string(i) + " out of range");
  return it->second[size_t(i)];
}

size_t ParamValues::namedIndex(const std::string& n, const std::vector<std::string_view>& names) const {
  const std::string& set = choice(n);
  const std::vector<std::string>& options = options_.at(n);
  bool complete = names.size() == options.size();
  for (const std::string& o : options) complete = complete && std::count(names.begin(), names.end(), o) == 1;
  std::string listed;
  for (std::string_view s : names) {
    if (!listed.empty()) listed += ", ";
    listed += s;
  }
  SHADELAB_ASSERT(complete, "parameter '" + n + "': the code names its options as {" + listed + "}, not as the row's");
  return size_t(std::find(names.begin(), names.end(), set) - names.begin());
}

const ParamValue& ParamValues::get(const std::string& n) const {
  auto it = values_.find(n);
  SHADELAB_ASSERT(it != values_.end(), "parameter '" + n + "' is not set (not in the technique's registry row)");
  return it->second;
}
float ParamValues::real(const std::string& n) const { return std::get<float>(get(n)); }
int ParamValues::integer(const std::string& n) const { return std::get<int>(get(n)); }
bool ParamValues::flag(const std::string& n) const { return std::get<bool>(get(n)); }
glm::vec3 ParamValues::vec(const std::string& n) const { return std::get<glm::vec3>(get(n)); }

}  // namespace shadelab
