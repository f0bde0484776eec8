# Thin programs over the library. The C3D codec is here, not in include/: the library has no I/O.
file(GLOB gapless_c3d_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/c3d/*.cpp)
if(gapless_c3d_sources)
  add_library(gapless_c3d STATIC ${gapless_c3d_sources})
  target_include_directories(gapless_c3d PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(gapless_c3d PUBLIC gapless::gapless)
endif()

# The BVH codec (examples/bvh/, docs/reference/bvh.md): independent of the library, only Eigen.
add_library(gapless_bvh STATIC bvh/bvh.cpp)
target_include_directories(gapless_bvh PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gapless_bvh PUBLIC Eigen3::Eigen)
target_compile_features(gapless_bvh PUBLIC cxx_std_20)
# A fixed animated skeleton written as BVH, for tests/blender/blender_test.sh.
add_executable(gapless-bvh-sample bvh/bvh_sample.cpp)
target_link_libraries(gapless-bvh-sample PRIVATE gapless_bvh)

find_package(CLI11 CONFIG QUIET)
find_package(nlohmann_json 3 QUIET)
file(GLOB gapless_cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
if(CLI11_FOUND AND nlohmann_json_FOUND AND TARGET gapless_c3d AND gapless_cli_sources)
  add_executable(gapless-cli ${gapless_cli_sources})
  set_target_properties(gapless-cli PROPERTIES OUTPUT_NAME gapless)
  target_link_libraries(gapless-cli PRIVATE gapless_c3d gapless_synth gapless_bvh CLI11::CLI11 nlohmann_json::nlohmann_json)
  # `gapless view`'s page: edited as view/player.html, compiled in as bytes.
  set(gapless_player_header ${CMAKE_CURRENT_BINARY_DIR}/generated/view/player_html.hpp)
  add_custom_command(OUTPUT ${gapless_player_header}
    COMMAND ${CMAKE_COMMAND} -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/view/player.html -DOUTPUT=${gapless_player_header}
            -DNAME=player_html -P ${CMAKE_CURRENT_SOURCE_DIR}/view/embed.cmake
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/view/player.html ${CMAKE_CURRENT_SOURCE_DIR}/view/embed.cmake
    COMMENT "Embedding view/player.html" VERBATIM)
  target_sources(gapless-cli PRIVATE ${gapless_player_header})
  target_include_directories(gapless-cli PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)

  add_executable(gapless-demo-clip demo/make_demo_clip.cpp)
  target_link_libraries(gapless-demo-clip PRIVATE gapless_c3d)
elseif(GAPLESS_BUILD_EXAMPLES)
  message(STATUS "gapless: the CLI needs CLI11 and nlohmann_json (Debian libcli11-dev nlohmann-json3-dev)")
endif()

# Gap-filling accuracy on the real recordings (docs/howto/fill.md). No test runs the two
# accuracy programs, so the sanitizer build leaves them out (GAPLESS_BUILD_ACCURACY=OFF).
if(TARGET gapless_c3d AND GAPLESS_BUILD_ACCURACY)
  add_executable(gapless-fill-accuracy fill_accuracy/fill_accuracy.cpp)
  target_link_libraries(gapless-fill-accuracy PRIVATE gapless_c3d)
endif()

# The synthetic signer (examples/synth/), for the demo and the tests.
add_library(gapless_synth STATIC synth/signer.cpp synth/vocabulary.cpp synth/takes.cpp)
target_include_directories(gapless_synth PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gapless_synth PUBLIC gapless::gapless)

# Transition quality on the real recordings (docs/design/transitions.md).
if(TARGET gapless_c3d AND GAPLESS_BUILD_ACCURACY)
  add_executable(gapless-transition-accuracy transition_accuracy/transition_accuracy.cpp)
  target_link_libraries(gapless-transition-accuracy PRIVATE gapless_c3d)
endif()

# The README's library example, compiled so the README cannot rot.
add_executable(gapless-quickstart quickstart/quickstart.cpp)
target_link_libraries(gapless-quickstart PRIVATE gapless::gapless)
