find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per module folder (tests/core, tests/io, …), so a module's tests link only
# what they need and a broken test file in one module does not hide the others.
set(FUNCVOL_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)
# The test programs fit in-process and ctest -j runs several at once: their OpenMP threads spin as
# briefly as the funcvol executable's do (kOmpSpinCount, read from its one definition).
file(STRINGS ${PROJECT_SOURCE_DIR}/apps/funcvol/omp_waits.h FUNCVOL_SPIN_LINE
     REGEX "kOmpSpinCount = \"[0-9]+\"")
string(REGEX MATCH "[0-9]+" FUNCVOL_SPIN_COUNT "${FUNCVOL_SPIN_LINE}")
if(NOT FUNCVOL_SPIN_COUNT)
  message(FATAL_ERROR "tests: no kOmpSpinCount in apps/funcvol/omp_waits.h")
endif()
set(FUNCVOL_TEST_OMP_WAITS "GOMP_SPINCOUNT=${FUNCVOL_SPIN_COUNT}")
file(GLOB FUNCVOL_TEST_MODULES LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${FUNCVOL_TEST_MODULES})
  if(IS_DIRECTORY ${dir})
    get_filename_component(module ${dir} NAME)
    file(GLOB sources CONFIGURE_DEPENDS ${dir}/*_test.cpp)
    # tests/render_gl needs the GL renderer; without it (FUNCVOL_GL off) it is not built.
    if(sources AND module STREQUAL "render_gl" AND NOT TARGET funcvol_render_gl)
      set(sources "")
    endif()
    if(sources)
      add_executable(test_${module} ${sources})
      target_compile_options(test_${module} PRIVATE ${FUNCVOL_WARNINGS} ${FUNCVOL_DRIVER_FLAGS})
      target_include_directories(test_${module} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
      target_compile_definitions(test_${module} PRIVATE
        FUNCVOL_CLI="$<TARGET_FILE:funcvol_cli>"
        FUNCVOL_PYTHON="/usr/bin/python3"
        FUNCVOL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
      target_link_libraries(test_${module} PRIVATE funcvol GTest::gtest_main fmt::fmt
        nlohmann_json::nlohmann_json PNG::PNG VTK::CommonCore VTK::CommonDataModel
        VTK::CommonExecutionModel VTK::IOXML VTK::IOLegacy)
      if(module STREQUAL "render_gl")
        target_link_libraries(test_${module} PRIVATE funcvol_render_gl)
      endif()
      if(module STREQUAL "render" AND FUNCVOL_BUILD_BENCH)
        target_compile_definitions(test_${module} PRIVATE
          FUNCVOL_BENCH_RENDER="$<TARGET_FILE:bench_render>")
        add_dependencies(test_${module} bench_render)
      endif()
      if(module STREQUAL "render" AND TARGET funcvol_render_gl)
        target_compile_definitions(test_${module} PRIVATE FUNCVOL_TEST_GL=1)
      endif()
      if(module STREQUAL "cli")
        target_include_directories(test_${module} PRIVATE ${PROJECT_SOURCE_DIR}/apps/funcvol)
      endif()
      if(module STREQUAL "cli" OR module STREQUAL "render")
        add_dependencies(test_${module} funcvol_cli)
        if(FUNCVOL_MPI)
          target_compile_definitions(test_${module} PRIVATE FUNCVOL_MPIEXEC="${MPIEXEC_EXECUTABLE}")
        endif()
      endif()
      # tests/viewer: the viewer's window-free logic, and `funcvol view` end to end under Xvfb.
      if(module STREQUAL "viewer")
        target_link_libraries(test_${module} PRIVATE funcvol_viewer_logic)
        add_dependencies(test_${module} funcvol_cli)
        if(FUNCVOL_VIEWER)
          target_link_libraries(test_${module} PRIVATE funcvol_viewer)  # defines FUNCVOL_HAVE_VIEWER
        endif()
      endif()
      if(module STREQUAL "render")
        # The RenderCli tests' encoded tornado, once for all of them (under a sanitizer the encode
        # is most of each test's time); run alone, the test program encodes its own.
        set(render_data ${CMAKE_CURRENT_BINARY_DIR}/render_cli_data)
        add_test(NAME RenderCli.Setup.EncodeTheTornado
                 COMMAND sh -c "rm -rf '${render_data}' && mkdir -p '${render_data}' && \
'$<TARGET_FILE:funcvol_cli>' gen tornado --size 16 --steps 5 -o '${render_data}/t' >/dev/null && \
'$<TARGET_FILE:funcvol_cli>' encode '${render_data}/t' -o '${render_data}/t.fvol' --normalize max \
--gof 4 >/dev/null")
        set_tests_properties(RenderCli.Setup.EncodeTheTornado PROPERTIES
          FIXTURES_SETUP render_cli_data TIMEOUT 600)
        gtest_discover_tests(test_${module} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600
          FIXTURES_REQUIRED render_cli_data
          ENVIRONMENT "FUNCVOL_RENDER_CLI_DATA=${render_data};${FUNCVOL_TEST_OMP_WAITS}")
      else()
        gtest_discover_tests(test_${module} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600
          ENVIRONMENT "${FUNCVOL_TEST_OMP_WAITS}")
      endif()
    endif()
  endif()
endforeach()

# The include graph against docs/DESIGN.md's layers (the build enforces the arrows between
# modules; this also names the line and checks external headers), and the checker's own test.
add_test(NAME Layers.EveryIncludeFollowsTheDesign
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check-layers ${PROJECT_SOURCE_DIR})
add_test(NAME Layers.CheckerCatchesAWrongIncludeAndACycle
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check-layers --self-test)

# The Python module's tests (python/tests, pytest), against the module built into build/python.
if(FUNCVOL_PYTHON)
  add_test(NAME Python.ModuleTests
           COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider
                   ${PROJECT_SOURCE_DIR}/python/tests)
  set_tests_properties(Python.ModuleTests PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;FUNCVOL_CLI=$<TARGET_FILE:funcvol_cli>"
    TIMEOUT 600)
  # The ParaView reader plugin in pvpython, offscreen (tests/paraview/reader_test.py). Skipped
  # (exit 69 from scripts/pvpython) only where ParaView is not installed; scripts/check-tests
  # counts a skip as a failure.
  add_test(NAME ParaView.ReaderMatchesTheCli
           COMMAND ${PROJECT_SOURCE_DIR}/scripts/pvpython --force-offscreen-rendering
                   ${PROJECT_SOURCE_DIR}/tests/paraview/reader_test.py)
  set_tests_properties(ParaView.ReaderMatchesTheCli PROPERTIES
    ENVIRONMENT "FUNCVOL_BUILD=${CMAKE_BINARY_DIR};FUNCVOL_CLI=$<TARGET_FILE:funcvol_cli>"
    SKIP_RETURN_CODE 69 TIMEOUT 600)
endif()
