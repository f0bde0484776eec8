find_package(benchmark REQUIRED)
find_package(Threads REQUIRED)

# Peers, benchmarked side by side in the same binary when they are installed.
find_package(Boost 1.71 QUIET)
find_package(GSL QUIET)

file(GLOB gapless_bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
if(NOT TARGET gapless_synth) # built with the examples
  list(REMOVE_ITEM gapless_bench_sources ${CMAKE_CURRENT_SOURCE_DIR}/skeleton_bench.cpp
       ${CMAKE_CURRENT_SOURCE_DIR}/rotation_bench.cpp)
endif()
add_executable(gapless-bench ${gapless_bench_sources})
target_link_libraries(gapless-bench PRIVATE gapless::gapless benchmark::benchmark_main Threads::Threads)
# The synthetic signer (examples/synth) drives the inverse-kinematics and rotation-space splice benchmarks.
if(TARGET gapless_synth)
  target_link_libraries(gapless-bench PRIVATE gapless_synth)
endif()
if(Boost_FOUND)
  target_link_libraries(gapless-bench PRIVATE Boost::headers)
  target_compile_definitions(gapless-bench PRIVATE GAPLESS_BENCH_HAVE_BOOST=1)
endif()
if(GSL_FOUND)
  target_link_libraries(gapless-bench PRIVATE GSL::gsl)
  target_compile_definitions(gapless-bench PRIVATE GAPLESS_BENCH_HAVE_GSL=1)
endif()
message(STATUS "gapless benchmarks: Boost.Math peers ${Boost_FOUND}, GSL peers ${GSL_FOUND}")
