#pragma once
// The GPU SPBR renderer (OpenGL 3.3 core): the SPBR model (lucent/spbr) drawn on the
// GPU, progressive in the same way (Begin / RenderSubsets / Resolve).
//
// Each subset's ranges of the vertex buffer are drawn as GL_POINTS of side k, opaquely
// with their own depth test, and the subset image is added into an RGBA32F target (rgb:
// sum of shaded colours, a: number of subsets covering the pixel).
//
// No full-screen pass per subset: a subset is drawn twice, first depth only, then with
// depth test EQUAL and additive blending, so only its nearest point per pixel adds. A
// stencil reference per subset lets only the first of equal-depth fragments add. The
// depth buffer (32-bit float) is cleared once per kDepthSlabs subsets, not per subset:
// consecutive subsets use disjoint depth slabs, each later one nearer than the last, so
// a subset never competes with the depths an earlier one left behind.
//
// Needs a current GL 3.3 core context on the calling thread for its whole lifetime; not
// thread-safe. GPU memory: PackedSplats (20 bytes per point) + 20 bytes per pixel.
#include <cstdint>
#include <memory>
#include <vector>

#include "lucent/core/Image.h"
#include "lucent/core/Result.h"
#include "lucent/spbr/FrameSettings.h"
#include "lucent/spbr/ProgressiveRenderer.h"
#include "lucent/spbr/SplatBuffer.h"
#include "lucent/render_gpu/PackedSplats.h"

namespace lucent::render_gpu {

inline constexpr int kDepthSlabs = 8;

class GlRenderer final : public spbr::ProgressiveRenderer {
public:
    // Packs and uploads the buffer (which may be freed afterwards). Fails if the context
    // lacks GL 3.3 or a shader does not compile.
    static Result<std::unique_ptr<GlRenderer>> Create(const spbr::SplatBuffer& buffer);
    ~GlRenderer() override;
    GlRenderer(const GlRenderer&) = delete;
    GlRenderer& operator=(const GlRenderer&) = delete;

    // Starts a new image (resizes the targets to the camera, clears the accumulation).
    void Begin(const spbr::FrameSettings& settings) override;
    // Draws subsets [first, first + count) (clamped to L_R) and adds them in.
    void RenderSubsets(int first, int count) override;
    int SubsetsDone() const override { return subsetsDone_; }
    int SubsetBegin() const override { return ranges_.subsetBegin; }
    int SubsetEnd() const override { return ranges_.subsetEnd; }
    const char* Name() const override { return "gpu"; }
    // Reads the average of the subsets so far back to the CPU (waits for the GPU).
    ImageRGB Resolve() const;
    void Resolve(ImageRGB& image) const override;
    // Draws the average into the currently bound framebuffer, the image's lower-left
    // corner at (x, y) of that framebuffer's viewport (for the viewer).
    void DrawResolved(int x, int y, int viewportWidth, int viewportHeight) const;
    void Finish() const;  // waits until the GPU is done (for timing)

    std::size_t PointBytes() const { return pointBytes_; }
    std::size_t TargetBytes() const;

private:
    GlRenderer() = default;
    void DrawSubset(int subset);
    void SetFrameUniforms();

    spbr::SplatBuffer ranges_;  // groups and repeat only: which ranges each subset draws
    Eigen::Vector3f boundsMin_{0, 0, 0}, boundsMax_{0, 0, 0};
    std::size_t pointBytes_ = 0;
    spbr::FrameSettings settings_;
    int subsetsDone_ = 0;
    int slabsUsed_ = 0;  // subsets drawn since the depth buffer was last cleared

    unsigned splatProgram_ = 0, resolveProgram_ = 0;
    unsigned vao_ = 0, vbo_ = 0, keyVbo_ = 0, chunkBuffer_ = 0, chunkTexture_ = 0, emptyVao_ = 0;
    unsigned fbo_ = 0, accumulation_ = 0, depthStencil_ = 0;
    int targetWidth_ = 0, targetHeight_ = 0;
    std::vector<int> firsts_;  // scratch for glMultiDrawArrays
    std::vector<int> counts_;
};

}  // namespace lucent::render_gpu
