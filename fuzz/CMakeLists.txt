# libFuzzer targets for the parsers of untrusted input (issue 17). Built only with
# -DFUNCVOL_FUZZ=ON and clang; scripts/fuzz configures build-fuzz/ with
# CMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined" (the library and everything else
# instrumented) and runs each target on a copy of fuzz/corpus/<target>/.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "FUNCVOL_FUZZ needs clang (libFuzzer); configure with "
                      "-DCMAKE_CXX_COMPILER=clang++, or run scripts/fuzz")
endif()

set(FUNCVOL_FUZZ_TARGETS container raw_series csv frame_message)
# io/vtk_precheck.h is new; until it exists the vtk_header target is left out.
if(EXISTS ${PROJECT_SOURCE_DIR}/src/funcvol/io/vtk_precheck.h)
  list(APPEND FUNCVOL_FUZZ_TARGETS vtk_header)
else()
  message(STATUS "funcvol fuzz: no src/funcvol/io/vtk_precheck.h yet, no fuzz_vtk_header")
endif()

foreach(target ${FUNCVOL_FUZZ_TARGETS})
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_compile_options(fuzz_${target} PRIVATE ${FUNCVOL_WARNINGS})
  target_link_libraries(fuzz_${target} PRIVATE funcvol)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
set(FUNCVOL_FUZZ_TARGETS ${FUNCVOL_FUZZ_TARGETS} PARENT_SCOPE)

# Writes the frame_message and VTK seeds (see seedgen.cpp); an ordinary program, not a fuzzer.
add_executable(fuzz_seedgen seedgen.cpp)
target_compile_options(fuzz_seedgen PRIVATE ${FUNCVOL_WARNINGS})
target_link_libraries(fuzz_seedgen PRIVATE funcvol VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
