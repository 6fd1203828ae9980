file(GLOB FUNCVOL_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${FUNCVOL_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_compile_options(${name} PRIVATE ${FUNCVOL_WARNINGS})
  target_link_libraries(${name} PRIVATE funcvol fmt::fmt)
endforeach()
# Table 3: the options of `funcvol render` (apps/funcvol/render_setup.h) and both renderers.
target_link_libraries(bench_render PRIVATE funcvol_cli_render CLI11::CLI11)
# Format 3's function stream against zstd on the same symbols (libzstd, for the comparison only).
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
target_link_libraries(bench_frame_coding PRIVATE PkgConfig::ZSTD)
