lucent_add_test(pipelines SOURCES RenderPipelineTest.cpp LIBS lucent::pipelines fmt::fmt)
