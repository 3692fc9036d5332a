# One static library per module; a dependency that breaks the layering is a link error.
#   core  <- io, index, camera, scene
#   shading <- core, camera
#   spbr       <- core, camera, shading, index: the SPBR model every renderer shares
#   render_cpu <- spbr; render_gpu <- spbr (GL)
#   pipelines  <- everything above: whole jobs (render a cloud) for the CLI and viewer
#   viewer <- all, GLFW, ImGui
add_subdirectory(core)
add_subdirectory(camera)
add_subdirectory(shading)
add_subdirectory(io)
add_subdirectory(index)
add_subdirectory(scene)
add_subdirectory(spbr)
add_subdirectory(render_cpu)
add_subdirectory(pipelines)
if(LUCENT_VIEWER)
  add_subdirectory(render_gpu)
  add_subdirectory(viewer)
endif()
