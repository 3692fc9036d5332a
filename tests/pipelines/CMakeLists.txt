lucent_add_test(pipelines SOURCES RenderPipelineTest.cpp OpacityGroupsTest.cpp ExportTest.cpp LIBS lucent::pipelines fmt::fmt)
