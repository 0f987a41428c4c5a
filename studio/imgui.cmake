# The ImGui studio's third-party parts, from Debian 12 packages (nothing is downloaded):
# - libimgui-dev 1.86: headers in /usr/include/imgui and the static libimgui.a (the core:
#   imgui, imgui_draw, imgui_tables, imgui_widgets; pkg-config imgui -> -limgui, Requires stb).
#   The archive holds the backends too, but its OpenGL3 backend loads GL through its own gl3w
#   copy (dlopen("libGL.so.1") + glXGetProcAddress). We compile the backends' sources from the
#   package's examples instead, the OpenGL3 one against the project's GL prototypes
#   (GL/glcorearb.h + libOpenGL, as engine/renderer.cc does), so that the headless studio needs
#   only EGL, like the renderer. Objects listed in a target win over the archive's members.
# - libglfw3-dev 3.3: the optional window.
set(GOS_IMGUI_BACKEND_DIR /usr/share/doc/libimgui-dev/examples/backends
    CACHE PATH "Dear ImGui's backend sources (Debian: libimgui-dev's examples)")
set(GOS_IMGUI_OPENGL3_BACKEND ${GOS_IMGUI_BACKEND_DIR}/imgui_impl_opengl3.cpp)
set(GOS_IMGUI_GLFW_BACKEND ${GOS_IMGUI_BACKEND_DIR}/imgui_impl_glfw.cpp)
foreach(backend IN ITEMS ${GOS_IMGUI_OPENGL3_BACKEND} ${GOS_IMGUI_GLFW_BACKEND})
  if(NOT EXISTS ${backend})
    message(FATAL_ERROR
      "Dear ImGui backend source ${backend} is missing: install libimgui-dev "
      "(scripts/install-deps.sh), or point GOS_IMGUI_BACKEND_DIR at a folder holding "
      "imgui_impl_opengl3.cpp and imgui_impl_glfw.cpp")
  endif()
endforeach()

pkg_check_modules(IMGUI IMPORTED_TARGET imgui)
if(NOT IMGUI_FOUND)
  message(FATAL_ERROR "Dear ImGui not found (pkg-config imgui): install libimgui-dev "
                      "(scripts/install-deps.sh)")
endif()
find_path(GOS_IMGUI_BACKEND_HEADERS imgui_impl_opengl3.h imgui_impl_glfw.h
          HINTS ${IMGUI_INCLUDE_DIRS} PATH_SUFFIXES backends NO_CACHE)
if(NOT GOS_IMGUI_BACKEND_HEADERS)
  message(FATAL_ERROR "Dear ImGui's backend headers (imgui_impl_opengl3.h, imgui_impl_glfw.h) "
                      "are not under ${IMGUI_INCLUDE_DIRS}/backends: install libimgui-dev")
endif()

find_package(glfw3 3.3 QUIET)
if(TARGET glfw)
  set(GOS_GLFW_TARGET glfw)
else()
  pkg_check_modules(GLFW3 IMPORTED_TARGET glfw3)
  if(NOT GLFW3_FOUND)
    message(FATAL_ERROR "GLFW 3.3 not found (find_package(glfw3), pkg-config glfw3): install "
                        "libglfw3-dev (scripts/install-deps.sh)")
  endif()
  set(GOS_GLFW_TARGET PkgConfig::GLFW3)
endif()

target_sources(gos_studio PRIVATE ${GOS_IMGUI_OPENGL3_BACKEND} ${GOS_IMGUI_GLFW_BACKEND})
# The backends are third-party code: our warnings stay off them (gos_warnings is PRIVATE to
# gos_studio, so silence them here). The OpenGL3 backend's "custom loader" is
# GL/glcorearb.h with prototypes, force-included before its first line.
set_source_files_properties(${GOS_IMGUI_OPENGL3_BACKEND} ${GOS_IMGUI_GLFW_BACKEND}
  PROPERTIES COMPILE_OPTIONS "-w")
set_source_files_properties(${GOS_IMGUI_OPENGL3_BACKEND} PROPERTIES
  COMPILE_DEFINITIONS "IMGUI_IMPL_OPENGL_LOADER_CUSTOM;GL_GLEXT_PROTOTYPES"
  COMPILE_OPTIONS "-w;-include;GL/glcorearb.h")
target_include_directories(gos_studio SYSTEM PRIVATE ${IMGUI_INCLUDE_DIRS}
                                                     ${GOS_IMGUI_BACKEND_HEADERS})
target_link_libraries(gos_studio PRIVATE PkgConfig::IMGUI ${GOS_GLFW_TARGET} OpenGL::OpenGL
                                         OpenGL::EGL)
