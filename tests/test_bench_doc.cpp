// The one benchmark schema (report/bench_doc.h) and the registry sweeps the benchmarks share
// (report/sweep.h).
#include <doctest/doctest.h>

#include <cmath>
#include <set>

#include "core/error.h"
#include "report/bench_doc.h"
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

TEST_CASE("bench vocabulary: one meaning a key") {
  std::set<std::string_view> keys;
  for (const report::BenchField& f : report::benchFields()) {
    CHECK_MESSAGE(keys.insert(f.key).second, "twice: " << f.key);
    CHECK(!f.meaning.empty());
  }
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
