# The interactive viewer (issue #6), in two parts:
#  - funcvol_viewer_logic: what the viewer decides without a window (orbit, playback, adaptive
#    quality, scripts, histogram, the step on screen, the transfer function model); always built,
#    so its tests run on any machine;
#  - funcvol_viewer: GLFW + Dear ImGui + the GL renderer, linked into the CLI as `funcvol view`
#    when FUNCVOL_VIEWER is on. ImGui's GLFW and OpenGL3 backends are compiled from the sources
#    Debian's libimgui-dev ships (it packages them as examples, not as a library).
add_library(funcvol_viewer_logic STATIC
  orbit.cpp playback.cpp quality.cpp script.cpp histogram.cpp step_view.cpp tf_model.cpp)
target_include_directories(funcvol_viewer_logic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(funcvol_viewer_logic PRIVATE ${FUNCVOL_WARNINGS})
target_link_libraries(funcvol_viewer_logic PUBLIC funcvol)

if(FUNCVOL_VIEWER)
  # Not our code: built without our warning flags.
  add_library(funcvol_imgui_backends STATIC
    ${IMGUI_BACKEND_SOURCES}/imgui_impl_glfw.cpp ${IMGUI_BACKEND_SOURCES}/imgui_impl_opengl3.cpp)
  target_include_directories(funcvol_imgui_backends SYSTEM PUBLIC ${IMGUI_BACKEND_HEADERS})
  # Nor under UBSan (scripts/sanitize): the GL loader it embeds fills a function-pointer union
  # past the end of one of its members on purpose.
  target_compile_options(funcvol_imgui_backends PRIVATE -fno-sanitize=undefined)
  target_link_libraries(funcvol_imgui_backends PUBLIC PkgConfig::IMGUI PkgConfig::GLFW3
                        ${CMAKE_DL_LIBS})

  add_library(funcvol_viewer STATIC
    viewer.cpp viewer_script.cpp panels.cpp tf_editor.cpp window.cpp presenter.cpp refine.cpp)
  target_compile_options(funcvol_viewer PRIVATE ${FUNCVOL_WARNINGS})
  target_compile_definitions(funcvol_viewer PUBLIC FUNCVOL_HAVE_VIEWER=1)
  target_link_libraries(funcvol_viewer PUBLIC funcvol_viewer_logic funcvol_render_gl
                        PRIVATE funcvol_imgui_backends)
endif()
