#include "report/measurement_row.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.h"
#include "core/limits.h"
#include "technique/registry.h"

namespace shadelab::report {

namespace {

// A technique of this shadelab, of its own family: the advisor recommends it by name and kind.
void ownFamily(const Measurement& m, const std::string& where) {
  const auto& ts = techniques();
  const auto t = std::find_if(ts.begin(), ts.end(), [&](const Technique& x) { return x.name == m.technique; });
  if (t == ts.end())
    throw Error(where + ".technique '" + limits::echo(m.technique) + "' is no technique of this shadelab (`shadelab list` names them)");
  if (m.family != t->family) throw Error(where + ".family '" + limits::echo(m.family) + "' is not " + t->name + "'s (" + t->family + ")");
}

void knownVerdict(const Measurement& m, const std::string& where) {
  const std::string& v = m.twinVerdict;
  if (v != "" && v != "PASS" && v != "WARN" && v != "FAIL") throw Error(where + ".twin_verdict must be \"PASS\", \"WARN\", \"FAIL\" or \"\"");
}

using M = Measurement;
const MeasurementField kFields[] = {
    {"technique", &M::technique},
    {"family", &M::family, 0, 0, ownFamily},
    {"env", &M::env},
    {"param", &M::param},
    {"value", &M::value},
    {"precompute_ms", &M::precomputeMs},
    {"frame_ms_osmesa", &M::frameMsOsmesa, -1},
    {"frame_ms_egl", &M::frameMsEgl, -1},
    {"cpu_ms", &M::cpuMs},
    {"bytes", &M::bytes},
    {"pixels", &M::pixels},
    {"rel_rmse", &M::relRmse},
    {"max_rel", &M::maxRel},
    {"p99_rel", &M::p99Rel},
    {"max_abs_over_peak", &M::maxAbsOverPeak},
    {"display_rmse", &M::displayRmse},
    {"display_max", &M::displayMax},
    {"frame_rel_rmse", &M::frameRelRmse},
    {"twin_verdict", &M::twinVerdict, 0, 0, knownVerdict},
    {"reference_quality", &M::referenceQuality, 1, 64},
    {"ref_pixels", &M::refPixels},
    {"ref_rel_rmse", &M::refRelRmse},
    {"ref_p99_rel", &M::refP99Rel},
    {"ref_display_rmse", &M::refDisplayRmse},
    {"rel_near_reference", &M::relNearReference},
    {"display_near_reference", &M::displayNearReference},
    {"reference_ms", &M::referenceMs},
    {"reference_cached", &M::referenceCached},
    {"exact", &M::exact},
};

std::string str(const Json& v, const std::string& at) {
  if (!v.is_string()) throw Error(at + " must be a string");
  return v.get<std::string>();
}

double num(const Json& v, const std::string& at, double lo) {
  if (!v.is_number()) throw Error(at + " must be a number");
  const double d = v.get<double>();
  if (!std::isfinite(d) || d < lo || d > 1e300) throw Error(at + " must be a finite number >= " + std::to_string(int(lo)));
  return d;
}

size_t count(const Json& v, const std::string& at) {
  if (!v.is_number_unsigned() && !(v.is_number_integer() && v.get<long long>() >= 0)) throw Error(at + " must be a whole number >= 0");
  return v.get<size_t>();
}

bool flag(const Json& v, const std::string& at) {
  if (!v.is_boolean()) throw Error(at + " must be true or false");
  return v.get<bool>();
}

std::string csvCell(const Json& v) {
  if (v.is_string()) return "\"" + v.get<std::string>() + "\"";
  if (v.is_boolean()) return v.get<bool>() ? "1" : "0";
  return v.dump();
}

}  // namespace

std::span<const MeasurementField> measurementFields() { return kFields; }

Json measurementJson(const Measurement& m) {
  Json j = Json::object();
  for (const MeasurementField& f : kFields)
    std::visit([&](auto member) { j[std::string(f.key)] = m.*member; }, f.member);
  return j;
}

Measurement measurementFrom(const Json& row, const std::string& where) {
  if (!row.is_object()) throw Error(where + " must be an object");
  Measurement m;
  for (const MeasurementField& f : kFields) {
    const std::string key(f.key), at = where + "." + key;
    const auto it = row.find(key);
    if (it == row.end())
      throw Error(where + " has no \"" + key + "\" (not a bench.json of this version of `shadelab bench`: run it again)");
    const Json& v = *it;
    if (auto p = std::get_if<std::string M::*>(&f.member)) m.*(*p) = str(v, at);
    if (auto p = std::get_if<double M::*>(&f.member)) m.*(*p) = num(v, at, f.lowest);
    if (auto p = std::get_if<size_t M::*>(&f.member)) m.*(*p) = count(v, at);
    if (auto p = std::get_if<bool M::*>(&f.member)) m.*(*p) = flag(v, at);
    if (auto p = std::get_if<int M::*>(&f.member)) {
      const size_t n = count(v, at);
      if (double(n) < f.lowest || double(n) > f.highest)
        throw Error(at + " must be in [" + std::to_string(int(f.lowest)) + ", " + std::to_string(int(f.highest)) + "]");
      m.*(*p) = int(n);
    }
    if (f.check) f.check(m, where);
  }
  return m;
}

std::string measurementCsv(const std::vector<Measurement>& rows) {
  std::ostringstream csv;
  bool first = true;
  for (const MeasurementField& f : kFields) csv << (first ? "" : ",") << f.key, first = false;
  csv << "\n";
  for (const Measurement& m : rows) {
    const Json row = measurementJson(m);  // kept: items() of a temporary would dangle
    first = true;
    for (const auto& [k, v] : row.items()) csv << (first ? "" : ",") << csvCell(v), first = false;
    csv << "\n";
  }
  return csv.str();
}

}  // namespace shadelab::report
