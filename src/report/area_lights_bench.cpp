// `shadelab bench area-lights`: GGX specular from rect, sphere and tube lights by each shipped
// approximation (LTC with exact clipping or clipless, its tables' size and precision; Karis's
// representative point at both constants, renormalised or not; the light seen as a point at its
// centre) against the exact integral over the light (lighting/area_reference.h), over roughness x
// view angle x light elevation on the plane and the sphere; and each one's GL frame against a
// point light's in the same run (report/benchmarks.h).
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "core/conventions.h"
#include "core/error.h"
#include "core/progress.h"
#include "core/timing.h"
#include "render/gl_renderer.h"
#include "render/job.h"
#include "report/bench_doc.h"
#include "report/benchmarks.h"
#include "report/reference_cache.h"
#include "technique/registry.h"

namespace shadelab::report {

namespace {

constexpr double kDeg = conv::kPiD / 180.0;
// A metal: the specular alone (no diffuse, no ambient), bright enough to read in display space.
const glm::vec3 kF0{0.95f, 0.93f, 0.88f};
constexpr float kRadiance = 4.0f;
constexpr float kStraddleTilt = float(20.0 * kDeg);  // a tube straddling the horizon

// One approximation: a technique and the parameters that make it that one, each by its label as
// the config and `shadelab list` write it (a choice's option, a flag's true or false).
struct Variant {
  std::string name;
  std::string technique;
  std::vector<std::pair<std::string, std::string>> params;
  std::string alone;  // the variant its own step is measured against ("": none)
};

// The approximations of one technique, with the baseline each is read against: measured under
// the kinds that technique shades (its registry row's LightUse).
struct VariantGroup {
  std::string technique;
  std::vector<Variant> variants;
};

const std::vector<VariantGroup>& variantGroups() {
  static const std::vector<VariantGroup> groups{
      {"ltc",
       {{"ltc clip, 64^2 float", "ltc", {{"horizon", "clip"}, {"table_size", "64"}, {"precision", "float"}}, ""},
        {"ltc sphere-table, 64^2 float", "ltc", {{"horizon", "sphere-table"}, {"table_size", "64"}, {"precision", "float"}},
         "ltc clip, 64^2 float"},
        {"ltc sphere-analytic, 64^2 float", "ltc", {{"horizon", "sphere-analytic"}, {"table_size", "64"}, {"precision", "float"}},
         "ltc clip, 64^2 float"},
        {"ltc clip, 64^2 half", "ltc", {{"horizon", "clip"}, {"table_size", "64"}, {"precision", "half"}}, "ltc clip, 64^2 float"},
        {"ltc clip, 32^2 float", "ltc", {{"horizon", "clip"}, {"table_size", "32"}, {"precision", "float"}}, "ltc clip, 64^2 float"},
        {"ltc clip, 32^2 half", "ltc", {{"horizon", "clip"}, {"table_size", "32"}, {"precision", "half"}}, "ltc clip, 64^2 float"},
        {"point at the centre (ggx)", "ggx", {}, ""}}},
      {"representative-point",
       {{"karis 1/3, renormalised", "representative-point", {{"method", "karis"}, {"widening", "1/3"}, {"renormalise", "true"}}, ""},
        {"karis 1/2, renormalised", "representative-point", {{"method", "karis"}, {"widening", "1/2"}, {"renormalise", "true"}}, ""},
        {"karis 1/3, not renormalised", "representative-point",
         {{"method", "karis"}, {"widening", "1/3"}, {"renormalise", "false"}}, "karis 1/3, renormalised"},
        {"point at the centre", "representative-point", {{"method", "point"}}, ""}}},
  };
  return groups;
}

// The variants measured under a light of this kind: those of every group whose technique shades it.
std::vector<Variant> variantsFor(LightKind kind) {
  std::vector<Variant> out;
  for (const VariantGroup& g : variantGroups())
    if (findTechnique(g.technique).lights.shades(kind)) out.insert(out.end(), g.variants.begin(), g.variants.end());
  return out;
}

// A variant's parameter from its label; a label the technique's row does not have (an option
// renamed there) is a bug here, named, not another setting measured under this one's name.
ParamValue valueByLabel(const Technique& t, const std::string& name, const std::string& label) {
  for (const ParamSpec& p : t.params) {
    if (p.name != name) continue;
    if (p.type == ParamType::Choice && p.choiceIndex(label) >= 0) return p.choiceIndex(label);
    if (p.type == ParamType::Bool && (label == "true" || label == "false")) return label == "true";
    throw InternalError("area-lights: " + t.name + "." + name + " has no value '" + label + "'");
  }
  throw InternalError("area-lights: " + t.name + " has no parameter '" + name + "'");
}

// The material of every variant and of the reference: GGX at roughness r over no diffuse.
ParamValues materialParams(const Technique& t, double roughness) {
  ParamValues p(t.params);
  for (const ParamSpec& s : t.params) {
    if (s.name == "albedo" || s.name == "ambient_radiance") p.set(s.name, glm::vec3(0.0f));
    if (s.name == "f0" || s.name == "specular") p.set(s.name, kF0);
    if (s.name == "roughness") p.set(s.name, float(roughness));
  }
  return p;
}

// The kind's benchmark light (its build(): a rect 0.9 m x 0.4 m, a sphere of radius 0.3 m, a
// tube 1.2 m long) at `centre`, lit towards `facing`, tilted by `tilt`, at kRadiance.
Light areaLight(LightKind kind, glm::vec3 centre, glm::vec3 facing, float tilt = 0.0f) {
  Light L = placeLight(kind, centre, facing, tilt);
  L.emission = glm::vec3(kRadiance);
  return L;
}

struct Cell {
  std::string object, elevation, view;
  double roughness;
  RenderJob job;  // its technique and parameters are set per variant
};

// The plane (a 4 m square at y = 0) seen from `viewDeg` above it; the light behind the plane's
// centre from the camera, `elevation` above the plane (above: 45 deg; grazing: 12 deg, wholly
// above; straddling: its centre level with the plane, half below its horizon). The sphere (radius
// 1) from its default camera; the light in front and above; to one side and a little behind, so
// that the lit crescent sees it from 40 deg at the limb down to the horizon (grazing); or close
// beside it, straddling the horizon of the points near the terminator. A tube straddling is
// tilted 20 deg, so that one end is below the horizon and the other above.
RenderJob sceneFor(const std::string& object, LightKind kind, const std::string& elevation, double viewDeg, int w, int h) {
  RenderJob job;
  job.width = w, job.height = h;
  if (object == "plane") {
    job.object.kind = ObjectKind::Plane;
    job.object.center = glm::vec3(0.0f);
    job.object.radius = 2.0f;
    const float v = float(viewDeg * kDeg);
    job.camera = Camera{{0.0f, 3.2f * std::sin(v), 3.2f * std::cos(v)}, {0.0f, 0.0f, 0.0f}, 50};
    const double e = elevation == "above" ? 45.0 : elevation == "grazing" ? 12.0 : 0.0;
    // Straddling, just past the plane's edge: no shaded point lies inside the light.
    const double d = elevation == "grazing" ? 2.0 : elevation == "straddling" ? 2.35 : 1.6;
    const glm::vec3 c(0.0f, float(d * std::sin(e * kDeg)), -float(d * std::cos(e * kDeg)));
    job.lights = {areaLight(kind, c, glm::vec3(0.0f), elevation == "straddling" ? kStraddleTilt : 0.0f)};
  } else {
    job.object.kind = ObjectKind::Sphere;
    job.object.center = glm::vec3(0.0f);
    job.object.radius = 1.0f;
    job.camera = Camera{{0.0f, 0.6f, 3.2f}, {0.0f, 0.0f, 0.0f}, 45};
    const glm::vec3 c = elevation == "above"     ? 2.2f * glm::normalize(glm::vec3(0.5f, 1.0f, 0.6f))
                        : elevation == "grazing" ? 2.4f * glm::normalize(glm::vec3(1.0f, 0.25f, -0.3f))
                                                 : 1.45f * glm::normalize(glm::vec3(1.0f, 0.4f, 0.3f));
    job.lights = {areaLight(kind, c, glm::vec3(0.0f), elevation == "straddling" ? kStraddleTilt : 0.0f)};
  }
  return job;
}

void setVariant(RenderJob& job, const Variant& v, double roughness) {
  job.technique = &findTechnique(v.technique);
  job.params = materialParams(*job.technique, roughness);
  for (const auto& [name, label] : v.params) job.params.set(name, valueByLabel(*job.technique, name, label));
}

// The tables as the printer shows them (report/bench_printer.h): each cell, each variant against
// the one it changes, the frames, then the answer.
void showAreaLightsTables(BenchDoc& doc, const AreaLightsBenchOptions& o) {
  doc.show("area_lights", "each approximation against the exact integral, cell by cell",
           {"object", "light", "elevation", "view_deg", "roughness", "case", "rel_rmse", "display_rmse", "ref_rel_rmse", "ref_display_rmse"});
  doc.show("area_lights_alone", "a variant against the one it changes (its own step)",
           {"object", "light", "elevation", "view_deg", "roughness", "case", "against", "rel_rmse", "display_rmse"});
  if (o.backend != "none")
    doc.show("area_lights_frame", "each approximation's GL frame against a point light's", {"light", "case", "gl_ms", "point_gl_ms", "over_point"});
  doc.show("area_lights_summary",
           "specular from area lights: which approximation (median and worst over view x roughness; ref_*: the reference's own "
           "error, worst over them; over_point -1: not timed)",
           {"light", "object", "elevation", "case", "rel_rmse", "max_rel_rmse", "display_rmse", "max_display_rmse", "ref_rel_rmse",
            "ref_display_rmse", "over_point"});
}

// A cell and the light kind it is lit by.
struct Job {
  LightKind kind;
  Cell cell;
};
// Per light|object|elevation, per variant: every cell's rel and display error, to summarise.
struct Figures {
  std::vector<double> rel, disp;
  double refRel = 0, refDisp = 0;  // the reference's own error, the worst over the cells
};
using Summary = std::map<std::string, std::map<std::string, Figures>>;

// Every variant of one cell against the exact integral (ggx's reference: Lambert + GGX, the exact
// integral over each light, the same material), and against the variant it changes.
void measureCell(const Job& jb, const AreaLightsBenchOptions& o, ProgressLine& progress, BenchDoc& doc, Summary& summary) {
  const DisplaySpec display{};
  const Cell& c = jb.cell;
  const std::vector<Variant> variants = variantsFor(jb.kind);
  RenderJob refJob = c.job;
  refJob.technique = &findTechnique("ggx");
  refJob.params = materialParams(*refJob.technique, c.roughness);
  CachedReference ref;
  {
    auto t = progress.time("references");
    bool cached = false;
    ref = referenceFor(refJob, [] { return Precomputed{}; }, o.cache, cached);
  }
  const PixelMask mask = surfaceMask(refJob);
  const DiffStats own = referenceOwnError(ref, mask, display);
  std::map<std::string, Image> images;
  {
    auto t = progress.time("twins");
    for (const Variant& v : variants) {
      RenderJob j = c.job;
      setVariant(j, v, c.roughness);
      images[v.name] = renderCpu(j, precomputeFor(j));
    }
  }
  for (const Variant& v : variants) {
    const DiffStats d = diffImages(images[v.name], ref.reference, DiffOptions{&mask, display});
    Figures& f = summary[std::string(lightKindName(jb.kind)) + "|" + c.object + "|" + c.elevation][v.name];
    f.rel.push_back(d.relRmse), f.disp.push_back(d.displayRmse);
    f.refRel = std::max(f.refRel, own.relRmse), f.refDisp = std::max(f.refDisp, own.displayRmse);
    Json row = {{"object", c.object}, {"light", lightKindName(jb.kind)}, {"elevation", c.elevation}, {"view_deg", c.view},
                {"roughness", c.roughness}, {"case", v.name}, {"technique", v.technique},
                {"against", "the exact integral over the light (lighting/area_reference.h)"}};
    row.update(diffFields(d));
    row.update(Json{{"display_rmse", d.displayRmse}, {"display_max", d.displayMax}, {"ref_pixels", own.pixels},
                    {"ref_rel_rmse", own.relRmse}, {"ref_display_rmse", own.displayRmse}, {"reference_quality", kReferenceQuality}});
    doc.add("area_lights", row);
    if (!v.alone.empty()) {
      const DiffStats a = diffImages(images[v.name], images[v.alone], DiffOptions{&mask, display});
      doc.add("area_lights_alone", {{"object", c.object}, {"light", lightKindName(jb.kind)}, {"elevation", c.elevation},
                                    {"view_deg", c.view}, {"roughness", c.roughness}, {"case", v.name}, {"against", v.alone},
                                    {"rel_rmse", a.relRmse}, {"display_rmse", a.displayRmse}, {"pixels", a.pixels}});
    }
  }
}

// GL frame time against a point light's, in one run, on one scene per light kind: light|variant -> the ratio.
std::map<std::string, double> measureFrames(const AreaLightsBenchOptions& o, const std::vector<LightKind>& kinds,
                                            const Environment& black, ProgressLine& progress, BenchDoc& doc) {
  std::map<std::string, double> overPoint;
  auto t = progress.time("frames");
  GlRenderer gl(o.backend);
  doc.notef("GL frame at %dx%d on %s, median of %d (the plane, the light above, view 30 deg, r = 0.3), "
            "against a point light at the light's centre shaded by ggx", o.timeWidth, o.timeHeight, gl.description().c_str(), o.frames);
  auto frame = [&](RenderJob j) {
    const Precomputed pre = precomputeFor(j);
    gl.prepare(j, pre);
    gl.draw();
    return medianMs(o.frames, [&] { gl.draw(); });
  };
  for (LightKind kind : kinds) {
    RenderJob base = sceneFor("plane", kind, "above", 30.0, o.timeWidth, o.timeHeight);
    base.env = &black;
    RenderJob point = base;
    point.lights = {placeLight(LightKind::Point, base.lights[0].position, glm::vec3(0.0f))};
    setVariant(point, Variant{"point light", "ggx", {}, ""}, 0.3);
    const double pointMs = frame(point);
    for (const Variant& v : variantsFor(kind)) {
      RenderJob j = base;
      setVariant(j, v, 0.3);
      const double ms = frame(j);
      overPoint[std::string(lightKindName(kind)) + "|" + v.name] = ms / pointMs;
      doc.add("area_lights_frame", {{"light", lightKindName(kind)}, {"case", v.name}, {"technique", v.technique},
                                    {"backend", o.backend}, {"device", gl.description()}, {"width", o.timeWidth},
                                    {"height", o.timeHeight}, {"gl_ms", ms}, {"point_gl_ms", pointMs}, {"over_point", ms / pointMs}});
    }
  }
  return overPoint;
}

// The answer: per light, object and elevation, each approximation's median and worst error
// over the views and roughness values, with its frame cost (-1: not timed).
void summarise(const Summary& summary, const std::map<std::string, double>& overPoint, BenchDoc& doc) {
  for (const auto& [key, byVariant] : summary) {
    const size_t a = key.find('|'), b = key.rfind('|');
    const std::string light = key.substr(0, a), object = key.substr(a + 1, b - a - 1), elevation = key.substr(b + 1);
    for (const Variant& v : variantsFor(parseLightKind(light))) {
      const auto it = byVariant.find(v.name);
      if (it == byVariant.end()) continue;
      const Figures& f = it->second;
      const auto op = overPoint.find(light + "|" + v.name);
      const double ratio = op == overPoint.end() ? -1.0 : op->second;
      const double relMax = *std::max_element(f.rel.begin(), f.rel.end()), dispMax = *std::max_element(f.disp.begin(), f.disp.end());
      doc.add("area_lights_summary", {{"light", light}, {"object", object}, {"elevation", elevation}, {"case", v.name},
                                      {"technique", v.technique}, {"rel_rmse", median(f.rel)}, {"max_rel_rmse", relMax},
                                      {"display_rmse", median(f.disp)}, {"max_display_rmse", dispMax}, {"ref_rel_rmse", f.refRel},
                                      {"ref_display_rmse", f.refDisp}, {"over_point", ratio}});
    }
  }
}

}  // namespace

std::vector<LightKind> areaLightsBenchKinds() {
  std::vector<LightKind> out;
  for (const LightKindSpec* k : lightKinds())
    if (k->build && k->intersect) out.push_back(k->kind);
  return out;
}

std::string areaLightsBenchKindNames(const std::string& sep) {
  std::string out;
  for (LightKind k : areaLightsBenchKinds()) out += (out.empty() ? "" : sep) + lightKindName(k);
  return out;
}

namespace {
// A list flag names each value once: a repeat would measure its cells twice and count them twice
// in the summary's medians.
template <class T>
void refuseRepeats(const char* flag, const std::vector<T>& values) {
  for (size_t i = 0; i < values.size(); ++i)
    for (size_t j = 0; j < i; ++j)
      if (values[i] == values[j]) {
        std::ostringstream v;
        v << values[i];
        throw Error(std::string(flag) + ": " + v.str() + " is given twice");
      }
}
}  // namespace

BenchDoc runAreaLightsBench(const AreaLightsBenchOptions& o) {
  refuseRepeats("--roughness", o.roughness), refuseRepeats("--views", o.views), refuseRepeats("--elevations", o.elevations),
      refuseRepeats("--objects", o.objects), refuseRepeats("--lights", o.lights);
  for (double r : o.roughness)
    if (!(r >= 0.05 && r <= 1.0)) throw Error("--roughness: each value must be in [0.05, 1]");
  for (double v : o.views)
    if (!(v >= 2.0 && v <= 90.0)) throw Error("--views: each value must be in [2, 90] degrees");
  for (const std::string& e : o.elevations)
    if (e != "above" && e != "grazing" && e != "straddling") throw Error("--elevations: above, grazing or straddling, not " + e);
  for (const std::string& ob : o.objects)
    if (ob != "plane" && ob != "sphere") throw Error("--objects: plane or sphere, not " + ob);
  std::vector<LightKind> kinds;
  const std::vector<LightKind> known = areaLightsBenchKinds();
  for (const std::string& l : o.lights) {
    const auto k = std::find_if(known.begin(), known.end(), [&](LightKind x) { return l == lightKindName(x); });
    if (k == known.end()) throw Error("--lights: " + areaLightsBenchKindNames(", ") + ", not " + limits::echo(l));
    kinds.push_back(*k);
  }
  const Environment black = makeEnvironment(Image(64, 32, glm::vec3(0.0f)), 0, 0, "black");
  BenchDoc doc("area-lights", "specular from area lights: which approximation");
  doc.settings() = {{"roughness", o.roughness}, {"views_deg", o.views},  {"elevations", o.elevations},
                    {"objects", o.objects},     {"lights", o.lights},    {"width", o.width},
                    {"height", o.height},       {"frames", o.frames},    {"time_width", o.timeWidth},
                    {"time_height", o.timeHeight}, {"backend", o.backend}, {"f0", {kF0.x, kF0.y, kF0.z}},
                    {"radiance", kRadiance}};
  doc.notef("GGX specular (F0 %.2f %.2f %.2f, no diffuse) from one light of radiance %g against the exact integral over\n"
            "its visible part (lighting/area_reference.h), over the object's pixels at %dx%d; %d OpenMP threads.\n"
            "display_rmse in 8-bit sRGB codes (exposure 0, ACES); ref_*: the reference against itself at %dx its nodes.",
            kF0.x, kF0.y, kF0.z, kRadiance, o.width, o.height, omp_get_max_threads(), kCheckQuality);
  showAreaLightsTables(doc, o);
  // Every (object, light, elevation, view, roughness) cell.
  std::vector<Job> cells;
  for (const std::string& object : o.objects)
    for (LightKind kind : kinds)
      for (const std::string& elevation : o.elevations)
        for (double view : object == "plane" ? o.views : std::vector<double>{0.0})
          for (double r : o.roughness) {
            Cell c{object, elevation, object == "plane" ? std::to_string(int(view)) : "default", r,
                   sceneFor(object, kind, elevation, view, o.width, o.height)};
            c.job.env = &black;
            cells.push_back({kind, std::move(c)});
          }
  Summary summary;
  ProgressLine progress("area-lights", cells.size());
  for (const Job& jb : cells) {
    measureCell(jb, o, progress, doc, summary);
    progress.step(jb.cell.object + " " + lightKindName(jb.kind) + " " + jb.cell.elevation);
  }
  summarise(summary, o.backend == "none" ? std::map<std::string, double>{} : measureFrames(o, kinds, black, progress, doc), doc);
  progress.finish();
  return doc;
}

}  // namespace shadelab::report
