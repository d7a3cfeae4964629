# libFuzzer targets (clang only): the CSV readers and the scenario loader.
# Each gets a short smoke run in ctest; docs/architecture.md has the command
# for a long run.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "BODYSCHEMA_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()
set(BODYSCHEMA_FUZZ_SECONDS 3 CACHE STRING "Seconds of each fuzz smoke test")

# Coverage for the fuzzers' guidance in the code they read: the readers (io),
# the simulator's scenario loader, the state and options checks and the
# arrival times. Not everywhere: under ASan it made the rest of the suite
# (the lag search, the mappers) twice as slow. The far-field fit the arrivals
# fuzzer also runs has none: its Eigen code compiled alone (coverage options
# take a file out of its unity batch) cost half a minute of build.
target_compile_options(bodyschema_io PRIVATE -fsanitize=fuzzer-no-link)
set_property(SOURCE ${PROJECT_SOURCE_DIR}/src/core/estimator_options.cpp
  ${PROJECT_SOURCE_DIR}/src/core/estimator_state.cpp ${PROJECT_SOURCE_DIR}/src/core/arrivals.cpp
  TARGET_DIRECTORY bodyschema_core APPEND PROPERTY COMPILE_OPTIONS -fsanitize=fuzzer-no-link)
if(BODYSCHEMA_BUILD_SIM)
  target_compile_options(bodyschema_sim PRIVATE -fsanitize=fuzzer-no-link)
endif()

function(bodyschema_fuzzer name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name}_fuzz ${name}_fuzz.cpp)
  target_link_libraries(${name}_fuzz PRIVATE ${ARG_LIBS})
  target_compile_options(${name}_fuzz PRIVATE -fsanitize=fuzzer ${BODYSCHEMA_WARNINGS})
  target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
  if(BODYSCHEMA_BUILD_TESTS)
    add_test(NAME fuzz_smoke_${name}
      COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run.sh $<TARGET_FILE:${name}_fuzz> ${BODYSCHEMA_FUZZ_SECONDS}
              ${CMAKE_CURRENT_BINARY_DIR}/${name}_scratch ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    set_tests_properties(fuzz_smoke_${name} PROPERTIES LABELS fuzz COST 50)
  endif()
endfunction()

bodyschema_fuzzer(recording LIBS bodyschema_io)
bodyschema_fuzzer(positions LIBS bodyschema_io)
bodyschema_fuzzer(state LIBS bodyschema_io)
bodyschema_fuzzer(arrivals LIBS bodyschema_io)
if(BODYSCHEMA_BUILD_SIM)
  bodyschema_fuzzer(scenario LIBS bodyschema_sim)
endif()
