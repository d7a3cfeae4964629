# A tiny consumer of the installed library: proves find_package(bodyschema),
# bodyschema::io and, when the simulator was built, bodyschema::sim.
cmake_minimum_required(VERSION 3.22)
project(bodyschema_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(bodyschema REQUIRED CONFIG)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE bodyschema::io)
if(bodyschema_HAS_SIM)
  add_executable(sim_consumer sim_consumer.cpp)
  target_link_libraries(sim_consumer PRIVATE bodyschema::sim)
endif()
