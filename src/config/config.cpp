#include "config/config.h"

#include "config/config_keys.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <set>
#include <sstream>

#define TOML_EXCEPTIONS 1
#include <toml++/toml.h>

#include "core/backends.h"
#include "core/error.h"
#include "core/limits.h"

namespace shadelab {
namespace fs = std::filesystem;

namespace {

// A flag's override (flagOverrides) starts with this comment line naming the flag as given.
constexpr const char* kFlagMark = "# from ";

// The name errors give an override: the flag it came from, else "--set <text>".
std::string overrideSource(const std::string& o) {
  if (o.rfind(kFlagMark, 0) == 0) return o.substr(std::strlen(kFlagMark), o.find('\n') - std::strlen(kFlagMark));
  return "--set " + limits::echo(o);
}

// toml++ parses nested arrays and inline tables by recursion and frees nested tables (dotted
// keys: a.a.a... = 1) by recursion too: nesting deep enough overflows the stack (signal 11)
// well within the 1 MiB limit. The text is scanned first (strings and comments skipped) and
// nesting deeper than this is refused at its line and column; real configs nest 4 deep.

void checkNesting(const std::string& text, const std::string& name) {
  int depth = 0, dots = 0, line = 1;
  size_t lineStart = 0;
  bool inKey = true;  // before the '=' of a key/value (or in a [table] header): dots nest
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line, lineStart = i + 1, dots = 0, inKey = true;
    } else if (c == '#') {
      while (i + 1 < text.size() && text[i + 1] != '\n') ++i;
    } else if (c == '"' || c == '\'') {
      const bool multi = text.compare(i, 3, std::string(3, c)) == 0;
      const std::string close = multi ? std::string(3, c) : std::string(1, c);
      size_t j = i + close.size();
      for (; j < text.size(); ++j) {
        if (c == '"' && text[j] == '\\') { ++j; continue; }
        if (text[j] == '\n') ++line, lineStart = j + 1;
        if (text.compare(j, close.size(), close) == 0) break;
      }
      i = std::min(text.size(), j + close.size()) - 1;
    } else if (c == '[' || c == '{') {
      ++depth;
      if (c == '{') dots = 0, inKey = true;
    } else if (c == ']' || c == '}') {
      depth = std::max(0, depth - 1);
    } else if (c == ',') {
      dots = 0, inKey = true;
    } else if (c == '=') {
      dots = 0, inKey = false;
    } else if (c == '.' && inKey) {
      ++dots;
    }
    if (depth + dots > limits::kMaxConfigNesting)
      throw Error(name + ":" + std::to_string(line) + ":" + std::to_string(i - lineStart + 1) + ": nested deeper than " +
                  std::to_string(limits::kMaxConfigNesting) + " levels (arrays, inline tables and dotted keys together)");
  }
}

// "file:line:col" for a node; command-line overrides are named by the flag itself.
std::string where(const toml::source_region& src) {
  const std::string p = src.path ? *src.path : "<config>";
  if (p.rfind("--", 0) == 0) return p;
  return p + ":" + std::to_string(src.begin.line) + ":" + std::to_string(src.begin.column);
}

[[noreturn]] void fail(const toml::node& n, const std::string& key, const std::string& what) {
  throw Error(where(n.source()) + ": " + key + " " + what);
}

// Checks that a table holds only the given keys.
void onlyKeys(const toml::table& t, const std::string& prefix, const std::set<std::string>& known) {
  for (const auto& [k, v] : t) {
    const std::string key(k.str());
    if (!known.count(key)) {
      std::string list;
      for (const std::string& s : known) list += (list.empty() ? "" : ", ") + s;
      throw Error(where(k.source()) + ": unknown key '" + limits::echo(prefix + key) + "' (known here: " + list + ")");
    }
  }
}

const toml::table* subTable(const toml::table& t, const std::string& key, const std::string& full) {
  const toml::node* n = t.get(key);
  if (!n) return nullptr;
  if (!n->is_table()) fail(*n, full, "must be a table");
  return n->as_table();
}

double number(const toml::node& n, const std::string& key) {
  if (auto i = n.as_integer()) return double(i->get());
  if (auto f = n.as_floating_point()) return f->get();
  fail(n, key, "must be a number");
}

// A number stored as a float: finite as a float too (1e39 would become +Inf).
double finiteNumber(const toml::node& n, const std::string& key) {
  const double v = number(n, key);
  if (!std::isfinite(v) || std::fabs(v) > double(std::numeric_limits<float>::max())) {
    std::ostringstream os;
    os << "= " << v << " must be a finite number";
    fail(n, key, os.str());
  }
  return v;
}

double numberIn(const toml::node& n, const std::string& key, double lo, double hi, const std::string& unit) {
  const double v = number(n, key);
  if (!(v >= lo && v <= hi)) {
    std::ostringstream os;
    os << "= " << limits::shortest(v) << " is out of range [" << lo << ", " << hi << "]" << (unit.empty() ? "" : " " + unit);
    fail(n, key, os.str());
  }
  return v;
}

// A number checked against its row in config_keys.cpp.
double numberKey(const toml::node& n, const std::string& key) {
  const ConfigKey& k = configKey(key);
  return numberIn(n, key, k.min, k.max, k.unit);
}

// An integer checked against its row in config_keys.cpp.
int integerKey(const toml::node& n, const std::string& key) {
  const ConfigKey& k = configKey(key);
  auto i = n.as_integer();
  if (!i) fail(n, key, "must be an integer");
  if (double(i->get()) < k.min || double(i->get()) > k.max)
    fail(n, key, "= " + std::to_string(i->get()) + " is out of range " + k.rangeText());
  return int(i->get());
}

// Three numbers as written (each finite as a float too); vec3Of stores them as floats.
glm::dvec3 dvec3Of(const toml::node& n, const std::string& key) {
  auto a = n.as_array();
  if (!a || a->size() != 3) fail(n, key, "must be an array of 3 numbers, like [0.0, 1.0, 0.0]");
  glm::dvec3 v;
  for (int c = 0; c < 3; ++c) v[c] = finiteNumber(*a->get(c), key);
  return v;
}

glm::vec3 vec3Of(const toml::node& n, const std::string& key) { return glm::vec3(dvec3Of(n, key)); }

// A point in the scene: finite and within limits::kMaxCoordinate per axis.
glm::vec3 positionOf(const toml::node& n, const std::string& key) {
  const glm::vec3 v = vec3Of(n, key);
  if (std::string why = limits::positionProblem(v); !why.empty()) fail(n, key, why);
  return v;
}

std::string stringOf(const toml::node& n, const std::string& key) {
  auto s = n.as_string();
  if (!s) fail(n, key, "must be a string");
  return s->get();
}

bool boolOf(const toml::node& n, const std::string& key) {
  auto b = n.as_boolean();
  if (!b) fail(n, key, "must be true or false");
  return b->get();
}

// A path as written: relative to the config file's folder, or to the cwd when from a flag.
std::string resolvePath(const toml::node& n, const std::string& configPath) {
  const std::string s = stringOf(n, "environment.file");
  if (s.empty()) fail(n, "environment.file", "must not be empty");
  if (s.size() > 4096) fail(n, "environment.file", "is a path of " + std::to_string(s.size()) + " characters (at most 4096)");
  const fs::path p = s;
  const std::string src = n.source().path ? *n.source().path : "";
  if (p.is_absolute() || src.rfind("--", 0) == 0) return p.string();
  return (fs::path(configPath).parent_path() / p).lexically_normal().string();
}

ParamValue paramValue(const toml::node& n, const std::string& key, const ParamSpec& s) {
  ParamValue v;
  switch (s.type) {
    case ParamType::Float: v = float(number(n, key)); break;
    case ParamType::Int: {
      auto i = n.as_integer();
      if (!i) fail(n, key, "must be an integer");
      // Checked as 64-bit before narrowing: 4294967299 must not wrap into range.
      if (double(i->get()) < s.min || double(i->get()) > s.max)
        fail(n, key, "= " + std::to_string(i->get()) + " is out of range " + s.rangeText());
      v = int(i->get());
      break;
    }
    case ParamType::Bool: v = boolOf(n, key); break;
    case ParamType::Choice: {
      const std::string option = stringOf(n, key);
      const int i = s.choiceIndex(option);
      if (i < 0) fail(n, key, "= '" + limits::echo(option) + "' is not one of " + s.rangeText());
      v = i;
      break;
    }
    case ParamType::Color:
    case ParamType::Direction: v = vec3Of(n, key); break;
  }
  if (std::string why = s.check(v); !why.empty()) fail(n, key, "= " + formatValue(v) + " " + why);
  if (s.type == ParamType::Direction) {
    glm::vec3 d;
    if (!limits::normalizeDirection(std::get<glm::vec3>(v), d)) fail(n, key, "must be a finite, non-zero vector");
    v = d;
  }
  return v;
}

// Leaves of `over` replace those of `base`, tables merge. Nodes are moved: a toml++ copy drops
// the source position that error messages need.
void merge(toml::table& base, toml::table&& over) {
  for (auto&& [k, v] : over) {
    toml::node* b = base.get(k.str());
    if (b && b->is_table() && v.is_table()) merge(*b->as_table(), std::move(*v.as_table()));
    else base.insert_or_assign(k, std::move(v));
  }
}

void readObject(const toml::table* t, const std::string& name, SceneObject& o) {
  if (!t) return;
  const std::string p = "scene." + name + ".";
  onlyKeys(*t, p, configKeysUnder("scene." + name));
  if (auto n = t->get("center")) o.center = positionOf(*n, p + "center");
  // The size's key: radius (sphere), half_extent (plane), major_radius (torus).
  for (const char* size : {"radius", "half_extent", "major_radius"})
    if (auto n = t->get(size)) o.radius = float(numberKey(*n, p + size));
  if (auto n = t->get("minor_radius")) o.minorRadius = float(numberKey(*n, p + "minor_radius"));
}

// One [[lights]] table, read by its kind's description (scene/lights.h: LightKindSpec): the
// keys its parameters name, each checked by its type and range, then the kind's own check.
Light readLight(const toml::table& t, const std::string& p) {
  const std::string table = p.substr(0, p.size() - 1);
  const toml::node* kindNode = t.get("kind");
  if (!kindNode) fail(t, table, "needs kind = one of " + lightKindNames());
  LightKind kind;
  try { kind = parseLightKind(stringOf(*kindNode, p + "kind")); }
  catch (const Error& e) { fail(*kindNode, p + "kind", std::string(": ") + e.what()); }
  const LightKindSpec& spec = lightKindSpec(kind);
  Light L = spec.example;
  L.kind = kind;
  std::set<std::string> keys{"kind", "color", spec.strength.key};
  for (const LightParam& q : spec.params) keys.insert(q.name);
  onlyKeys(t, p, keys);
  for (const LightParam& q : spec.params) {
    const toml::node* n = t.get(q.name);
    if (!n) {
      if (q.required) fail(t, table, std::string("(a ") + spec.name + " light) needs " + q.name);
      continue;
    }
    const std::string key = p + q.name;
    switch (q.type) {
      case LightParam::Type::Point: q.setVec(L, positionOf(*n, key)); break;
      case LightParam::Type::Vector: {
        // The length as written, in double: a bound given exactly is in (to the length's own
        // rounding, a few ulps: [5/13, 12/13] x 1000 comes to 1000 + 1 ulp), a hair past it is out.
        const glm::dvec3 v = dvec3Of(*n, key);
        const double len = glm::length(v), ulps = 4.0 * std::numeric_limits<double>::epsilon();
        if (!(len >= q.min * (1.0 - ulps) && len <= q.max * (1.0 + ulps))) {
          std::ostringstream os;
          os << "has length " << limits::shortest(len) << ": it must lie in [" << q.min << ", " << q.max << "] m";
          fail(*n, key, os.str());
        }
        q.setVec(L, glm::vec3(v));
        break;
      }
      case LightParam::Type::Direction: {
        const glm::vec3 v = vec3Of(*n, key);
        glm::vec3 d;
        if (!limits::normalizeDirection(v, d) || glm::length(glm::dvec3(v)) < 1e-6)
          fail(*n, key, "must be a non-zero vector (it is normalised for you)");
        q.setVec(L, d);
        break;
      }
      case LightParam::Type::Length: q.setReal(L, float(numberIn(*n, key, q.min, q.max, "m"))); break;
      case LightParam::Type::Angle: q.setReal(L, float(numberIn(*n, key, q.min, q.max, "degrees"))); break;
      case LightParam::Type::Flag: q.setFlag(L, boolOf(*n, key)); break;
      case LightParam::Type::Points: {
        const toml::array* a = n->as_array();
        if (!a) fail(*n, key, "must be an array of points, like [[0, 1, 0], [1, 1, 0], [0, 1, 1]]");
        if (double(a->size()) < q.min || double(a->size()) > q.max)
          fail(*n, key, "has " + std::to_string(a->size()) + " points: it needs " + std::to_string(int(q.min)) + " to " +
                            std::to_string(int(q.max)));
        L.vertices.clear();
        for (size_t i = 0; i < a->size(); ++i) L.vertices.push_back(positionOf(*a->get(i), key + "[" + std::to_string(i) + "]"));
        break;
      }
    }
  }
  glm::vec3 color(1.0f);
  if (auto n = t.get("color")) {
    color = vec3Of(*n, p + "color");
    for (int c = 0; c < 3; ++c)
      if (color[c] < 0.0f || color[c] > 1.0f) fail(*n, p + "color", "must lie in [0, 1] per channel (the strength key scales it)");
  }
  const toml::node* strength = t.get(spec.strength.key);
  const float s = strength ? float(numberIn(*strength, p + spec.strength.key, 0, 1e6, spec.strength.unit)) : 1.0f;
  L.emission = color * s;
  deriveLight(L);
  if (const std::string why = checkLight(L); !why.empty()) fail(t, table, std::string("(a ") + spec.name + " light): " + why);
  return L;
}

// The file and the overrides as one table. Each text is checked before toml++ reads it (its
// recursion, an override's length); each override then replaces what it names.
toml::table parseConfig(const std::string& path, const std::vector<std::string>& overrides) {
  if (!fs::exists(path)) throw Error(limits::echo(path) + ": no such config file");
  const std::string text = limits::readTextFile(path, limits::kMaxConfigBytes, "a config file");
  checkNesting(text, path);
  for (const std::string& o : overrides) checkNesting(o, overrideSource(o));
  for (const std::string& o : overrides)
    if (o.size() - (o.rfind(kFlagMark, 0) == 0 ? o.find('\n') + 1 : 0) > limits::kMaxOverrideBytes)
      throw Error("--set " + limits::echo(o) + ": longer than " + std::to_string(limits::kMaxOverrideBytes) + " characters");
  try {
    toml::table root = toml::parse(text, path);
    for (const std::string& o : overrides) merge(root, toml::parse(o, overrideSource(o)));
    return root;
  } catch (const toml::parse_error& e) {
    throw Error(where(e.source()) + ": " + std::string(e.description()));
  }
}

// [[lights]]: when given, the config's lights replace the default ones, each read by its kind.
void readLights(const toml::table& root, LabConfig& c) {
  const toml::node* n = root.get("lights");
  if (!n) return;
  const toml::array* a = n->as_array();
  if (!a) fail(*n, "lights", "must be an array of tables: [[lights]] kind = \"sphere\" ...");
  if (a->size() > size_t(kMaxLights))
    fail(*a->get(kMaxLights), "lights", "has " + std::to_string(a->size()) + " entries: at most " + std::to_string(kMaxLights));
  c.lights.clear();
  for (size_t i = 0; i < a->size(); ++i) {
    const std::string p = "lights[" + std::to_string(i) + "].";
    if (!a->get(i)->is_table()) fail(*a->get(i), p.substr(0, p.size() - 1), "must be a table");
    c.lights.push_back(readLight(*a->get(i)->as_table(), p));
  }
}

// A top-level table when given, holding only the keys config_keys.cpp lists under it.
const toml::table* section(const toml::table& root, const std::string& name) {
  const toml::table* t = subTable(root, name, name);
  if (t) onlyKeys(*t, name + ".", configKeysUnder(name));
  return t;
}

// [output]: the frame's size is bounded as a whole (width x height), not only per key.
void readOutput(const toml::table& root, LabConfig& c) {
  const toml::table* t = section(root, "output");
  if (!t) return;
  if (auto n = t->get("width")) c.output.width = integerKey(*n, "output.width");
  if (auto n = t->get("height")) c.output.height = integerKey(*n, "output.height");
  if (double(c.output.width) * c.output.height > double(limits::kMaxOutputPixels))
    fail(*t->get(t->get("height") ? "height" : "width"), "output.width x output.height",
         "= " + std::to_string(c.output.width) + "x" + std::to_string(c.output.height) + " is over the limit of " +
             std::to_string(limits::kMaxOutputPixels) + " pixels (4096x4096, or 8192x2048; docs/limits.md)");
  if (auto n = t->get("exposure")) c.output.exposure = float(numberKey(*n, "output.exposure"));
  if (auto n = t->get("tonemap")) {
    try { c.output.tonemap = parseToneMap(stringOf(*n, "output.tonemap")); }
    catch (const Error& e) { fail(*n, "output.tonemap", std::string(": ") + e.what()); }
  }
  if (auto n = t->get("formats")) {
    auto a = n->as_array();
    if (!a || a->empty()) fail(*n, "output.formats", "must be a non-empty array such as [\"png\", \"exr\"]");
    c.output.formats.clear();
    for (const toml::node& f : *a) {
      const std::string s = stringOf(f, "output.formats");
      if (s != "png" && s != "exr") fail(f, "output.formats", "has '" + limits::echo(s) + "' (known: png, exr)");
      c.output.formats.push_back(s);
    }
  }
}

// [camera]: a target at the position leaves no view direction.
void readCamera(const toml::table& root, LabConfig& c) {
  const toml::table* t = section(root, "camera");
  if (!t) return;
  if (auto n = t->get("position")) c.camera.position = positionOf(*n, "camera.position");
  if (auto n = t->get("target")) c.camera.target = positionOf(*n, "camera.target");
  if (auto n = t->get("fov_y")) c.camera.fovY = float(numberKey(*n, "camera.fov_y"));
  if (glm::length(c.camera.target - c.camera.position) < 1e-6f)
    fail(*t, "camera", "has target = position: the view direction is undefined");
}

// [scene]: the object shown, and each object's own table (all kept: the app switches between them).
void readScene(const toml::table& root, LabConfig& c) {
  const toml::table* t = section(root, "scene");
  if (!t) return;
  if (auto n = t->get("draw_lights")) c.drawLights = boolOf(*n, "scene.draw_lights");
  if (auto n = t->get("object")) {
    try { c.object = parseObjectKind(stringOf(*n, "scene.object")); }
    catch (const Error& e) { fail(*n, "scene.object", std::string(": ") + e.what()); }
  }
  for (const char* name : {"sphere", "plane", "torus"})
    readObject(subTable(*t, name, std::string("scene.") + name), name, c.objects[parseObjectKind(name)]);
}

// [environment]: required; its file is relative to the config's folder (to the cwd from a flag).
void readEnvironment(const toml::table& root, const std::string& path, LabConfig& c) {
  const toml::table* env = subTable(root, "environment", "environment");
  if (!env || !env->get("file")) throw Error(path + ": environment.file is required (an equirectangular .exr/.hdr)");
  onlyKeys(*env, "environment.", configKeysUnder("environment"));
  c.environment.file = resolvePath(*env->get("file"), path);
  if (auto n = env->get("rotation")) c.environment.rotation = float(numberKey(*n, "environment.rotation"));
  if (auto n = env->get("rotation_axis")) {
    c.environment.rotationAxis = vec3Of(*n, "environment.rotation_axis");
    const float len = glm::length(c.environment.rotationAxis);
    if (!std::isfinite(len) || !(len > 1e-6f)) fail(*n, "environment.rotation_axis", "must be a non-zero vector [x, y, z] (the turn is environment.rotation degrees about it)");
  }
  if (auto n = env->get("exposure")) c.environment.exposure = float(numberKey(*n, "environment.exposure"));
  if (auto n = env->get("sh_order")) {
    auto i = n->as_integer();
    const ConfigKey& k = configKey("environment.sh_order");
    if (!i || double(i->get()) < k.min || double(i->get()) > k.max)
      fail(*n, "environment.sh_order", "must be an integer in " + k.rangeText() + " (0: the map as is)");
    c.environment.shOrder = int(i->get());
  }
  if (auto n = env->get("sh_window")) {
    try { c.environment.shWindow = sh::parseWindow(stringOf(*n, "environment.sh_window")); }
    catch (const Error& e) { fail(*n, "environment.sh_window", std::string(": ") + e.what()); }
    // The deringed window keeps irradiance non-negative, not the radiance a background shows.
    if (c.environment.shWindow == sh::Window::Deringed)
      fail(*n, "environment.sh_window", "\"deringed\" is a window for irradiance (sh-irradiance's window = 3), not for the band-limited environment (known here: none, hann, lanczos)");
  }
}

// [lesson]: the classroom's title and caption, text only.
void readLesson(const toml::table& root, LabConfig& c) {
  const toml::table* t = section(root, "lesson");
  if (!t) return;
  if (auto n = t->get("title")) c.lesson.title = stringOf(*n, "lesson.title");
  if (auto n = t->get("caption")) c.lesson.caption = stringOf(*n, "lesson.caption");
}

// [render]: only the backends a config may name (core/backends.h: inConfig).
void readRender(const toml::table& root, LabConfig& c) {
  const toml::table* t = section(root, "render");
  if (!t) return;
  if (auto n = t->get("backend")) {
    c.backend = stringOf(*n, "render.backend");
    const BackendSpec* b = findBackend(c.backend);
    if (!b || !b->inConfig)
      fail(*n, "render.backend", "= '" + limits::echo(c.backend) + "' is unknown (known: " + backendNames(Backends::Config) + ")");
  }
}

// [technique]: required; a name the catalog knows, or all.
void readTechnique(const toml::table& root, const std::string& path, const TechniqueCatalog& catalog, LabConfig& c) {
  const toml::table* tech = subTable(root, "technique", "technique");
  if (!tech || !tech->get("name")) throw Error(path + ": technique.name is required");
  onlyKeys(*tech, "technique.", configKeysUnder("technique"));
  c.technique = stringOf(*tech->get("name"), "technique.name");
  if (c.technique != "all" && !catalog.specs(c.technique)) {
    std::string known;
    for (const std::string& s : catalog.names) known += (known.empty() ? "" : ", ") + s;
    fail(*tech->get("name"), "technique.name", "= '" + limits::echo(c.technique) + "' is unknown (known: " + known + ", or all)");
  }
}

// A setting nothing reads at the others (a seed-chain key under chain = 'accurate') is refused at
// the first such key, naming them all: a value that changes nothing would mislead.
void refuseUnread(const toml::table& t, const std::string& name, const TechniqueCatalog& catalog, const ParamValues& values) {
  const UnreadParams u = catalog.unread ? catalog.unread(name, values) : UnreadParams{};
  if (u.names.empty()) return;
  std::string keys;
  for (const std::string& k : u.names) keys += (keys.empty() ? "" : ", ") + ("params." + name + "." + k);
  const bool one = u.names.size() == 1;
  const std::string choice = "params." + name + "." + u.choice;
  fail(*t.get(u.names[0]), keys,
       std::string(one ? "is" : "are") + " not read" +
           (u.choice.empty() ? ": remove " + std::string(one ? "it" : "them")
                             : " with " + choice + " = '" + values.choice(u.choice) + "': remove " + (one ? "it" : "them") +
                                   ", or set " + choice + " = " + u.readWith));
}

// [params.<technique>]: any technique's, not only the one shown (the app switches between them),
// each value checked by its technique's spec.
void readParams(const toml::table& root, const TechniqueCatalog& catalog, LabConfig& c) {
  const toml::table* t = subTable(root, "params", "params");
  if (!t) return;
  for (const auto& [k, v] : *t) {
    const std::string name(k.str());
    const std::vector<ParamSpec>* specs = catalog.specs(name);
    if (!specs) throw Error(where(k.source()) + ": params." + limits::echo(name) + " names no technique (see `shadelab list`)");
    if (!v.is_table()) fail(v, "params." + name, "must be a table");
    std::set<std::string> known;
    for (const ParamSpec& s : *specs) known.insert(s.name);
    onlyKeys(*v.as_table(), "params." + name + ".", known);
    for (const ParamSpec& s : *specs)
      if (auto n = v.as_table()->get(s.name)) c.params[name].set(s.name, paramValue(*n, "params." + name + "." + s.name, s));
    refuseUnread(*v.as_table(), name, catalog, c.params[name]);
  }
}

}  // namespace

// The tables in a fixed order: a config with several errors reports the same first one every time.
LabConfig loadConfig(const std::string& path, const std::vector<std::string>& overrides,
                     const TechniqueCatalog& catalog) {
  const toml::table root = parseConfig(path, overrides);
  LabConfig c;
  c.path = path;
  for (ObjectKind k : {ObjectKind::Sphere, ObjectKind::Plane, ObjectKind::Torus}) c.objects[k] = defaultObject(k);
  for (const std::string& name : catalog.names) c.params[name] = ParamValues(*catalog.specs(name));
  onlyKeys(root, "", configKeysUnder(""));
  readLights(root, c);
  readOutput(root, c);
  readCamera(root, c);
  readScene(root, c);
  readEnvironment(root, path, c);
  readLesson(root, c);
  readRender(root, c);
  readTechnique(root, path, catalog, c);
  readParams(root, catalog, c);
  return c;
}

SceneObject defaultObject(ObjectKind k) {
  switch (k) {
    case ObjectKind::Sphere: return SceneObject{ObjectKind::Sphere, {0, 0, 0}, 1.0f, 0.35f};
    case ObjectKind::Plane: return SceneObject{ObjectKind::Plane, {0, -1, 0}, 2.0f, 0.0f};
    case ObjectKind::Torus: return SceneObject{ObjectKind::Torus, {0, 0, 0}, 0.8f, 0.3f};
  }
  throw Error("defaultObject: unknown object kind");
}

void parseSizeFlag(const std::string& s, const std::string& flag, int& w, int& h, bool positive) {
  char x = 0, extra = 0;
  std::istringstream is(s);
  if (!(is >> w >> x >> h) || (x != 'x' && x != 'X') || (is >> extra) || (positive && (w <= 0 || h <= 0)))
    throw Error(flag + " " + limits::echo(s) + ": expected WxH, e.g. 1280x720");
}

std::vector<std::string> flagOverrides(const SceneFlagValues& f) {
  // A TOML basic string with every quote, backslash and control character escaped: any path
  // (quotes, newlines) is passed as it is.
  auto quote = [](const std::string& s) {
    if (s.size() > limits::kMaxOverrideBytes)
      throw Error("a flag value of " + std::to_string(s.size()) + " characters: at most " + std::to_string(limits::kMaxOverrideBytes));
    std::string q = "\"";
    for (char ch : s) {
      const unsigned char u = (unsigned char)ch;
      if (ch == '"' || ch == '\\') q += '\\', q += ch;
      else if (u < 0x20 || u == 0x7f) {
        char b[8];
        std::snprintf(b, sizeof b, "\\u%04x", u);
        q += b;
      } else q += ch;
    }
    return q + "\"";
  };
  // Each override's first line names the flag it came from (loadConfig's errors name it).
  auto from = [](const char* flag, const std::string& v) { return std::string(kFlagMark) + flag + " " + limits::echo(v) + "\n"; };
  std::vector<std::string> o;
  if (!f.technique.empty()) o.push_back(from("--technique", f.technique) + "technique.name = " + quote(f.technique));
  if (!f.env.empty()) o.push_back(from("--env", f.env) + "environment.file = " + quote(f.env));
  if (!f.backend.empty()) o.push_back(from("--backend", f.backend) + "render.backend = " + quote(f.backend));
  if (!f.object.empty()) o.push_back(from("--object", f.object) + "scene.object = " + quote(f.object));
  if (!f.size.empty()) {
    int w = 0, h = 0;
    parseSizeFlag(f.size, "--size", w, h);
    o.push_back(from("--size", f.size) + "output.width = " + std::to_string(w) + "\noutput.height = " + std::to_string(h));
  }
  return o;
}

}  // namespace shadelab
