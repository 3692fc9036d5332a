# GPU tests carry the `gpu` label; they skip without a GL context, except under CI=true.
lucent_add_test(render_gpu
  SOURCES GlRendererTest.cpp PackedSplatsTest.cpp
  LIBS lucent::render_gpu lucent::render_cpu lucent::pipelines
  LABELS gpu)
