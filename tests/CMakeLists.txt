find_package(GTest REQUIRED)
include(GoogleTest)

# one executable per component, mirroring src/
function(bodyschema_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main)
  target_compile_options(${name} PRIVATE ${BODYSCHEMA_WARNINGS})
  target_compile_definitions(${name} PRIVATE BODYSCHEMA_CLI="$<TARGET_FILE:bodyschema>"
    BODYSCHEMA_MODELS="${PROJECT_SOURCE_DIR}/models"
    BODYSCHEMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    BODYSCHEMA_WITH_SIM=$<BOOL:${BODYSCHEMA_BUILD_SIM}>)
  add_dependencies(${name} bodyschema)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

bodyschema_test(core_test
  SOURCES core/lag_search_test.cpp core/estimator_test.cpp core/mds_test.cpp
          core/robust_method_test.cpp
          core/mapping_test.cpp core/error_measures_test.cpp core/evaluation_test.cpp
          core/format_test.cpp core/far_field_test.cpp core/arrivals_test.cpp
          core/body_parts_test.cpp core/estimator_options_test.cpp core/sensor_names_test.cpp
          core/nearest_name_test.cpp core/isomap_test.cpp core/published_cases_test.cpp
          core/similarity_method_test.cpp
  LIBS bodyschema_core Eigen3::Eigen)
bodyschema_test(io_test SOURCES io/csv_test.cpp io/recording_writer_test.cpp io/hostile_input_test.cpp
          io/state_file_test.cpp io/arrivals_csv_test.cpp io/positions_formats_test.cpp
  LIBS bodyschema_io)
set(BODYSCHEMA_REPORT_TESTS report/document_test.cpp report/figures_test.cpp)
set(BODYSCHEMA_REPORT_LIBS bodyschema_report)
if(BODYSCHEMA_BUILD_SIM)  # the experiment's report
  list(APPEND BODYSCHEMA_REPORT_TESTS report/statistics_test.cpp report/findings_test.cpp)
  list(APPEND BODYSCHEMA_REPORT_LIBS bodyschema_experiment_report)
endif()
bodyschema_test(report_test SOURCES ${BODYSCHEMA_REPORT_TESTS} LIBS ${BODYSCHEMA_REPORT_LIBS})
set(BODYSCHEMA_CLI_TESTS cli/estimate_cli_test.cpp cli/estimate_pictures_test.cpp cli/bench_cli_test.cpp
    cli/arrivals_cli_test.cpp cli/output_safety_cli_test.cpp
    cli/limits_cli_test.cpp)

if(BODYSCHEMA_BUILD_SIM)
  bodyschema_test(sim_test
    SOURCES sim/sensor_model_test.cpp sim/scenario_test.cpp sim/builtin_scenarios_test.cpp
            sim/behaviour_registry_test.cpp
    LIBS bodyschema_sim bodyschema_io)
  bodyschema_test(experiment_test SOURCES experiment/runner_test.cpp
    LIBS bodyschema_experiment bodyschema_sim bodyschema_io)
  list(APPEND BODYSCHEMA_CLI_TESTS cli/simulate_cli_test.cpp cli/experiment_cli_test.cpp
       cli/reliability_cli_test.cpp cli/resume_cli_test.cpp)

  # the experiment's and an estimate's report.html in headless Chromium
  add_test(NAME browser_reports
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/browser/check_reports.py
            $<TARGET_FILE:bodyschema> ${CMAKE_CURRENT_BINARY_DIR}/browser_reports)
  set_tests_properties(browser_reports PROPERTIES TIMEOUT 300)

  # simulate, estimate and experiment outputs byte-identical to the golden sums
  add_test(NAME outputs_unchanged
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/compat/outputs_unchanged.sh $<TARGET_FILE:bodyschema>
            ${CMAKE_CURRENT_BINARY_DIR}/outputs_unchanged_scratch)
endif()
bodyschema_test(cli_test SOURCES ${BODYSCHEMA_CLI_TESTS} LIBS bodyschema_io)

# the Python module, with Debian's pytest, against the binary
if(BODYSCHEMA_BUILD_PYTHON)
  add_test(NAME python_module
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python_module PROPERTIES ENVIRONMENT
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python;BODYSCHEMA_CLI=$<TARGET_FILE:bodyschema>;BODYSCHEMA_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()

# install + find_package(bodyschema) from a separate project
add_test(NAME find_package_consumer
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/find_package/run.sh ${PROJECT_BINARY_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/find_package_scratch)

# the core alone: configure, build and test with BODYSCHEMA_BUILD_SIM=OFF, with
# MuJoCo and nlohmann-json made unfindable (only from the full build, so that
# the core-only build does not recurse)
if(BODYSCHEMA_BUILD_SIM)
  add_test(NAME core_only_build
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/core_only/run.sh ${PROJECT_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/core_only_scratch)
  # its own build is the suite's longest test: started first (a fresh tree has
  # no timings for ctest to order by), it runs beside the others, not after them
  set_tests_properties(core_only_build PROPERTIES TIMEOUT 900 COST 10000)
endif()

# the house's sizes: functions of at most 80 lines, files of at most 450
add_test(NAME source_sizes
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/style/sizes.py ${PROJECT_SOURCE_DIR})
