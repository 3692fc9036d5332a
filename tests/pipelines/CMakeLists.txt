lucent_add_test(pipelines SOURCES RenderPipelineTest.cpp ExportTest.cpp LIBS lucent::pipelines fmt::fmt)
