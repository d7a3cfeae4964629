cmake_minimum_required(VERSION 3.22)
project(bodyschema VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(BODYSCHEMA_TOP_LEVEL ON)
else()
  set(BODYSCHEMA_TOP_LEVEL OFF)
endif()
option(BODYSCHEMA_BUILD_TESTS "Build the tests" ${BODYSCHEMA_TOP_LEVEL})
option(BODYSCHEMA_BUILD_BENCHMARKS "Build the benchmarks" ${BODYSCHEMA_TOP_LEVEL})
option(BODYSCHEMA_BUILD_SIM
  "Build the MuJoCo simulator, the experiment and its report (needs MuJoCo, nlohmann-json, gnuplot at run time)"
  ON)

# Unity builds (a few sources per translation unit) build in about half the
# time: Eigen's and gtest's templates are instantiated once per batch. So a
# helper in an anonymous namespace needs a name no other file of its target
# uses. -DCMAKE_UNITY_BUILD=OFF builds file by file (the same bits: the golden
# sums passed both ways when unity builds came in).
if(NOT DEFINED CMAKE_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON)
endif()

include(GNUInstallDirs)
find_package(Eigen3 3.3 REQUIRED CONFIG)
find_package(Threads REQUIRED)

option(BODYSCHEMA_FUZZ "Build the libFuzzer targets (clang; see scripts/sanitize.sh)" OFF)
option(BODYSCHEMA_CLI_TESTS
  "With the tests: also the command-line tests, which run the executable as a user would (the sanitizer build runs the library's tests and the fuzzers without them)"
  ON)
option(BODYSCHEMA_CORE_ONLY_CHECK
  "With the tests and the simulator: also build core_only/bodyschema, without the simulator, and test it"
  ON)

set(BODYSCHEMA_WARNINGS -Wall -Wextra -Wpedantic)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC 12 false positive on std::string concatenation (GCC bug 105329)
  list(APPEND BODYSCHEMA_WARNINGS -Wno-restrict)
endif()

# A library of this project: target bodyschema_NAME, alias bodyschema::NAME,
# src/ on its PRIVATE include path only.
function(bodyschema_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES" ${ARGN})
  add_library(bodyschema_${name} ${ARG_SOURCES})
  add_library(bodyschema::${name} ALIAS bodyschema_${name})
  target_include_directories(bodyschema_${name}
    PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_options(bodyschema_${name} PRIVATE ${BODYSCHEMA_WARNINGS})
  set_target_properties(bodyschema_${name} PROPERTIES EXPORT_NAME ${name}
    OUTPUT_NAME bodyschema_${name} POSITION_INDEPENDENT_CODE ON)
endfunction()

# --- core: the method, errors and number formatting; no I/O ----------------
bodyschema_library(core SOURCES
  src/core/error.cpp
  src/core/format.cpp
  src/core/lag_search.cpp
  src/core/float32_lag_search.cpp
  src/core/fft_lag_search.cpp
  src/core/product_kernels.cpp
  src/core/estimator_options.cpp
  src/core/estimator.cpp
  src/core/estimator_state.cpp
  src/core/sample_ring.cpp
  src/core/paper_statistics.cpp
  src/core/robust_statistics.cpp
  src/core/similarity_statistics.cpp
  src/core/activation_statistics.cpp
  src/core/fused_statistics.cpp
  src/core/part_statistics.cpp
  src/core/lag_diagnostics.cpp
  src/core/mapping.cpp
  src/core/mappers.cpp
  src/core/isomap.cpp
  src/core/mds.cpp
  src/core/smacof.cpp
  src/core/sparse_smacof.cpp
  src/core/candidate_pairs.cpp
  src/core/candidate_search.cpp
  src/core/cue_fusion.cpp
  src/core/time_scale.cpp
  src/core/error_measures.cpp
  src/core/frames.cpp
  src/core/evaluation.cpp
  src/core/streaming_quantile.cpp
  src/core/arrivals.cpp
  src/core/far_field.cpp
  src/core/far_field_factors.cpp
  src/core/far_field_refinement.cpp
  src/core/eliminated_least_squares.cpp
  src/core/point_source.cpp
  src/core/point_source_model.cpp
  src/core/arrival_model_choice.cpp
  src/core/motion_time_scale.cpp
  src/core/body_parts.cpp
  src/core/part_cuts.cpp
  src/core/sensor_names.cpp
  src/core/nearest_name.cpp)
target_link_libraries(bodyschema_core PRIVATE Eigen3::Eigen)
# core in one translation unit: its files instantiate Eigen's decompositions
# (the symmetric eigensolver in three of them), once per batch; one batch
# compiles in 52 s against 62 s for four (GCC)
set_target_properties(bodyschema_core PROPERTIES UNITY_BUILD_BATCH_SIZE 0)
# the FFT kernels' and the running products' lanes must run the same
# operations whatever the vector width: no fused multiply-adds
set_source_files_properties(src/core/fft_lag_search.cpp src/core/product_kernels.cpp
  PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
# the lag search kernels (target_clones: one clone per instruction set) each
# alone, so that no code of another file is inlined into a clone
set_source_files_properties(src/core/lag_search.cpp src/core/float32_lag_search.cpp
  src/core/fft_lag_search.cpp src/core/product_kernels.cpp
  PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)

# --- io: file formats ----------------------------------------------------------
bodyschema_library(io SOURCES src/io/csv.cpp src/io/csv_cells.cpp src/io/arrivals_csv.cpp src/io/positions_formats.cpp src/io/recording_writer.cpp src/io/output_file.cpp
  src/io/state_file.cpp)
target_link_libraries(bodyschema_io PUBLIC bodyschema_core)

set(BODYSCHEMA_EXPORTED bodyschema_core bodyschema_io)

if(BODYSCHEMA_BUILD_SIM)
  # --- sim: MuJoCo worlds, sensors, behaviours (core only) ---------------------
  find_package(nlohmann_json 3 CONFIG REQUIRED)
  find_package(mujoco CONFIG REQUIRED)
  bodyschema_library(sim SOURCES
    src/sim/scenario.cpp
    src/sim/simulation.cpp
    src/sim/model_helpers.cpp
    src/sim/behaviour_registry.cpp
    src/sim/khepera_behaviours.cpp
    src/sim/quadruped_behaviours.cpp
    src/sim/generic_behaviours.cpp
    src/sim/skin_behaviours.cpp
    src/sim/skin_model.cpp)
  target_link_libraries(bodyschema_sim PUBLIC bodyschema_core
    PRIVATE mujoco::mujoco nlohmann_json::nlohmann_json)
  target_compile_definitions(bodyschema_sim PRIVATE
    BODYSCHEMA_SOURCE_MODELS_DIR="${PROJECT_SOURCE_DIR}/models"
    BODYSCHEMA_INSTALLED_MODELS_DIR="${CMAKE_INSTALL_FULL_DATADIR}/bodyschema/models")
  install(DIRECTORY models/ DESTINATION ${CMAKE_INSTALL_DATADIR}/bodyschema/models)
  list(APPEND BODYSCHEMA_EXPORTED bodyschema_sim)

  # --- experiment: the paper's conditions and runner (sim, io, core) ------------
  bodyschema_library(experiment SOURCES src/experiment/conditions.cpp src/experiment/runner.cpp
    src/experiment/shard_file.cpp)
  target_link_libraries(bodyschema_experiment PUBLIC bodyschema_core
    PRIVATE bodyschema_sim bodyschema_io Threads::Threads nlohmann_json::nlohmann_json)

endif()

# --- report: the document, figures, error curves and an estimate's report ----
# (io, core); gnuplot is needed only at run time, so the core-only build has
# it too. The experiment's report (its statistics, the paper's findings) is
# a target of its own that the core-only build never sees.
bodyschema_library(report SOURCES
  src/report/document.cpp
  src/report/figures.cpp
  src/report/error_curves.cpp
  src/report/estimate_report.cpp)
target_link_libraries(bodyschema_report PUBLIC bodyschema_core PRIVATE bodyschema_io)
if(BODYSCHEMA_BUILD_SIM)
  bodyschema_library(experiment_report SOURCES
    src/report/statistics.cpp
    src/report/findings.cpp
    src/report/report_writer.cpp
    src/report/touch_section.cpp)
  target_link_libraries(bodyschema_experiment_report PUBLIC bodyschema_report
    bodyschema_experiment bodyschema_core PRIVATE bodyschema_io)
endif()

# --- cli -----------------------------------------------------------------------
# bodyschema_cli: the commands every build has; bodyschema_cli_sim: simulate
# and experiment. main.cpp offers the second only with BODYSCHEMA_WITH_SIM.
find_package(CLI11 CONFIG REQUIRED)
bodyschema_library(cli SOURCES src/cli/estimate_command.cpp src/cli/estimate_summary.cpp src/cli/parts_summary.cpp
  src/cli/estimator_flags.cpp src/cli/bench_command.cpp src/cli/outputs.cpp
  src/cli/progress.cpp src/cli/estimate_arrivals.cpp src/cli/arrival_models.cpp src/cli/estimate_output.cpp
  src/cli/output_frame.cpp src/cli/exit_codes.cpp)
set_target_properties(bodyschema_cli PROPERTIES POSITION_INDEPENDENT_CODE OFF)
target_link_libraries(bodyschema_cli PUBLIC bodyschema_io bodyschema_report)
if(BODYSCHEMA_BUILD_SIM)
  bodyschema_library(cli_sim SOURCES src/cli/simulate_command.cpp src/cli/experiment_command.cpp
    src/cli/experiment_plan.cpp src/cli/experiment_merge.cpp)
  target_compile_definitions(bodyschema_cli_sim PRIVATE BODYSCHEMA_VERSION="${PROJECT_VERSION}")
  set_target_properties(bodyschema_cli_sim PROPERTIES POSITION_INDEPENDENT_CODE OFF)
  target_link_libraries(bodyschema_cli_sim PUBLIC bodyschema_cli bodyschema_sim
    bodyschema_experiment bodyschema_experiment_report)
endif()

# The executable, with or without the simulator (BODYSCHEMA_WITH_SIM).
function(bodyschema_executable target with_sim)
  add_executable(${target} src/cli/main.cpp)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(${target} PRIVATE CLI11::CLI11)
  if(with_sim)
    target_link_libraries(${target} PRIVATE bodyschema_cli_sim)
  else()
    target_link_libraries(${target} PRIVATE bodyschema_cli)
  endif()
  target_compile_options(${target} PRIVATE ${BODYSCHEMA_WARNINGS})
  target_compile_definitions(${target} PRIVATE BODYSCHEMA_VERSION="${PROJECT_VERSION}"
    BODYSCHEMA_WITH_SIM=$<BOOL:${with_sim}>)
endfunction()
bodyschema_executable(bodyschema ${BODYSCHEMA_BUILD_SIM})
set_target_properties(bodyschema PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
if(BODYSCHEMA_BUILD_SIM AND BODYSCHEMA_BUILD_TESTS AND BODYSCHEMA_CORE_ONLY_CHECK)
  # the build without the simulator where that option changes anything, for
  # the tests (tests/CMakeLists.txt): core_only/bodyschema
  bodyschema_executable(bodyschema_core_only OFF)
  set(BODYSCHEMA_CORE_ONLY_CLI ${PROJECT_BINARY_DIR}/core_only/bodyschema)
  set_target_properties(bodyschema_core_only PROPERTIES OUTPUT_NAME bodyschema
    RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/core_only)
endif()
# The sanitizer builds (scripts/sanitize.sh) compile the command line and the
# reports at -O0: CLI11's templates at -O1 took a third of their compile time,
# and none of that code is hot.
set(BODYSCHEMA_CLI_COMPILE_OPTIONS "" CACHE STRING
  "Compile options added to the command line's and the reports' sources")
foreach(target bodyschema_cli bodyschema_cli_sim bodyschema_report bodyschema_experiment_report
    bodyschema bodyschema_core_only)
  if(TARGET ${target})
    target_compile_options(${target} PRIVATE ${BODYSCHEMA_CLI_COMPILE_OPTIONS})
  endif()
endforeach()

# --- python: the module bodyschema (pybind11), into build/python/bodyschema -------
option(BODYSCHEMA_BUILD_PYTHON "Build the Python module (pybind11, numpy)" ON)
if(BODYSCHEMA_BUILD_PYTHON)
  # Debian's interpreter: the one with numpy and pytest from Debian's packages
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  set(PYBIND11_FINDPYTHON ON)
  find_package(Python COMPONENTS Interpreter Development.Module REQUIRED)
  find_package(pybind11 2.10 CONFIG REQUIRED)
  pybind11_add_module(bodyschema_python NO_EXTRAS src/python/module.cpp
    src/python/geometry_bindings.cpp src/python/arrivals_bindings.cpp
    src/python/large_array_bindings.cpp)
  target_include_directories(bodyschema_python PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(bodyschema_python PRIVATE bodyschema_report bodyschema_io bodyschema_core)
  if(BODYSCHEMA_BUILD_SIM)
    target_link_libraries(bodyschema_python PRIVATE bodyschema_sim)
  endif()
  target_compile_definitions(bodyschema_python PRIVATE BODYSCHEMA_VERSION="${PROJECT_VERSION}"
    BODYSCHEMA_WITH_SIM=$<BOOL:${BODYSCHEMA_BUILD_SIM}>)
  set(BODYSCHEMA_PYTHON_DIR ${PROJECT_BINARY_DIR}/python/bodyschema)
  set_target_properties(bodyschema_python PROPERTIES OUTPUT_NAME _core
    LIBRARY_OUTPUT_DIRECTORY ${BODYSCHEMA_PYTHON_DIR})
  foreach(file __init__.py py.typed _core.pyi)
    configure_file(src/python/bodyschema/${file} ${BODYSCHEMA_PYTHON_DIR}/${file} COPYONLY)
  endforeach()
  set(BODYSCHEMA_PYTHON_INSTALL_DIR
    "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages/bodyschema"
    CACHE STRING "Where cmake --install puts the Python package (relative to the prefix)")
  install(TARGETS bodyschema_python LIBRARY DESTINATION ${BODYSCHEMA_PYTHON_INSTALL_DIR})
  install(FILES src/python/bodyschema/__init__.py src/python/bodyschema/py.typed
    src/python/bodyschema/_core.pyi DESTINATION ${BODYSCHEMA_PYTHON_INSTALL_DIR})
endif()

# --- install + export (find_package(bodyschema)) ---------------------------------
install(TARGETS ${BODYSCHEMA_EXPORTED} EXPORT bodyschemaTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS bodyschema RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# bash completion, and man pages made from each command's --help by help2man
# (when it is installed; scripts/setup.sh installs it)
install(FILES src/cli/completion/bodyschema.bash
  DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions RENAME bodyschema)
find_program(BODYSCHEMA_HELP2MAN help2man)
if(BODYSCHEMA_HELP2MAN)
  set(BODYSCHEMA_MAN_DIR ${PROJECT_BINARY_DIR}/man)
  set(BODYSCHEMA_MAN_PAGES)
  set(BODYSCHEMA_MAN_COMMANDS estimate bench)
  if(BODYSCHEMA_BUILD_SIM)
    list(APPEND BODYSCHEMA_MAN_COMMANDS simulate experiment)
  endif()
  foreach(command IN ITEMS "" ${BODYSCHEMA_MAN_COMMANDS})
    if(command STREQUAL "")
      set(page bodyschema)
      set(summary "learn where a robot's sensors are from when their signals change")
    else()
      set(page bodyschema-${command})
      set(summary "the ${command} command of bodyschema")
    endif()
    # run as "bodyschema" from PATH, so the usage lines name no build folder
    add_custom_command(OUTPUT ${BODYSCHEMA_MAN_DIR}/${page}.1
      COMMAND ${CMAKE_COMMAND} -E make_directory ${BODYSCHEMA_MAN_DIR}
      COMMAND ${CMAKE_COMMAND} -E env "PATH=$<TARGET_FILE_DIR:bodyschema>:$ENV{PATH}"
              ${BODYSCHEMA_HELP2MAN} --no-info --name=${summary}
              "--help-option=${command} --help" --version-option=--version
              --output=${BODYSCHEMA_MAN_DIR}/${page}.1 bodyschema
      DEPENDS bodyschema VERBATIM)
    list(APPEND BODYSCHEMA_MAN_PAGES ${BODYSCHEMA_MAN_DIR}/${page}.1)
  endforeach()
  add_custom_target(man_pages ALL DEPENDS ${BODYSCHEMA_MAN_PAGES})
  install(FILES ${BODYSCHEMA_MAN_PAGES} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
else()
  message(STATUS "help2man not found: no man pages (apt-get install help2man)")
endif()
# sim.hpp only with the library it declares
set(BODYSCHEMA_SIM_HEADER_EXCLUDE)
if(NOT BODYSCHEMA_BUILD_SIM)
  set(BODYSCHEMA_SIM_HEADER_EXCLUDE PATTERN sim.hpp EXCLUDE)
endif()
install(DIRECTORY include/bodyschema DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  ${BODYSCHEMA_SIM_HEADER_EXCLUDE})
install(EXPORT bodyschemaTargets NAMESPACE bodyschema::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/bodyschema)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/bodyschemaConfig.cmake.in
  ${PROJECT_BINARY_DIR}/bodyschemaConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/bodyschema)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/bodyschemaConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/bodyschemaConfig.cmake
  ${PROJECT_BINARY_DIR}/bodyschemaConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/bodyschema)

if(BODYSCHEMA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(BODYSCHEMA_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(BODYSCHEMA_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
