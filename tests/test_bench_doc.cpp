// The one benchmark schema (report/bench_doc.h) and the registry sweeps the benchmarks share
// (report/sweep.h).
#include <doctest/doctest.h>

#include <cmath>
#include <set>

#include "core/error.h"
#include "report/bench_doc.h"
#include "report/bench_printer.h"
#include "report/measurement_row.h"
#include "report/sweep.h"
#include "technique/registry.h"

using namespace shadelab;

TEST_CASE("bench doc: the envelope and only the used fields with their meanings") {
  report::BenchDoc doc("example", "what an example costs");
  doc.settings() = {{"runs", 3}};
  doc.add("t", {{"technique", "lambert"}, {"ms", 1.5}});
  const report::Json j = doc.toJson();
  CHECK(j["schema"] == report::BenchDoc::kSchema);
  CHECK(j["benchmark"] == "example");
  CHECK(j["question"] == "what an example costs");
  CHECK(j["settings"]["runs"] == 3);
  CHECK(j["machine"].contains("online_cpus"));
  CHECK(j["rows"][0]["table"] == "t");
  CHECK(j["fields"].size() == 3);  // table, technique, ms
  CHECK(j["fields"]["ms"] == std::string(report::findBenchField("ms")->meaning));
}

TEST_CASE("bench doc: a key outside the vocabulary is a bug and a non-finite figure a measurement error") {
  report::BenchDoc unknown("example", "q");
  unknown.add("t", {{"rel_rmse_vs_reference", 0.1}});  // the old lights bench's name for rel_rmse
  CHECK_THROWS_AS(unknown.toJson(), InternalError);
  report::BenchDoc nan("example", "q");
  nan.add("t", {{"rel_rmse", std::nan("")}});
  CHECK_THROWS_AS(nan.toJson(), Error);
}

TEST_CASE("bench printer: a shown table as text and every table as CSV - a column outside the vocabulary is a bug") {
  report::BenchDoc doc("example", "q");
  doc.note("one note");
  doc.show("t", "the t table", {"technique", "ms", "exact"});
  doc.add("t", {{"technique", "lambert"}, {"ms", 12.5}, {"exact", true}});
  doc.add("t", {{"technique", "phong, \"seed\""}, {"ms", 123456.0}});
  doc.add("u", {{"case", "not shown"}, {"pixels", 4}});
  const std::string text = report::benchText(doc);
  CHECK(text == "one note\n"
                "\nthe t table\n"
                "  technique         ms exact\n"
                "  lambert         12.5 yes\n"
                "  phong, \"seed\" 123456 -\n");
  CHECK(report::benchCsv(doc) == "table,technique,ms,exact,case,pixels\n"
                                 "\"t\",\"lambert\",12.5,1,,\n"
                                 "\"t\",\"phong, \"\"seed\"\"\",123456.0,,,\n"
                                 "\"u\",,,,\"not shown\",4\n");
  CHECK_THROWS_AS(doc.show("t", "x", {"rel_rmse_vs_reference"}), InternalError);
}

TEST_CASE("bench vocabulary: one meaning a key") {
  std::set<std::string_view> keys;
  for (const report::BenchField& f : report::benchFields()) {
    CHECK_MESSAGE(keys.insert(f.key).second, "twice: " << f.key);
    CHECK(!f.meaning.empty());
  }
}

TEST_CASE("sweep row: one table writes - reads back and checks every field - each with a meaning") {
  report::Measurement m;
  m.technique = "sh-irradiance", m.family = "irradiance", m.env = "city", m.param = "order", m.value = "4";
  m.precomputeMs = 1.25, m.frameMsOsmesa = -1, m.frameMsEgl = 0.5, m.cpuMs = 3, m.bytes = 48, m.pixels = 100;
  m.relRmse = 0.01, m.maxRel = 0.2, m.p99Rel = 0.1, m.maxAbsOverPeak = 0.05, m.displayRmse = 1.5, m.displayMax = 7;
  m.frameRelRmse = 0.02, m.twinVerdict = "WARN", m.referenceQuality = 2, m.refPixels = 25, m.refRelRmse = 1e-4;
  m.refP99Rel = 2e-4, m.refDisplayRmse = 0.1, m.referenceMs = 9, m.referenceCached = true, m.relNearReference = true;
  const report::Json j = report::measurementJson(m);
  REQUIRE(j.size() == report::measurementFields().size());
  for (const report::MeasurementField& f : report::measurementFields()) {
    CAPTURE(f.key);
    CHECK(report::findBenchField(f.key) != nullptr);  // bench.json's "fields" and the report's tooltips say what it is
  }
  CHECK(report::measurementJson(report::measurementFrom(j, "row")) == j);
  const std::string csv = report::measurementCsv({m});
  CHECK(csv.substr(0, csv.find('\n')) .find("technique,family,env,param,value,precompute_ms,") == 0);
  CHECK(csv.find("\"sh-irradiance\",\"irradiance\",\"city\",\"order\",\"4\",1.25,-1.0,0.5,3.0,48,100,") != std::string::npos);
  const auto errorWith = [&](const char* key, report::Json value) {
    report::Json bad = j;
    if (value.is_discarded()) bad.erase(key);
    else bad[key] = value;
    try {
      report::measurementFrom(bad, "f: rows[0]");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK(errorWith("cpu_ms", report::Json(report::Json::value_t::discarded)).find("f: rows[0] has no \"cpu_ms\"") == 0);
  CHECK(errorWith("cpu_ms", -1) == "f: rows[0].cpu_ms must be a finite number >= 0");
  CHECK(errorWith("frame_ms_egl", -2) == "f: rows[0].frame_ms_egl must be a finite number >= -1");
  CHECK(errorWith("bytes", 1.5) == "f: rows[0].bytes must be a whole number >= 0");
  CHECK(errorWith("exact", 1) == "f: rows[0].exact must be true or false");
  CHECK(errorWith("env", 3) == "f: rows[0].env must be a string");
  CHECK(errorWith("reference_quality", 65) == "f: rows[0].reference_quality must be in [1, 64]");
  CHECK(errorWith("twin_verdict", "OK") == "f: rows[0].twin_verdict must be \"PASS\", \"WARN\", \"FAIL\" or \"\"");
  CHECK(errorWith("technique", "nothing").find("is no technique of this shadelab") != std::string::npos);
  CHECK(errorWith("family", "reflection") == "f: rows[0].family 'reflection' is not sh-irradiance's (irradiance)");
}

TEST_CASE("sweeps: a value that needs another setting sets and names it and a grid crosses two sweeps") {
  const Technique& map = findTechnique("irradiance-map");
  const ParamValues base(map.params);
  bool sawSh = false;
  for (const report::SweepCase& c : report::sweepCases(map, base)) {
    CHECK((c.param.empty() || c.params.all() != base.all()));  // no case repeats the defaults
    if (c.param == "sh_order") {
      sawSh = true;
      CHECK(c.params.integer("method") == 1);
      CHECK(c.value.find("(method=1)") != std::string::npos);
    }
  }
  CHECK(sawSh);
  const Technique& sh = findTechnique("sh-irradiance");
  const auto grid = report::sweepGrid(sh, ParamValues(sh.params), "order", "window");
  CHECK(grid.size() == (sh.param("order")->sweep.size() + 1) * (sh.param("window")->sweep.size() + 1));
  CHECK(grid.front().label() == "order=1 window=0");
  CHECK_THROWS_AS(report::sweepGrid(sh, ParamValues(sh.params), "order", "no_such"), Error);
}
