find_package(doctest REQUIRED)

# The real recordings live beside the project, never inside it. Tests that need them skip
# visibly (doctest's "skipped" count and a message) when the folder is absent.
set(GAPLESS_C3D_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data/c3d" CACHE PATH
    "Folder of the shared real C3D recordings used by the tests")

add_library(gapless_test_main OBJECT test_main.cpp)
target_link_libraries(gapless_test_main PUBLIC gapless::gapless doctest::doctest)

# The heavy entry points (fill methods, clip filters, concatenate, compare) in float and double,
# compiled once for every test: the test files that call them include <gapless/instances.hpp>,
# which declares them extern (docs/design/build_time.md).
add_library(gapless_test_instances STATIC instances_float.cpp instances_double.cpp)
target_link_libraries(gapless_test_instances PUBLIC gapless::gapless)

# One executable per *_test.cpp, so ctest runs them in parallel and names failures by file.
file(GLOB gapless_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
# skeleton_bvh_test checks the tool's skeleton conversions (examples/cli/skeleton_json.cpp,
# skeleton_bvh.cpp), which need nlohmann_json, as the tool does.
find_package(nlohmann_json 3 QUIET)
if(NOT nlohmann_json_FOUND OR NOT TARGET gapless_c3d)
  list(REMOVE_ITEM gapless_test_sources ${CMAKE_CURRENT_SOURCE_DIR}/skeleton_bvh_test.cpp)
endif()
foreach(source IN LISTS gapless_test_sources)
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE gapless_test_main gapless_test_instances gapless::gapless doctest::doctest)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/examples)
  target_compile_definitions(${name} PRIVATE GAPLESS_C3D_DATA_DIR="${GAPLESS_C3D_DATA_DIR}"
                                             GAPLESS_FUZZ_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fuzz")
  if(TARGET gapless_c3d)
    target_link_libraries(${name} PRIVATE gapless_c3d)
  endif()
  if(TARGET gapless_synth)
    target_link_libraries(${name} PRIVATE gapless_synth)
  endif()
  if(TARGET gapless_bvh)
    target_link_libraries(${name} PRIVATE gapless_bvh)
  endif()
  add_test(NAME ${name} COMMAND ${name})
endforeach()

if(TARGET skeleton_bvh_test)
  target_sources(skeleton_bvh_test PRIVATE ${PROJECT_SOURCE_DIR}/examples/cli/skeleton_json.cpp
                                           ${PROJECT_SOURCE_DIR}/examples/cli/skeleton_bvh.cpp
                                           ${PROJECT_SOURCE_DIR}/examples/cli/json_text.cpp)
  target_link_libraries(skeleton_bvh_test PRIVATE nlohmann_json::nlohmann_json)
  target_compile_definitions(skeleton_bvh_test PRIVATE GAPLESS_TEMPLATES_DIR="${PROJECT_SOURCE_DIR}/examples/templates")
endif()

# CLI tests: shell scripts run against the built tool.
if(TARGET gapless-cli)
  file(GLOB gapless_cli_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*_test.sh)
  foreach(script IN LISTS gapless_cli_tests)
    get_filename_component(name ${script} NAME_WE)
    add_test(NAME cli_${name} COMMAND bash ${script} $<TARGET_FILE:gapless-cli> $<TARGET_FILE:gapless-demo-clip>
             ${GAPLESS_C3D_DATA_DIR})
    # Exit status 77: skipped (view_test.sh when no Chromium is installed, recordings_test.sh
    # without the shared recordings).
    set_tests_properties(cli_${name} PROPERTIES SKIP_RETURN_CODE 77)
    # Under the sanitizers the scripts that can run a smaller sample do (GAPLESS_QUICK).
    if(CMAKE_CXX_FLAGS MATCHES "sanitize")
      set_tests_properties(cli_${name} PROPERTIES ENVIRONMENT GAPLESS_QUICK=1)
    endif()
  endforeach()
endif()

# What the BVH writer (examples/bvh) writes, imported by Blender headless and compared with the
# codec's own forward kinematics (docs/reference/bvh.md). Skipped (77) without Blender unless
# GAPLESS_REQUIRE_BLENDER=1. Once, in the release half: Blender gains nothing from the sanitizers.
if(TARGET gapless-bvh-sample AND NOT CMAKE_CXX_FLAGS MATCHES "sanitize")
  add_test(NAME bvh_blender
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/blender/blender_test.sh $<TARGET_FILE:gapless-bvh-sample>
            ${CMAKE_CURRENT_SOURCE_DIR}/blender/import_bvh.py)
  set_tests_properties(bvh_blender PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
  # The tutorial's picture's script (examples/blender/render_bvh.py), at a small size.
  add_test(NAME bvh_blender_render
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/blender/render_test.sh $<TARGET_FILE:gapless-bvh-sample>
            ${PROJECT_SOURCE_DIR}/examples/blender/render_bvh.py)
  set_tests_properties(bvh_blender_render PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()

# A consumer project that find_package(gapless)s this build tree.
add_test(NAME package_consumer
  COMMAND ${CMAKE_CTEST_COMMAND}
    --build-and-test ${CMAKE_CURRENT_SOURCE_DIR}/package ${CMAKE_CURRENT_BINARY_DIR}/package
    --build-generator ${CMAKE_GENERATOR}
    --build-options -Dgapless_DIR=${PROJECT_BINARY_DIR} -DCMAKE_BUILD_TYPE=Release
    --test-command package_consumer)

# Headers include only the rooms the architecture allows.
add_test(NAME rooms COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/rooms_test.sh ${PROJECT_SOURCE_DIR}/include)

# Every public header compiles on its own, warnings as errors (CMake's
# VERIFY_INTERFACE_HEADER_SETS: one source file per header that includes only it). Once, in
# the release build: the sanitizers add nothing to a file that only declares.
if(NOT CMAKE_CXX_FLAGS MATCHES "sanitize")
  add_test(NAME headers_alone
    COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target all_verify_interface_header_sets)
endif()

# The README's example is real code.
if(TARGET gapless-quickstart)
  add_test(NAME docs_readme_example
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/docs_test.sh ${PROJECT_SOURCE_DIR}/README.md
            ${PROJECT_SOURCE_DIR}/examples/quickstart/quickstart.cpp $<TARGET_FILE:gapless-quickstart>)
endif()

# The C3D reader under libFuzzer (tests/fuzz): a one-minute run when clang-14 and its libFuzzer
# runtime are installed, skipped visibly (exit 77) otherwise. `make fuzz` runs the long one.
# Once, in the sanitizer half: the fuzz target is built by clang with its own sanitizers, so a
# second run from the release half would repeat the same minute. Every kept input is also
# replayed without clang by a case of c3d_test, in both halves.
if(CMAKE_CXX_FLAGS MATCHES "sanitize")
  add_test(NAME c3d_fuzz_short
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run_fuzz.sh ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/fuzz
            ${GAPLESS_C3D_DATA_DIR} -max_total_time=60 -timeout=30 -rss_limit_mb=2048 -malloc_limit_mb=1024 -max_len=8192)
  set_tests_properties(c3d_fuzz_short PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)
endif()
if(TARGET gapless_c3d)
  # The generator of the committed seeds (tests/fuzz/seeds) and hostile inputs (tests/fuzz/corpus).
  add_executable(c3d_make_seeds fuzz/make_seeds.cpp)
  target_include_directories(c3d_make_seeds PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/fuzz)
  target_link_libraries(c3d_make_seeds PRIVATE gapless_c3d)
endif()

# --- Library how-tos (docs/howto/library_*.md) ------------------------------------------------
# Each page's ```cpp blocks, in order, are one program (tests/docs/snippets.cmake extracts them);
# it is built with the project's flags and its standard output must be the page's ```text block
# after "It prints:" (tests/docs/run_snippet.sh).
file(GLOB gapless_howto_pages CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/docs/howto/library_*.md)
foreach(page IN LISTS gapless_howto_pages)
  get_filename_component(name ${page} NAME_WE)
  set(program_source ${CMAKE_CURRENT_BINARY_DIR}/docs/${name}.cpp)
  add_custom_command(
    OUTPUT ${program_source}
    COMMAND ${CMAKE_COMMAND} -DINPUT=${page} -DOUTPUT=${program_source} -P ${CMAKE_CURRENT_SOURCE_DIR}/docs/snippets.cmake
    DEPENDS ${page} ${CMAKE_CURRENT_SOURCE_DIR}/docs/snippets.cmake
    COMMENT "Extracting the program of docs/howto/${name}.md"
    VERBATIM)
  add_executable(docs_${name} ${program_source})
  # The page is what a user writes; the build adds the instances the tests share, so that the
  # library's own methods are not compiled again for each page (gapless/instances.hpp).
  target_compile_options(docs_${name} PRIVATE -include gapless/instances.hpp)
  target_link_libraries(docs_${name} PRIVATE gapless_test_instances gapless::gapless)
  add_test(NAME docs_${name}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/docs/run_snippet.sh ${page} $<TARGET_FILE:docs_${name}>)
endforeach()
# --- end of the library how-tos ------------------------------------------------------------------

# The longest tests start first (ctest -j runs the highest COST first; without it, on a fresh
# checkout, they start in name order and the last of them runs alone on one core).
foreach(long_test IN ITEMS headers_alone cli_recordings_test cli_recordings_splice_test c3d_fuzz_short cli_cli_test
                           cli_plot_test)
  if(TEST ${long_test})
    set_tests_properties(${long_test} PROPERTIES COST 100)
  endif()
endforeach()
