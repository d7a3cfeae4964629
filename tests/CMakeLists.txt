find_package(GTest REQUIRED)
include(GoogleTest)

# ctest labels, one per test (docs/architecture.md, "Tests"):
#   fast       the loop for a change: the libraries' tests and the house style (under a minute)
#   cli        runs the bodyschema executable; sim: the simulator and the experiment
#   core_only  the build without the simulator
#   long       whole-length runs: each built-in scenario, 20,000-step estimates, the far-field
#              fit against its dense reference (suites ...Long; not under the sanitizers)
#   golden     byte-identical outputs (the GCC build's bits); package: install + find_package
#   python, browser, fuzz (the libFuzzer smoke runs), bench (the benchmarks, one short pass)

set(BODYSCHEMA_TEST_DEFINITIONS BODYSCHEMA_CLI="$<TARGET_FILE:bodyschema>"
  BODYSCHEMA_MODELS="${PROJECT_SOURCE_DIR}/models"
  BODYSCHEMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  BODYSCHEMA_WITH_SIM=$<BOOL:${BODYSCHEMA_BUILD_SIM}>)

# The tests' own code at -O0 (half its compile time; their work is in the
# libraries and the executable, which keep the build's level), but for
# core_reference_test: its references run Eigen's solvers (10x slower at -O0)
set(BODYSCHEMA_TEST_COMPILE_OPTIONS "-O0" CACHE STRING
  "Compile options added to the test sources but core_reference_test's")
# -O1: Eigen's solvers compile in 26 s against 42 s at -O3 and run 10% slower
# (2 s); the sanitizer build: -fno-sanitize=all (its Eigen references compiled
# without the sanitizers, half the compile time; the library code they test
# keeps them)
set(BODYSCHEMA_REFERENCE_TEST_COMPILE_OPTIONS "-O1" CACHE STRING
  "Compile options added to core_reference_test's sources")
function(bodyschema_test_sources target)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/src)
  target_compile_options(${target} PRIVATE ${BODYSCHEMA_WARNINGS})
  if(target STREQUAL "core_reference_test")
    target_compile_options(${target} PRIVATE ${BODYSCHEMA_REFERENCE_TEST_COMPILE_OPTIONS})
  else()
    target_compile_options(${target} PRIVATE ${BODYSCHEMA_TEST_COMPILE_OPTIONS})
  endif()
  target_compile_definitions(${target} PRIVATE ${BODYSCHEMA_TEST_DEFINITIONS})
endfunction()

# Each built-in scenario simulated once per run (a ctest fixture), for the
# whole-length tests that read it (testing::BuiltInRecording).
set(BODYSCHEMA_USES_RECORDINGS)
if(BODYSCHEMA_BUILD_SIM)
  set(BODYSCHEMA_RECORDINGS_DIR ${CMAKE_CURRENT_BINARY_DIR}/builtin_recordings)
  add_test(NAME builtin_recordings
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/support/builtin_recordings.sh $<TARGET_FILE:bodyschema>
            ${BODYSCHEMA_RECORDINGS_DIR})
  set_tests_properties(builtin_recordings PROPERTIES LABELS long FIXTURES_SETUP builtin_recordings
    COST 1000)
  set(BODYSCHEMA_USES_RECORDINGS FIXTURES_REQUIRED builtin_recordings
    ENVIRONMENT BODYSCHEMA_TEST_RECORDINGS=${BODYSCHEMA_RECORDINGS_DIR})
endif()

# Its tests found at test time (ctest runs --gtest_list_tests), not after
# each link; suites named ...Long (whole-length runs) get the label "long"
# and the shared recordings (and a COST, so that ctest starts them before
# the short ones: a fresh build folder has no test times to order by), the
# others LABELS. PROPERTIES: more test properties, each with one value.
set(BODYSCHEMA_LONG_TESTS "*Long.*")
function(bodyschema_discover_tests target)
  cmake_parse_arguments(ARG "" "PREFIX" "LABELS;PROPERTIES" ${ARGN})
  foreach(kind IN ITEMS other long)
    if(kind STREQUAL "long")
      set(filter "${BODYSCHEMA_LONG_TESTS}")
      set(properties LABELS long COST 100 ${BODYSCHEMA_USES_RECORDINGS})
    else()
      set(filter "-${BODYSCHEMA_LONG_TESTS}")
      set(properties LABELS ${ARG_LABELS})
    endif()
    gtest_discover_tests(${target} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
      TEST_PREFIX "${ARG_PREFIX}" TEST_FILTER "${filter}"
      PROPERTIES ${properties} ${ARG_PROPERTIES})
  endforeach()
endfunction()

# One executable per component, mirroring src/. RUNS_CLI: its tests run the
# executable, so it is built after it (the others need not wait).
function(bodyschema_test name)
  cmake_parse_arguments(ARG "RUNS_CLI" "" "SOURCES;LIBS;LABELS;PROPERTIES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  bodyschema_test_sources(${name})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main)
  if(ARG_RUNS_CLI)
    add_dependencies(${name} bodyschema)
  endif()
  bodyschema_discover_tests(${name} LABELS ${ARG_LABELS} PROPERTIES ${ARG_PROPERTIES})
endfunction()

bodyschema_test(core_test
  SOURCES core/lag_search_test.cpp core/estimator_test.cpp core/robust_method_test.cpp
          core/mapping_test.cpp core/error_measures_test.cpp core/evaluation_test.cpp
          core/format_test.cpp core/arrivals_test.cpp core/motion_time_scale_test.cpp
          core/body_parts_test.cpp core/estimator_options_test.cpp core/sensor_names_test.cpp
          core/nearest_name_test.cpp core/isomap_test.cpp
          core/similarity_method_test.cpp core/activation_statistics_test.cpp core/cue_fusion_test.cpp core/fused_method_test.cpp
          core/frames_test.cpp core/sparse_smacof_test.cpp core/candidate_pairs_test.cpp
          core/candidate_search_test.cpp
  LIBS bodyschema_core LABELS fast)
set_target_properties(core_test PROPERTIES UNITY_BUILD_BATCH_SIZE 0)  # gtest's templates once
# the tests whose references are Eigen's solvers, compiled apart: Eigen's
# decompositions take most of a batch's compile time, once per batch
# (FarFieldReferenceLong: the far-field fit against a dense reference on
# random arrays, labelled long as its dense Levenberg-Marquardt is slow
# under the sanitizers)
bodyschema_test(core_reference_test
  SOURCES core/mds_test.cpp core/far_field_test.cpp core/published_cases_test.cpp
          core/far_field_reference_test.cpp core/point_source_test.cpp
          core/arrival_model_choice_test.cpp core/cue_fusion_reference_test.cpp
          core/part_cuts_test.cpp
  LIBS bodyschema_core Eigen3::Eigen LABELS fast)
bodyschema_test(io_test SOURCES io/csv_test.cpp io/recording_writer_test.cpp io/hostile_input_test.cpp
          io/state_file_test.cpp io/arrivals_csv_test.cpp io/positions_formats_test.cpp
  LIBS bodyschema_io LABELS fast)
set(BODYSCHEMA_REPORT_TESTS report/document_test.cpp report/figures_test.cpp)
set(BODYSCHEMA_REPORT_LIBS bodyschema_report)
if(BODYSCHEMA_BUILD_SIM)  # the experiment's report
  list(APPEND BODYSCHEMA_REPORT_TESTS report/statistics_test.cpp report/findings_test.cpp)
  list(APPEND BODYSCHEMA_REPORT_LIBS bodyschema_experiment_report)
endif()
bodyschema_test(report_test SOURCES ${BODYSCHEMA_REPORT_TESTS} LIBS ${BODYSCHEMA_REPORT_LIBS}
  LABELS fast)

# The command-line tests that need no simulator, compiled once: linked into
# cli_test, and (with the simulator) into cli_core_only_test, which runs them
# against the executable built without it. Without BODYSCHEMA_CLI_TESTS (the
# sanitizer build) none of the command-line tests is built.
if(BODYSCHEMA_CLI_TESTS)
  add_library(cli_common_tests OBJECT cli/estimate_cli_test.cpp cli/estimate_pictures_test.cpp
    cli/bench_cli_test.cpp cli/arrivals_cli_test.cpp cli/point_source_cli_test.cpp
    cli/model_auto_cli_test.cpp cli/output_safety_cli_test.cpp cli/limits_cli_test.cpp
    cli/frame_cli_test.cpp)
  bodyschema_test_sources(cli_common_tests)
  target_link_libraries(cli_common_tests PRIVATE bodyschema_io GTest::gtest)
endif()
set(BODYSCHEMA_CLI_TEST_SOURCES)

if(BODYSCHEMA_BUILD_SIM)
  bodyschema_test(sim_test RUNS_CLI
    SOURCES sim/sensor_model_test.cpp sim/scenario_test.cpp sim/builtin_scenarios_test.cpp
            sim/behaviour_registry_test.cpp sim/skin_model_test.cpp
    LIBS bodyschema_sim bodyschema_io LABELS sim)
  bodyschema_test(experiment_test SOURCES experiment/runner_test.cpp experiment/shard_file_test.cpp
    LIBS bodyschema_experiment bodyschema_sim bodyschema_io LABELS sim)
  list(APPEND BODYSCHEMA_CLI_TEST_SOURCES cli/simulate_cli_test.cpp cli/experiment_cli_test.cpp
       cli/experiment_shard_cli_test.cpp
       cli/reliability_cli_test.cpp cli/resume_cli_test.cpp cli/motion_scale_cli_test.cpp)

  # the experiment's and an estimate's report.html in headless Chromium
  add_test(NAME browser_reports
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/browser/check_reports.py
            $<TARGET_FILE:bodyschema> ${CMAKE_CURRENT_BINARY_DIR}/browser_reports)
  set_tests_properties(browser_reports PROPERTIES TIMEOUT 300 LABELS browser COST 50)

  # simulate, estimate and experiment outputs byte-identical to the golden sums
  add_test(NAME outputs_unchanged
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/compat/outputs_unchanged.sh $<TARGET_FILE:bodyschema>
            ${CMAKE_CURRENT_BINARY_DIR}/outputs_unchanged_scratch)
  set_tests_properties(outputs_unchanged PROPERTIES LABELS golden COST 50)
endif()
if(BODYSCHEMA_CLI_TESTS)
  add_executable(cli_test ${BODYSCHEMA_CLI_TEST_SOURCES} $<TARGET_OBJECTS:cli_common_tests>)
  bodyschema_test_sources(cli_test)
  target_link_libraries(cli_test PRIVATE bodyschema_io GTest::gtest_main)
  add_dependencies(cli_test bodyschema)
  bodyschema_discover_tests(cli_test LABELS cli)
endif()

# the Python module, with Debian's pytest, against the binary
if(BODYSCHEMA_BUILD_PYTHON)
  add_test(NAME python_module
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python_module PROPERTIES LABELS python COST 50 ENVIRONMENT
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python;BODYSCHEMA_CLI=$<TARGET_FILE:bodyschema>;BODYSCHEMA_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()

# install + find_package(bodyschema) from a separate project
add_test(NAME find_package_consumer
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/find_package/run.sh ${PROJECT_BINARY_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/find_package_scratch)
set_tests_properties(find_package_consumer PROPERTIES LABELS package COST 50)

# The build without the simulator, checked where the option changes anything:
# its executable (main.cpp without simulate and experiment, linked without
# the simulator's libraries) runs a smoke set of the command-line tests that
# need no simulator, each command and the pictures once (the rest of them
# run the same code, against the full executable); a configure with MuJoCo
# and nlohmann-json made unfindable shows that nothing else needs them.
# (Only from the full build, so that the core-only build does not recurse.)
set(BODYSCHEMA_CORE_ONLY_TESTS
  "EstimateCli.*:ArrivalsCli.*:BenchCli.*:EstimatePictures.*:FrameCli.*")
if(BODYSCHEMA_BUILD_SIM AND BODYSCHEMA_CORE_ONLY_CHECK AND BODYSCHEMA_CLI_TESTS)
  add_executable(cli_core_only_test $<TARGET_OBJECTS:cli_common_tests>)
  target_link_libraries(cli_core_only_test PRIVATE bodyschema_io GTest::gtest_main)
  add_dependencies(cli_core_only_test bodyschema_core_only)
  gtest_discover_tests(cli_core_only_test DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
    TEST_PREFIX "core_only:" TEST_FILTER "${BODYSCHEMA_CORE_ONLY_TESTS}-${BODYSCHEMA_LONG_TESTS}"
    PROPERTIES LABELS core_only ENVIRONMENT BODYSCHEMA_CORE_ONLY_CLI=${BODYSCHEMA_CORE_ONLY_CLI})
  add_test(NAME core_only_build
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/core_only/run.sh ${PROJECT_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/core_only_scratch ${BODYSCHEMA_CORE_ONLY_CLI})
  set_tests_properties(core_only_build PROPERTIES LABELS core_only)
endif()

# bash completion against the executable's own --help; the man pages
add_test(NAME bash_completion
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/completion_test.sh
          ${PROJECT_SOURCE_DIR}/src/cli/completion/bodyschema.bash $<TARGET_FILE:bodyschema>)
set_tests_properties(bash_completion PROPERTIES LABELS cli)
if(BODYSCHEMA_HELP2MAN)
  add_test(NAME man_pages
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/man_pages_test.sh ${BODYSCHEMA_MAN_DIR}
            ${BODYSCHEMA_MAN_COMMANDS})
  set_tests_properties(man_pages PROPERTIES LABELS cli)
endif()

# the house's sizes: functions of at most 80 lines, files of at most 450
add_test(NAME source_sizes
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/style/sizes.py ${PROJECT_SOURCE_DIR})
set_tests_properties(source_sizes PROPERTIES LABELS fast)
