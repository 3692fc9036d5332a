#pragma once
// The interface every SPBR back end offers (the CPU StochasticRenderer, the GL
// GlRenderer), so the viewer, headless rendering and the pipelines drive them alike:
// begin a frame, draw the next subsets (as many as a frame budget allows), resolve the
// average of the subsets drawn so far.
#include "lucent/core/Image.h"
#include "lucent/spbr/FrameSettings.h"

namespace lucent::spbr {

class ProgressiveRenderer {
public:
    virtual ~ProgressiveRenderer() = default;
    // Starts a new image (clears the accumulation).
    virtual void Begin(const FrameSettings& settings) = 0;
    // Draws subsets [first, first + count), clamped to the buffer's subsets, and adds
    // them in; returns once they are drawn.
    virtual void RenderSubsets(int first, int count) = 0;
    virtual int SubsetsDone() const = 0;
    virtual int SubsetBegin() const = 0;  // the subsets the buffer holds: [SubsetBegin, SubsetEnd)
    virtual int SubsetEnd() const = 0;
    // The average of the subsets drawn so far, into `image` (reusing its memory).
    virtual void Resolve(ImageRGB& image) const = 0;
    virtual const char* Name() const = 0;  // "cpu", "gpu"

    // Begin + every subset + Resolve.
    ImageRGB Render(const FrameSettings& settings) {
        Begin(settings);
        RenderSubsets(SubsetBegin(), SubsetEnd() - SubsetBegin());
        ImageRGB image;
        Resolve(image);
        return image;
    }
};

}  // namespace lucent::spbr
