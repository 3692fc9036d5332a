lucent_add_test(pipelines SOURCES RenderPipelineTest.cpp OpacityGroupsTest.cpp UpAndLightsTest.cpp ExportTest.cpp
                LIBS lucent::pipelines lucent::scene fmt::fmt)
