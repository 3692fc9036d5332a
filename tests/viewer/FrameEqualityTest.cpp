// The viewer restarts the progressive image when the frame changes (FrameSettings ==):
// every field, nested ones too, must count.
#include <functional>
#include <vector>

#include <gtest/gtest.h>

#include "lucent/spbr/FrameSettings.h"

namespace lucent::spbr {
namespace {

TEST(FrameSettings, ChangingAnySingleFieldMakesThemUnequal) {
    const FrameSettings base;
    EXPECT_EQ(base, FrameSettings{});
    const std::vector<std::function<void(FrameSettings&)>> changes = {
        [](FrameSettings& f) { f.camera.eye.x() += 1; },
        [](FrameSettings& f) { f.camera.eye.z() += 1; },
        [](FrameSettings& f) { f.camera.lookAt.y() += 1; },
        [](FrameSettings& f) { f.camera.up = {0, 1, 0}; },
        [](FrameSettings& f) { f.camera.fovYDegrees = 30; },
        [](FrameSettings& f) { f.camera.orthographic = true; },
        [](FrameSettings& f) { f.camera.orthoHeight = 2; },
        [](FrameSettings& f) { f.camera.width = 640; },
        [](FrameSettings& f) { f.camera.height = 480; },
        [](FrameSettings& f) { f.shading.kd = 0.5f; },
        [](FrameSettings& f) { f.shading.ka = 0.1f; },
        [](FrameSettings& f) { f.shading.background = {1, 1, 1}; },
        [](FrameSettings& f) { f.shading.lightWorld = {0, 1, 0}; },
        [](FrameSettings& f) { f.shading.enabled = false; },
        [](FrameSettings& f) { f.crossSection = 0.25; },
        [](FrameSettings& f) { f.seed = 7; },
        [](FrameSettings& f) { f.threads = 3; },
        [](FrameSettings& f) { f.maxSplatPx = 16; },
    };
    for (std::size_t i = 0; i < changes.size(); ++i) {
        FrameSettings changed = base;
        changes[i](changed);
        EXPECT_FALSE(changed == base) << "change " << i;
        EXPECT_NE(changed, base) << "change " << i;
    }
}

}  // namespace
}  // namespace lucent::spbr
