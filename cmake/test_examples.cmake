# make test: installs the build into a temporary prefix, builds examples/ against the installed
# package three times — with CMake (find_package(Splinecast)), with pkg-config against the static
# and against the shared library — and runs every build's programs on the samples, checking their
# outputs.
set(PREFIX ${BUILD}/examples-test/prefix)
set(WORK ${BUILD}/examples-test)
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK}/out)

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(OUT "${out}" PARENT_SCOPE)
endfunction()

run(${CMAKE_COMMAND} --install ${BUILD} --prefix ${PREFIX})
foreach(f include/splinecast/sc_renderer.h lib/libsplinecast.a lib/libsplinecast.so lib/pkgconfig/splinecast.pc
          lib/cmake/Splinecast/SplinecastConfig.cmake)
  if(NOT EXISTS ${PREFIX}/${f})
    message(FATAL_ERROR "not installed: ${f}")
  endif()
endforeach()

# GLFW belongs to the viewer only: the library, its .pc and its CMake package must not need it.
file(READ ${PREFIX}/lib/pkgconfig/splinecast.pc pc_text)
file(READ ${PREFIX}/lib/cmake/Splinecast/SplinecastConfig.cmake config_text)
file(GLOB target_files ${PREFIX}/lib/cmake/Splinecast/SplinecastTargets*.cmake)
foreach(f ${target_files})
  file(READ ${f} t)
  string(APPEND config_text "${t}")
endforeach()
if(pc_text MATCHES "glfw" OR config_text MATCHES "[Gg][Ll][Ff][Ww]")
  message(FATAL_ERROR "the installed splinecast.pc or CMake package requires GLFW")
endif()
run(readelf -d ${PREFIX}/lib/libsplinecast.so)
if(OUT MATCHES "glfw")
  message(FATAL_ERROR "libsplinecast.so links GLFW:\n${OUT}")
endif()

# 1. CMake package
run(${CMAKE_COMMAND} -S ${SRC}/examples -B ${WORK}/cmake-build -DCMAKE_PREFIX_PATH=${PREFIX}
    -DCMAKE_BUILD_TYPE=RelWithDebInfo)
run(${CMAKE_COMMAND} --build ${WORK}/cmake-build)
# 2. pkg-config (static: the private requirements come along)
set(ENV{PKG_CONFIG_PATH} ${PREFIX}/lib/pkgconfig)
run(pkg-config --cflags --libs --static splinecast)
string(STRIP "${OUT}" flags)
separate_arguments(flags UNIX_COMMAND "${flags}")
file(MAKE_DIRECTORY ${WORK}/pc-build)
foreach(example load_and_render pick iso_volume)
  run(cc -std=c11 -Wall -Werror ${SRC}/examples/${example}.c -o ${WORK}/pc-build/${example}
      -Wl,-Bstatic -lsplinecast -Wl,-Bdynamic ${flags})
endforeach()

# 3. the shared library (pkg-config without --static): every function the examples call must be
#    exported (SC_API), which the static builds cannot show.
run(pkg-config --cflags --libs splinecast)
string(STRIP "${OUT}" so_flags)
separate_arguments(so_flags UNIX_COMMAND "${so_flags}")
file(MAKE_DIRECTORY ${WORK}/so-build)
foreach(example load_and_render pick iso_volume)
  run(cc -std=c11 -Wall -Werror ${SRC}/examples/${example}.c -o ${WORK}/so-build/${example} ${so_flags}
      -Wl,-rpath,${PREFIX}/lib)
endforeach()

foreach(bin cmake-build pc-build so-build)
  set(B ${WORK}/${bin})
  run(${B}/load_and_render ${SRC}/samples/bracket.igs ${WORK}/out/${bin}-bracket.png)
  if(NOT OUT MATCHES "wrote .*bracket.png .*bracket.json" OR OUT MATCHES " 0 of ")
    message(FATAL_ERROR "load_and_render: unexpected output: ${OUT}")
  endif()
  file(SIZE ${WORK}/out/${bin}-bracket.png png_size)
  if(png_size LESS 1000)
    message(FATAL_ERROR "load_and_render: ${bin}-bracket.png has only ${png_size} bytes")
  endif()
  run(${B}/pick ${SRC}/samples/bracket.igs 128 128)
  if(NOT OUT MATCHES "pixel 128 128: object 1 face [0-9]+ uv ")
    message(FATAL_ERROR "pick: expected a face under the centre pixel: ${OUT}")
  endif()
  run(${B}/pick ${SRC}/samples/bracket.igs 0 0)
  if(NOT OUT MATCHES "background")
    message(FATAL_ERROR "pick: expected background at the corner: ${OUT}")
  endif()
  run(${B}/iso_volume ${SRC}/samples/beam_stress.xml von_mises ${WORK}/out/${bin}-beam.png)
  if(NOT OUT MATCHES "field von_mises: range" OR NOT EXISTS ${WORK}/out/${bin}-beam.png)
    message(FATAL_ERROR "iso_volume: unexpected output: ${OUT}")
  endif()
  message(STATUS "${bin}: ${OUT}")
endforeach()
