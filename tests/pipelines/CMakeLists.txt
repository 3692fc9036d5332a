lucent_add_test(pipelines SOURCES RenderPipelineTest.cpp OpacityGroupsTest.cpp UpAndLightsTest.cpp RenderDefaultsTest.cpp
                SceneTest.cpp RealScansTest.cpp ExportTest.cpp ClippingTest.cpp EdgeHighlightTest.cpp PhotoBackgroundTest.cpp
                TiledPrintTest.cpp SubsetSharesTest.cpp OutOfCoreRenderTest.cpp OutOfCorePassesTest.cpp LIBS lucent::pipelines lucent::scene fmt::fmt)
