add_library(lucent_pipelines STATIC RenderPipeline.cpp RenderOptions.cpp Clipping.cpp StoreySlab.cpp OpacityGroups.cpp
            Scene.cpp SceneAnalysis.cpp Export.cpp Animation.cpp PhotoBackground.cpp TiledPrint.cpp MemoryBudget.cpp
            OutOfCorePasses.cpp OutOfCoreRender.cpp OutOfCoreNormals.cpp SubsetShares.cpp SplatSpill.cpp DrawExchange.cpp
            NormalsFirst.cpp)
add_library(lucent::pipelines ALIAS lucent_pipelines)
lucent_module(lucent_pipelines pipelines)
target_link_libraries(lucent_pipelines PUBLIC lucent::spbr lucent::render_cpu lucent::io lucent::analysis lucent::figures
                      PRIVATE OpenMP::OpenMP_CXX fmt::fmt nlohmann_json::nlohmann_json lucent_warnings lucent_opt)
# The GPU back end of RenderCloud / MakeRenderer, where the GL renderer is built.
if(LUCENT_VIEWER)
  target_link_libraries(lucent_pipelines PRIVATE lucent::render_gpu)
  target_compile_definitions(lucent_pipelines PRIVATE LUCENT_HAVE_GL)
endif()
