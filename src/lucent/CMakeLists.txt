# One static library per module. Each module's headers are reachable only through its own
# include folder (build/include/<module>/lucent/<module>, a link to src/lucent/<module>),
# which a target gets by linking the module: a header that reaches a module its target
# does not link fails to compile, so the layering below is enforced at compile time.
function(lucent_module target module)
  set(root ${CMAKE_BINARY_DIR}/include/${module})
  file(MAKE_DIRECTORY ${root}/lucent)
  if(NOT EXISTS ${root}/lucent/${module})
    file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR} ${root}/lucent/${module} SYMBOLIC)
  endif()
  target_include_directories(${target} PUBLIC ${root})
endfunction()

# The modules and who links whom:
#   core  <- io, index, camera, scene
#   analysis <- core, camera, shading: orientations, planes, up, named lights
#   shading <- core, camera
#   spbr       <- core, camera, shading, index: the SPBR model every renderer shares
#   render_cpu <- spbr; render_gpu <- spbr (GL)
#   figures <- core, camera, analysis, Cairo: map scale, world file, named views, scale bar
#   pipelines  <- everything above: whole jobs (render a cloud) for the CLI and viewer
#   viewer <- all, GLFW, ImGui
add_subdirectory(core)
add_subdirectory(camera)
add_subdirectory(shading)
add_subdirectory(io)
add_subdirectory(index)
add_subdirectory(scene)
add_subdirectory(analysis)
add_subdirectory(figures)
add_subdirectory(spbr)
add_subdirectory(render_cpu)
add_subdirectory(pipelines)
if(LUCENT_VIEWER)
  add_subdirectory(render_gpu)
  add_subdirectory(viewer)
endif()
