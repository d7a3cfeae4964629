find_package(GTest REQUIRED)
include(GoogleTest)

# one executable per component, mirroring src/
function(bodyschema_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main)
  target_compile_options(${name} PRIVATE ${BODYSCHEMA_WARNINGS})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

bodyschema_test(core_test
  SOURCES core/lag_search_test.cpp core/estimator_test.cpp core/mds_test.cpp
          core/error_measures_test.cpp
  LIBS bodyschema_core)
bodyschema_test(io_test SOURCES io/csv_test.cpp LIBS bodyschema_io)
bodyschema_test(cli_test SOURCES cli/estimate_cli_test.cpp LIBS bodyschema_io)
target_compile_definitions(cli_test PRIVATE BODYSCHEMA_CLI="$<TARGET_FILE:bodyschema>")
add_dependencies(cli_test bodyschema)


bodyschema_test(sim_test
  SOURCES sim/sensor_model_test.cpp sim/scenario_test.cpp sim/builtin_scenarios_test.cpp
  LIBS bodyschema_sim)
target_compile_definitions(sim_test PRIVATE BODYSCHEMA_CLI="$<TARGET_FILE:bodyschema>")
add_dependencies(sim_test bodyschema)
target_sources(cli_test PRIVATE cli/simulate_cli_test.cpp)
target_compile_definitions(cli_test PRIVATE BODYSCHEMA_MODELS="${PROJECT_SOURCE_DIR}/models")

bodyschema_test(report_test SOURCES report/experiment_test.cpp LIBS bodyschema_io)
target_compile_definitions(report_test PRIVATE BODYSCHEMA_CLI="$<TARGET_FILE:bodyschema>")
add_dependencies(report_test bodyschema)

# install + find_package(bodyschema) from a separate project
add_test(NAME find_package_consumer
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/find_package/run.sh ${PROJECT_BINARY_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/find_package_scratch)
