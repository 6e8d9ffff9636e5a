cmake_minimum_required(VERSION 3.20)
project(splinecast C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(SC_WERROR "Treat warnings as errors" ON)
option(SC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# The viewer (`splinecast view`) needs GLFW; the library never does. OFF, or no GLFW found: the
# CLI is built without it and `view` says so.
option(SC_VIEWER "Build the interactive viewer (needs GLFW 3)" ON)

# Error messages are deliberately truncated to their fixed buffers, hence -Wno-format-truncation.
add_compile_options(-Wall -Wextra -Wno-missing-field-initializers -Wno-format-truncation)
if(SC_WERROR)
  add_compile_options(-Werror)
endif()
if(SC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
# Fuzzing (fuzz/README.md): everything instrumented for libFuzzer's coverage, with ASan+UBSan;
# SC_FUZZ_SANITIZE=OFF keeps only the coverage instrumentation, for long campaigns that need
# many executions (findings are then replayed in the sanitized build).
option(SC_FUZZ "Instrument for libFuzzer and define the fuzz_* harnesses (clang)" OFF)
option(SC_FUZZ_SANITIZE "With SC_FUZZ: also ASan+UBSan" ON)
if(SC_FUZZ AND SC_FUZZ_SANITIZE)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined -Wno-unknown-warning-option)
  add_link_options(-fsanitize=address,undefined)
elseif(SC_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link -Wno-unknown-warning-option)
endif()
# POSIX for clock_gettime, strdup, getline.
add_compile_definitions(_POSIX_C_SOURCE=200809L)

find_package(PkgConfig REQUIRED)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
if(SC_VIEWER)
  pkg_check_modules(GLFW IMPORTED_TARGET glfw3)
  if(NOT GLFW_FOUND)
    message(STATUS "GLFW 3 not found: building without the viewer (splinecast view)")
  endif()
endif()
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)
pkg_check_modules(CJSON REQUIRED IMPORTED_TARGET libcjson)
pkg_check_modules(XML2 REQUIRED IMPORTED_TARGET libxml-2.0)
pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)
pkg_check_modules(ASSIMP REQUIRED IMPORTED_TARGET assimp)
find_library(QHULL_R qhull_r REQUIRED)
# pthreads: per-face preprocessing on every core (src/core/parallel.c) and the multi-threaded C
# backend of the isosurface ray caster (render/volume/iso_cpu.c).
find_package(Threads REQUIRED)

# The library: every .c under src/ (one concept per file; adding a file needs no edit here).
file(GLOB_RECURSE SC_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/*.c)

# Shaders are embedded into the library so the binaries work from any directory.
file(GLOB_RECURSE SC_SHADERS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/shaders/*.glsl)
set(SC_SHADER_C ${CMAKE_BINARY_DIR}/generated/shaders_embedded.c)
add_custom_command(
  OUTPUT ${SC_SHADER_C}
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR}/shaders -DOUT=${SC_SHADER_C}
          -P ${CMAKE_SOURCE_DIR}/cmake/embed_shaders.cmake
  DEPENDS ${SC_SHADERS} ${CMAKE_SOURCE_DIR}/cmake/embed_shaders.cmake
  COMMENT "Embedding GLSL shaders")

# The library is compiled once (position-independent, symbols hidden unless a public header marks
# them SC_API) into a static and a shared library. src/ is private to it: the apps and examples
# see only include/splinecast/, so an #include of a src/ header there fails to compile.
set(SC_DEPS PkgConfig::EPOXY PkgConfig::EGL PkgConfig::PNG PkgConfig::CJSON PkgConfig::XML2
    PkgConfig::ASSIMP ${QHULL_R} Threads::Threads m)
add_library(splinecast_objects OBJECT ${SC_SOURCES} ${SC_SHADER_C})
set_target_properties(splinecast_objects PROPERTIES POSITION_INDEPENDENT_CODE ON C_VISIBILITY_PRESET hidden)
target_include_directories(splinecast_objects PUBLIC ${CMAKE_SOURCE_DIR}/include PRIVATE ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(splinecast_objects PRIVATE ${SC_DEPS})

add_library(splinecast STATIC $<TARGET_OBJECTS:splinecast_objects>)
target_include_directories(splinecast PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include>
                                             $<INSTALL_INTERFACE:include>)
target_link_libraries(splinecast PUBLIC ${SC_DEPS})

add_library(splinecast_shared SHARED $<TARGET_OBJECTS:splinecast_objects>)
set_target_properties(splinecast_shared PROPERTIES OUTPUT_NAME splinecast VERSION 0.2.0 SOVERSION 0)
target_include_directories(splinecast_shared PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include>
                                                    $<INSTALL_INTERFACE:include>)
target_link_libraries(splinecast_shared PRIVATE ${SC_DEPS})

# Command-line tool.
file(GLOB SC_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/apps/splinecast/*.c)
add_executable(splinecast_cli ${SC_APP_SOURCES})
set_target_properties(splinecast_cli PROPERTIES OUTPUT_NAME splinecast)
target_link_libraries(splinecast_cli PRIVATE splinecast)
target_compile_definitions(splinecast_cli PRIVATE SC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# The viewer (`splinecast view`, docs/viewer.md): apps/viewer/*.c, on the public headers and GLFW.
# A library of its own so that tests/test_view_*.c can check its input mapping and script parser.
if(SC_VIEWER AND GLFW_FOUND)
  file(GLOB SC_VIEWER_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/apps/viewer/*.c)
  add_library(splinecast_viewer STATIC ${SC_VIEWER_SOURCES})
  target_include_directories(splinecast_viewer PUBLIC ${CMAKE_SOURCE_DIR}/apps/viewer)
  target_link_libraries(splinecast_viewer PUBLIC splinecast PkgConfig::GLFW)
  target_link_libraries(splinecast_cli PRIVATE splinecast_viewer)
  target_compile_definitions(splinecast_cli PRIVATE SC_HAVE_VIEWER=1)
endif()

# Sample generator (writes samples/*.igs with the project's own IGES writer).
if(EXISTS ${CMAKE_SOURCE_DIR}/samples/gen_samples.c)
  add_executable(gen_samples ${CMAKE_SOURCE_DIR}/samples/gen_samples.c)
  target_link_libraries(gen_samples PRIVATE splinecast)
  target_include_directories(gen_samples PRIVATE ${CMAKE_SOURCE_DIR}/src)
endif()

# Tests: each tests/test_*.c is one cmocka executable; tests/corpus_*.c are the long corpus runs
# (label "corpus"). All run with the repository root as working directory so that
# ../shared/data resolves as in CI.
enable_testing()
file(GLOB SC_TESTS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/test_*.c ${CMAKE_SOURCE_DIR}/tests/corpus_*.c)
file(GLOB SC_TEST_SUPPORT CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/support/*.c)
if(SC_TEST_SUPPORT)
  add_library(sc_test_support STATIC ${SC_TEST_SUPPORT})
  target_link_libraries(sc_test_support PUBLIC splinecast PkgConfig::CMOCKA)
  target_include_directories(sc_test_support PUBLIC ${CMAKE_SOURCE_DIR}/src) # tests see the internals
endif()
foreach(t ${SC_TESTS})
  get_filename_component(name ${t} NAME_WE)
  if(name MATCHES "^test_view" AND NOT TARGET splinecast_viewer)
    continue() # built without the viewer
  endif()
  add_executable(${name} ${t})
  target_link_libraries(${name} PRIVATE splinecast PkgConfig::CMOCKA)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/src)
  if(SC_TEST_SUPPORT)
    target_link_libraries(${name} PRIVATE sc_test_support)
  endif()
  if(name MATCHES "^test_view")
    target_link_libraries(${name} PRIVATE splinecast_viewer)
  endif()
  add_test(NAME ${name} COMMAND ${name} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "SC_BIN_DIR=${CMAKE_BINARY_DIR}")
  if(name MATCHES "^corpus_")
    set_tests_properties(${name} PROPERTIES LABELS corpus TIMEOUT 900)
  else()
    set_tests_properties(${name} PROPERTIES LABELS unit TIMEOUT 300)
  endif()
endforeach()
# test_iso_gpu runs llvmpipe's unoptimised pass 3 (render/volume/iso_renderer.h) next to the C
# backend: minutes when the 2 cores are shared.
if(TEST test_iso_gpu)
  set_tests_properties(test_iso_gpu PROPERTIES TIMEOUT 900)
endif()

# Installation: headers, static and shared library, splinecast.pc, and the CMake package
# (find_package(Splinecast) -> Splinecast::splinecast, the static library, and
# Splinecast::splinecast_shared).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS splinecast splinecast_shared EXPORT SplinecastTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS splinecast_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${CMAKE_SOURCE_DIR}/include/splinecast DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT SplinecastTargets NAMESPACE Splinecast:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Splinecast)
configure_package_config_file(${CMAKE_SOURCE_DIR}/cmake/SplinecastConfig.cmake.in
                              ${CMAKE_BINARY_DIR}/SplinecastConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Splinecast)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/SplinecastConfigVersion.cmake VERSION 0.2.0
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/SplinecastConfig.cmake ${CMAKE_BINARY_DIR}/SplinecastConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Splinecast)
get_filename_component(SC_QHULL_DIR ${QHULL_R} DIRECTORY)
configure_file(${CMAKE_SOURCE_DIR}/cmake/splinecast.pc.in ${CMAKE_BINARY_DIR}/splinecast.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/splinecast.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# apps/ and examples/ may include only the public headers (compiling them without src/ on the
# include path catches most; this also catches a relative path into src/).
add_test(NAME public_headers_only
         COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -P ${CMAKE_SOURCE_DIR}/cmake/check_public_includes.cmake)
set_tests_properties(public_headers_only PROPERTIES LABELS unit)
# The examples built against the installed package (CMake and pkg-config) and run.
add_test(NAME examples_installed
         COMMAND ${CMAKE_COMMAND} -DBUILD=${CMAKE_BINARY_DIR} -DSRC=${CMAKE_SOURCE_DIR}
                 -P ${CMAKE_SOURCE_DIR}/cmake/test_examples.cmake)
set_tests_properties(examples_installed PROPERTIES LABELS unit TIMEOUT 900)

# STEP test oracle: Open CASCADE's STEPControl_Reader (Debian libocct-data-exchange-dev), in
# tests only — a helper program that prints OCCT's face count per file for corpus_step. Built
# only when OCCT is installed; the library and the CLI never use it.
find_path(SC_OCCT_INCLUDE STEPControl_Reader.hxx PATHS /usr/include/opencascade)
find_library(SC_OCCT_TKSTEP TKSTEP)
if(SC_OCCT_INCLUDE AND SC_OCCT_TKSTEP AND TARGET corpus_step)
  enable_language(CXX)
  add_executable(occt_step_faces ${CMAKE_SOURCE_DIR}/tests/oracle/occt_step_faces.cpp)
  target_include_directories(occt_step_faces PRIVATE ${SC_OCCT_INCLUDE})
  # OCCT's headers use std::iterator, deprecated in C++17.
  target_compile_options(occt_step_faces PRIVATE -Wno-deprecated-declarations)
  target_link_libraries(occt_step_faces PRIVATE TKSTEP TKXSBase TKSTL TKMesh TKBRep TKTopAlgo TKG3d TKGeomBase TKMath TKernel)
  target_compile_definitions(corpus_step PRIVATE SC_OCCT_STEP_FACES="$<TARGET_FILE:occt_step_faces>")
  add_dependencies(corpus_step occt_step_faces)
  # 317 files through both readers (about 2 min of CPU each on the CI machine); the default
  # corpus limit is too tight where other jobs share the two cores.
  set_tests_properties(corpus_step PROPERTIES TIMEOUT 1800)
  if(TARGET corpus_step_render)
    target_compile_definitions(corpus_step_render PRIVATE SC_OCCT_STEP_FACES="$<TARGET_FILE:occt_step_faces>")
    add_dependencies(corpus_step_render occt_step_faces)
  endif()
endif()

# Fuzz harnesses (fuzz/README.md, scripts/fuzz.sh): with -DSC_FUZZ=ON (clang) one fuzz_<target>
# per target (build only those; build-fuzz/ is shared by make fuzz and the ctest test). The
# replay of tests/fuzz-regressions/ runs in every build (test_fuzz_regressions); the timed run of
# every harness is the ctest test fuzz_harnesses (skipped with a message without clang).
set(SC_FUZZ_TARGETS iges step gismo vtu stl camera material scene)
if(SC_FUZZ)
  foreach(f ${SC_FUZZ_TARGETS})
    add_executable(fuzz_${f} ${CMAKE_SOURCE_DIR}/fuzz/fuzz_main.c ${CMAKE_SOURCE_DIR}/fuzz/fuzz_targets.c)
    target_compile_definitions(fuzz_${f} PRIVATE SC_FUZZ_TARGET="${f}")
    target_link_options(fuzz_${f} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(fuzz_${f} PRIVATE splinecast)
    target_include_directories(fuzz_${f} PRIVATE ${CMAKE_SOURCE_DIR}/src) # harnesses call the readers
  endforeach()
endif()
if(TARGET test_fuzz_regressions)
  target_sources(test_fuzz_regressions PRIVATE ${CMAKE_SOURCE_DIR}/fuzz/fuzz_targets.c)
  target_include_directories(test_fuzz_regressions PRIVATE ${CMAKE_SOURCE_DIR}/fuzz)
endif()
add_test(NAME fuzz_harnesses COMMAND ${CMAKE_SOURCE_DIR}/scripts/fuzz.sh --seconds 20 --seed 1 --build
                                     ${CMAKE_SOURCE_DIR}/build-fuzz WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(fuzz_harnesses PROPERTIES LABELS fuzz TIMEOUT 2400 SKIP_RETURN_CODE 77
                                                ENVIRONMENT "SC_BIN_DIR=${CMAKE_BINARY_DIR}")
