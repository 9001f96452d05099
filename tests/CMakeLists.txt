include(/usr/lib/cmake/doctest/doctest.cmake)

# Unit and integration tests (doctest); each TEST_CASE is its own CTest test.
file(GLOB TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
# A ',' or ';' in a test case's name splits it into CTest tests that run nothing (doctest's
# filter and CMake's lists both split there): refuse such names.
foreach(src ${TEST_SOURCES})
  file(STRINGS ${src} bad REGEX "TEST_CASE\\(\"[^\"]*[,;]")
  if(bad)
    message(FATAL_ERROR "${src}: a test case name with ',' or ';' would not run under CTest: ${bad}")
  endif()
endforeach()
add_executable(shadelab-tests ${TEST_SOURCES})
# The tests link the app and OpenImageIO directly (they write odd files with it).
target_link_libraries(shadelab-tests PRIVATE shadelab_app OpenImageIO::OpenImageIO doctest::doctest)
add_dependencies(shadelab-tests shadelab-oiio)
target_compile_definitions(shadelab-tests PRIVATE SHADELAB_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
doctest_discover_tests(shadelab-tests)

# The command line as a user meets it: exit codes, messages, files written or not.
add_test(NAME cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:shadelab>
         ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli)

# shadelab bench / advise: report files, charts, and the advisor's choice re-measured.
add_test(NAME report COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/report_test.sh $<TARGET_FILE:shadelab>
         ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/report)
# The report's static charts: no two point labels overlap (the renderer's text boxes), and the check
# catches a chart drawn the old way (every point named).
add_test(NAME report-labels COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/report_labels_test.py ${CMAKE_SOURCE_DIR})
# The report in headless Chromium, offline: every chart draws, hover and click work, a broken chart
# data file fails. SKIPPED, saying why, where chromium-headless-shell is missing (scripts/setup.sh --web).
add_test(NAME report-browser COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/report_browser_test.py $<TARGET_FILE:shadelab>
         ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/report-browser)
set_tests_properties(report-browser PROPERTIES SKIP_RETURN_CODE 77)
# Every `shadelab bench <name>` at its smallest, in the one JSON schema (report/bench_doc.h).
add_test(NAME benchmarks COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/benchmarks_test.sh $<TARGET_FILE:shadelab>
         ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/benchmarks)
# The classroom app under Xvfb: screenshots against offscreen renders, hot reload of bad edits.
add_test(NAME view COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/view_test.sh $<TARGET_FILE:shadelab>
         ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/view)
# The app stops a slow reference at once on a busy machine: --seconds, SIGTERM, a key, an edit.
add_test(NAME view-stop COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/view_stop_test.sh $<TARGET_FILE:shadelab>
         ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/view-stop)

# Hostile input by class (issue 12): no crash, no NaN out, no half-written file, one clear line.
# HOSTILE_QUICK: every parameter at its bounds is the slow part; CTest tries the issue's examples.
# Under ASan the address-space cap cannot hold (its shadow reserves ~15 TB of virtual memory); the
# limits are then checked by ASan's own allocator instead.
set(HOSTILE_VMEM "")
if(SHADELAB_SANITIZE)
  set(HOSTILE_VMEM HOSTILE_VMEM_KB=0)
endif()
add_test(NAME hostile COMMAND env HOSTILE_QUICK=1 ${HOSTILE_VMEM} bash ${CMAKE_CURRENT_SOURCE_DIR}/hostile_test.sh $<TARGET_FILE:shadelab>
         ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/hostile)
# Outputs as one transaction: real runs killed by SIGINT/SIGTERM at several moments.
add_test(NAME signals COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/signal_test.sh $<TARGET_FILE:shadelab>
         ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/signals)
# The fuzz harnesses (tests/fuzz/, run by scripts/fuzz.sh under libFuzzer) built with this
# compiler and replayed over their corpus, crashes found included: a few seconds.
foreach(h config dirs results image cache)
  add_executable(fuzz-replay-${h} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz_${h}.cpp ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/replay_main.cpp)
  target_link_libraries(fuzz-replay-${h} PRIVATE shadelab_lab)
  add_test(NAME fuzz-replay-${h} COMMAND fuzz-replay-${h} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/${h})
endforeach()
# Methods outside their domain: eval --json and compare name each case, and return the limits.
add_test(NAME domain-eval COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/domain_test.sh $<TARGET_FILE:shadelab>
         ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/domain)
# Every lesson offscreen and in the app (Xvfb), the lesson keys, A|B and the light keys.
add_test(NAME lessons COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lessons_test.sh $<TARGET_FILE:shadelab>
         ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/lessons)
# The layers (scripts/layers.py holds their order): no #include under src/, app/, bench/, tests/
# runs back up a layer or across to the other side; the selftest proves the check catches one.
add_test(NAME layers COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/layers.py ${CMAKE_SOURCE_DIR})
add_test(NAME layers-selftest COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/layers.py --selftest)
# docs/techniques.md is `shadelab list --markdown`, docs/limits.md `shadelab list --limits --markdown`
# and docs/cli.md every --help: the generated files cannot drift from the registry, the limits and the flags.
add_test(NAME docs-techniques COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/docs_drift_test.sh $<TARGET_FILE:shadelab> ${CMAKE_SOURCE_DIR})
add_test(NAME scene-docs COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scene_doc_test.py $<TARGET_FILE:shadelab> ${CMAKE_SOURCE_DIR})
add_test(NAME compare-image COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/compare_image_test.sh $<TARGET_FILE:shadelab>)
# Every file a comment names exists (scripts/comment_paths.py), and the check can fail.
add_test(NAME comment-paths COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/comment_paths.py ${CMAKE_SOURCE_DIR})
add_test(NAME comment-paths-selftest COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/comment_paths.py --selftest)
# The browser build (app/web, docs/app.md, "The web page") in headless Chromium: every technique's read-back
# against `shadelab render`, and a shader 1% off caught. SKIPPED, saying why, where emscripten or
# chromium-headless-shell is missing (scripts/setup.sh --web) or the page is not built.
set(SHADELAB_WEB_SITE ${CMAKE_SOURCE_DIR}/build-web/site CACHE PATH "the built page the web test opens")
add_test(NAME web COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/web_test.py $<TARGET_FILE:shadelab>
         $<TARGET_FILE:shadelab-web-tool> ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/web ${SHADELAB_WEB_SITE})
set_tests_properties(web PROPERTIES SKIP_RETURN_CODE 77)
# three.js (bench/peers: the pinned npm copy) in headless Chromium against the lab's reference, one small
# cell per light (rect, PMREM, SH probe): every figure (three.js, the lab, the reference) finite. SKIPPED,
# saying why, where chromium-headless-shell (setup.sh --web) or three.js (setup.sh --peers) is missing.
add_test(NAME peers COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/bench/peers/run.py $<TARGET_FILE:shadelab>
         $<TARGET_FILE:shadelab-web-tool> --check --out ${CMAKE_CURRENT_BINARY_DIR}/peers --size 96x54
         --roughness 0.4 --elevation 20)
set_tests_properties(peers PROPERTIES SKIP_RETURN_CODE 77)
# Cycles (Blender 3.4, setup.sh --blender) renders `shadelab export --blender`'s scripts: irradiance and GGX
# under the map and Lambert under a rect light, each within Cycles's own noise (two seeds) of the lab's
# reference, the Smith forms' bias allowed for GGX; the rect light's power in the wrong unit is caught.
# SKIPPED, saying why, where Blender 3.4 is not installed.
add_test(NAME cycles COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cycles_test.py $<TARGET_FILE:shadelab> ${CMAKE_SOURCE_DIR})
set_tests_properties(cycles PROPERTIES SKIP_RETURN_CODE 77)
# docs/blender.md states the Cycles export's conventions as bench/peers/blender_scene.py assigns them.
add_test(NAME blender-docs COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/blender_doc_test.py ${CMAKE_SOURCE_DIR})

# Precomputes are made once a build for every test process (report/precompute_store.h: keyed by
# the binary, the technique, what its precompute reads and the environment's content): the shell
# and Python tests render, compare and bench the same techniques on the same maps.
get_property(SHADELAB_SCRIPT_TESTS DIRECTORY PROPERTY TESTS)
set_tests_properties(${SHADELAB_SCRIPT_TESTS} PROPERTIES ENVIRONMENT SHADELAB_PRECOMPUTE_CACHE=${CMAKE_CURRENT_BINARY_DIR}/precompute-cache)
