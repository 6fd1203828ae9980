cmake_minimum_required(VERSION 3.25)
project(funcvol VERSION 0.9.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
# The Python module (python/) links the static module libraries into a shared object.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(FUNCVOL_BUILD_TESTS "Build the GoogleTest suite" ON)
option(FUNCVOL_BUILD_BENCH "Build the benchmarks in bench/" ON)
# MPI (Debian: libopenmpi-dev openmpi-bin) is for `mpirun -n P funcvol encode` only; on by default
# when found. Without it the binary builds and runs as one process (and says so under mpirun).
# We call the C API from C++ (MPI_CXX_SKIP_MPICXX: not the deprecated C++ bindings).
set(MPI_CXX_SKIP_MPICXX ON)
find_package(MPI QUIET COMPONENTS CXX)
option(FUNCVOL_MPI "Build funcvol encode with MPI (splits a series over ranks at its GOF groups)"
       ${MPI_CXX_FOUND})

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(PNG REQUIRED)
find_package(ZLIB REQUIRED)  # io/vtk_precheck decodes VTK's zlib blocks
find_package(VTK 9 REQUIRED COMPONENTS
  CommonCore CommonDataModel CommonExecutionModel FiltersCore IOXML IOXMLParser IOLegacy)
find_package(PkgConfig REQUIRED)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)
find_path(CERES_TINY_SOLVER_DIR ceres/tiny_solver.h REQUIRED)  # tests/fit: an independent LM
find_package(nanoflann QUIET)
find_path(NANOFLANN_INCLUDE_DIR nanoflann.hpp REQUIRED)

set(FUNCVOL_WARNINGS -Wall -Wextra -Wpedantic)
# Extra compile options for the thin programs over the library — the CLI and the test programs —
# after the build's own, so that they win. scripts/sanitize passes -O0: under ASan + UBSan those
# programs' template-heavy code (CLI11, JSON, gtest, VTK readers) is most of the compile time and
# little of the run time, while the library keeps -O1.
set(FUNCVOL_DRIVER_FLAGS "" CACHE STRING "extra compile options for the CLI and the test programs")

# The library: one static archive per module (a folder of src/funcvol), linked only along the
# arrows of docs/DESIGN.md ("Layers"), which this reads; scripts/check-layers (test Layers.*)
# checks every include against the same table. Each module sees the headers of itself and of the
# modules it links and no others: its headers are published through its own include tree
# (build/include/<module>/funcvol/<folder>/, links to the sources), so an include that runs up
# the layers does not compile. Only io/ sees VTK; only render/gl sees GL.
include(cmake/funcvol_modules.cmake)
funcvol_read_layers(${PROJECT_SOURCE_DIR}/docs/DESIGN.md)

# The OpenGL renderer (render/gl): headless EGL (Mesa's llvmpipe without a GPU). Without
# EGL/OpenGL the CLI builds and says so for --backend gl.
option(FUNCVOL_GL "Build the OpenGL renderer (EGL + OpenGL 4.5)" ON)
if(FUNCVOL_GL)
  find_package(OpenGL COMPONENTS OpenGL EGL)
  if(NOT OpenGL_OpenGL_FOUND OR NOT OpenGL_EGL_FOUND)
    message(WARNING "OpenGL/EGL not found: building without the GL renderer")
    set(FUNCVOL_GL OFF)
  endif()
endif()

# core/parallel.h holds the OpenMP loops inline: every module compiles with OpenMP.
funcvol_module(core PUBLIC OpenMP::OpenMP_CXX)
target_compile_definitions(funcvol_core PUBLIC FUNCVOL_VERSION="${PROJECT_VERSION}")
funcvol_module(data PRIVATE Eigen3::Eigen)
target_include_directories(funcvol_data SYSTEM PRIVATE ${NANOFLANN_INCLUDE_DIR})
funcvol_module(spatial)
funcvol_module(fit PUBLIC Eigen3::Eigen)  # fit/gaussian_cost.h holds Eigen types
funcvol_module(codec PRIVATE fmt::fmt PkgConfig::XXHASH)
funcvol_module(render PRIVATE fmt::fmt)
funcvol_module(render_cpu PRIVATE fmt::fmt)
if(FUNCVOL_GL)
  funcvol_module(render_gl PUBLIC OpenGL::OpenGL OpenGL::EGL)
  target_compile_definitions(funcvol_render_gl PUBLIC FUNCVOL_HAVE_GL=1)
endif()
funcvol_module(io
  PRIVATE nlohmann_json::nlohmann_json fmt::fmt PNG::PNG PkgConfig::XXHASH ZLIB::ZLIB
          VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel VTK::FiltersCore
          VTK::IOXML VTK::IOXMLParser VTK::IOLegacy)
funcvol_check_modules()

# Every module but the GL renderer, for the apps, tests, benchmarks and fuzz targets.
add_library(funcvol INTERFACE)
foreach(module ${FUNCVOL_MODULES})
  if(NOT module STREQUAL "render_gl")
    target_link_libraries(funcvol INTERFACE funcvol_${module})
  endif()
endforeach()

# The Python module `funcvol` (python/funcvol_module.cpp; Debian: pybind11-dev, python3-dev) for
# Debian's /usr/bin/python3, into build/python/ (PYTHONPATH=build/python). Without pybind11 the
# rest builds and says so.
option(FUNCVOL_PYTHON "Build the Python module (pybind11)" ON)
if(FUNCVOL_PYTHON)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the Python the module is built for")
  find_package(Python COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG QUIET)
  if(NOT Python_FOUND OR NOT pybind11_FOUND)
    message(WARNING "pybind11 or the Python headers not found: building without the Python module")
    set(FUNCVOL_PYTHON OFF)
  else()
    # NO_EXTRAS: no link-time optimisation (minutes of serial LTRANS on CI for nothing measurable).
    pybind11_add_module(funcvol_python MODULE NO_EXTRAS python/funcvol_module.cpp)
    set_target_properties(funcvol_python PROPERTIES OUTPUT_NAME funcvol
                          LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
    target_link_libraries(funcvol_python PRIVATE funcvol)
    configure_file(python/funcvol.pyi ${CMAKE_BINARY_DIR}/python/funcvol.pyi COPYONLY)
  endif()
endif()

# The interactive viewer (apps/viewer): GLFW and Dear ImGui (Debian: libglfw3-dev, libimgui-dev)
# over the GL renderer. Without them the CLI builds and `funcvol view` says it has no viewer.
option(FUNCVOL_VIEWER "Build the interactive viewer, funcvol view (GLFW + Dear ImGui)" ON)
if(FUNCVOL_VIEWER)
  pkg_check_modules(GLFW3 IMPORTED_TARGET glfw3)
  pkg_check_modules(IMGUI IMPORTED_TARGET imgui)
  find_path(IMGUI_BACKEND_SOURCES imgui_impl_glfw.cpp
            PATHS /usr/share/doc/libimgui-dev/examples/backends NO_DEFAULT_PATH)
  find_path(IMGUI_BACKEND_HEADERS imgui_impl_glfw.h PATH_SUFFIXES imgui/backends)
  if(NOT FUNCVOL_GL OR NOT GLFW3_FOUND OR NOT IMGUI_FOUND OR NOT IMGUI_BACKEND_SOURCES
     OR NOT IMGUI_BACKEND_HEADERS)
    message(WARNING "GLFW, Dear ImGui (with its backend sources) or the GL renderer not found: "
                    "building without the viewer")
    set(FUNCVOL_VIEWER OFF)
  endif()
endif()
add_subdirectory(apps/viewer)

# What `render`, `view` and bench/bench_render share: a picture's options on a command line and
# the renderer chosen by name.
add_library(funcvol_cli_render STATIC apps/funcvol/render_setup.cpp apps/funcvol/render_backend.cpp)
target_include_directories(funcvol_cli_render PUBLIC apps/funcvol)
target_compile_options(funcvol_cli_render PRIVATE ${FUNCVOL_WARNINGS} ${FUNCVOL_DRIVER_FLAGS})
target_link_libraries(funcvol_cli_render PUBLIC funcvol CLI11::CLI11 PRIVATE fmt::fmt)
if(FUNCVOL_GL)
  target_link_libraries(funcvol_cli_render PRIVATE funcvol_render_gl)
endif()

file(GLOB FUNCVOL_CLI_SOURCES CONFIGURE_DEPENDS apps/funcvol/*.cpp)
list(REMOVE_ITEM FUNCVOL_CLI_SOURCES ${PROJECT_SOURCE_DIR}/apps/funcvol/render_setup.cpp
     ${PROJECT_SOURCE_DIR}/apps/funcvol/render_backend.cpp)
add_executable(funcvol_cli ${FUNCVOL_CLI_SOURCES})
set_target_properties(funcvol_cli PROPERTIES OUTPUT_NAME funcvol)
target_compile_options(funcvol_cli PRIVATE ${FUNCVOL_WARNINGS} ${FUNCVOL_DRIVER_FLAGS})
target_link_libraries(funcvol_cli PRIVATE funcvol funcvol_cli_render CLI11::CLI11 fmt::fmt
                      nlohmann_json::nlohmann_json)
if(FUNCVOL_GL)
  target_link_libraries(funcvol_cli PRIVATE funcvol_render_gl)
endif()
if(FUNCVOL_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  # Only apps/funcvol/mpi_job.cpp includes <mpi.h>.
  target_link_libraries(funcvol_cli PRIVATE MPI::MPI_CXX)
  target_compile_definitions(funcvol_cli PRIVATE FUNCVOL_HAVE_MPI=1 OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
  message(STATUS "funcvol: MPI on (${MPIEXEC_EXECUTABLE})")
else()
  message(STATUS "funcvol: MPI off")
endif()
if(FUNCVOL_VIEWER)
  target_link_libraries(funcvol_cli PRIVATE funcvol_viewer)
endif()

if(FUNCVOL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FUNCVOL_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# libFuzzer targets for the untrusted-input parsers (clang only; scripts/fuzz builds and runs them).
option(FUNCVOL_FUZZ "Build the libFuzzer targets in fuzz/ (clang only)" OFF)
if(FUNCVOL_FUZZ)
  add_subdirectory(fuzz)
endif()
