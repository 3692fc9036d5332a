#include "lucent/render_gpu/GlRenderer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <epoxy/gl.h>

#include "lucent/camera/Camera.h"
#include "lucent/core/Check.h"
#include "lucent/spbr/SplatRules.h"
#include "lucent/render_gpu/shaders/SplatShaders.h"

namespace lucent::render_gpu {
namespace {

// Attribute locations and texture units, named once for the shaders and the code.
constexpr GLuint kPositionAttribute = 0, kNormalAttribute = 1, kColourAttribute = 2, kDrawKeyAttribute = 3;
constexpr GLint kChunkTextureUnit = 0, kAccumulationTextureUnit = 0;

// A shader's or program's info log on one line (errors are one line).
template <class GetLog>
std::string InfoLogLine(GLuint object, GetLog getLog) {
    char log[2048] = {};
    getLog(object, sizeof log, nullptr, log);
    std::string text(log);
    std::replace(text.begin(), text.end(), '\n', ' ');
    return text;
}

Result<GLuint> CompileShader(GLenum type, const char* source, const char* name) {
    const GLuint shader = glCreateShader(type);
    glShaderSource(shader, 1, &source, nullptr);
    glCompileShader(shader);
    GLint ok = 0;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        const std::string log = InfoLogLine(shader, glGetShaderInfoLog);
        glDeleteShader(shader);
        return Fail(std::string("gl: ") + name + " shader does not compile: " + log);
    }
    return shader;
}

Result<GLuint> LinkProgram(const char* vertex, const char* fragment, const char* name) {
    auto vs = CompileShader(GL_VERTEX_SHADER, vertex, name);
    LUCENT_TRY(vs);
    auto fs = CompileShader(GL_FRAGMENT_SHADER, fragment, name);
    if (!fs) {
        glDeleteShader(*vs);
        return Fail(fs.error());
    }
    const GLuint program = glCreateProgram();
    glAttachShader(program, *vs);
    glAttachShader(program, *fs);
    glLinkProgram(program);
    glDeleteShader(*vs);
    glDeleteShader(*fs);
    GLint ok = 0;
    glGetProgramiv(program, GL_LINK_STATUS, &ok);
    if (!ok) {
        const std::string log = InfoLogLine(program, glGetProgramInfoLog);
        glDeleteProgram(program);
        return Fail(std::string("gl: ") + name + " program does not link: " + log);
    }
    return program;
}

GLint Uniform(GLuint program, const char* name) { return glGetUniformLocation(program, name); }
void SetVec3(GLuint program, const char* name, const Eigen::Vector3f& v) {
    glUniform3f(Uniform(program, name), v.x(), v.y(), v.z());
}

}  // namespace

Result<std::unique_ptr<GlRenderer>> GlRenderer::Create(const spbr::SplatBuffer& buffer) {
    if (epoxy_gl_version() < 33)
        return Fail("gl: OpenGL 3.3 is needed, the context has " + std::to_string(epoxy_gl_version() / 10) + "." +
                    std::to_string(epoxy_gl_version() % 10));
    LUCENT_CHECK(buffer.splats.size() < std::size_t(std::numeric_limits<GLint>::max()));
    while (glGetError() != GL_NO_ERROR) {}  // earlier errors of the context are not ours
    std::unique_ptr<GlRenderer> r(new GlRenderer);
    auto splat = LinkProgram(shaders::kSplatVertex, shaders::kSplatFragment, "splat");
    LUCENT_TRY(splat);
    r->splatProgram_ = *splat;
    auto resolve = LinkProgram(shaders::kResolveVertex, shaders::kResolveFragment, "resolve");
    LUCENT_TRY(resolve);
    r->resolveProgram_ = *resolve;

    r->ranges_.origin = buffer.origin;
    r->ranges_.repeat = buffer.repeat;
    r->ranges_.subsetBegin = buffer.subsetBegin, r->ranges_.subsetEnd = buffer.subsetEnd;
    r->ranges_.hasNormals = buffer.hasNormals;
    r->ranges_.groups = buffer.groups;

    const PackedSplats packed = PackSplats(buffer);
    r->boundsMin_ = packed.boundsMin, r->boundsMax_ = packed.boundsMax;
    r->pointBytes_ = packed.MemoryBytes();

    glGenVertexArrays(1, &r->vao_);
    glBindVertexArray(r->vao_);
    glGenBuffers(1, &r->vbo_);
    glBindBuffer(GL_ARRAY_BUFFER, r->vbo_);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(packed.splats.size() * sizeof(PackedSplat)),
                 packed.splats.empty() ? nullptr : packed.splats.data(), GL_STATIC_DRAW);
    const auto stride = GLsizei(sizeof(PackedSplat));
    glEnableVertexAttribArray(kPositionAttribute);
    glVertexAttribIPointer(kPositionAttribute, 4, GL_UNSIGNED_SHORT, stride,
                           reinterpret_cast<const void*>(offsetof(PackedSplat, position)));
    glEnableVertexAttribArray(kNormalAttribute);
    glVertexAttribPointer(kNormalAttribute, 2, GL_SHORT, GL_TRUE, stride,
                          reinterpret_cast<const void*>(offsetof(PackedSplat, octNormal)));
    glEnableVertexAttribArray(kColourAttribute);
    glVertexAttribPointer(kColourAttribute, 4, GL_UNSIGNED_BYTE, GL_TRUE, stride,
                          reinterpret_cast<const void*>(offsetof(PackedSplat, rgba)));
    glGenBuffers(1, &r->keyVbo_);
    glBindBuffer(GL_ARRAY_BUFFER, r->keyVbo_);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(packed.drawKeys.size() * sizeof(std::uint32_t)),
                 packed.drawKeys.empty() ? nullptr : packed.drawKeys.data(), GL_STATIC_DRAW);
    glEnableVertexAttribArray(kDrawKeyAttribute);
    glVertexAttribIPointer(kDrawKeyAttribute, 1, GL_UNSIGNED_INT, GLsizei(sizeof(std::uint32_t)), nullptr);
    glBindVertexArray(0);

    // The chunk boxes as a buffer texture: 2 RGBA32F texels per chunk.
    glGenBuffers(1, &r->chunkBuffer_);
    glBindBuffer(GL_TEXTURE_BUFFER, r->chunkBuffer_);
    const std::size_t chunkBytes = std::max<std::size_t>(packed.chunks.size(), 1) * sizeof(ChunkBox);
    std::vector<ChunkBox> chunks = packed.chunks;
    if (chunks.empty()) chunks.push_back({});
    glBufferData(GL_TEXTURE_BUFFER, GLsizeiptr(chunkBytes), chunks.data(), GL_STATIC_DRAW);
    glGenTextures(1, &r->chunkTexture_);
    glBindTexture(GL_TEXTURE_BUFFER, r->chunkTexture_);
    glTexBuffer(GL_TEXTURE_BUFFER, GL_RGBA32F, r->chunkBuffer_);
    glBindTexture(GL_TEXTURE_BUFFER, 0);
    glBindBuffer(GL_TEXTURE_BUFFER, 0);

    glGenVertexArrays(1, &r->emptyVao_);
    glGenFramebuffers(1, &r->fbo_);
    if (const GLenum e = glGetError(); e != GL_NO_ERROR)
        return Fail("gl: uploading " + std::to_string(packed.splats.size()) + " points failed (GL error " +
                    std::to_string(e) + ", out of GPU memory?)");
    return r;
}

GlRenderer::~GlRenderer() {
    glDeleteProgram(splatProgram_);
    glDeleteProgram(resolveProgram_);
    glDeleteVertexArrays(1, &vao_);
    glDeleteVertexArrays(1, &emptyVao_);
    glDeleteBuffers(1, &vbo_);
    glDeleteBuffers(1, &keyVbo_);
    glDeleteBuffers(1, &chunkBuffer_);
    glDeleteTextures(1, &chunkTexture_);
    glDeleteFramebuffers(1, &fbo_);
    glDeleteTextures(1, &accumulation_);
    glDeleteRenderbuffers(1, &depthStencil_);
}

std::size_t GlRenderer::TargetBytes() const { return std::size_t(targetWidth_) * std::size_t(targetHeight_) * 24; }

void GlRenderer::Begin(const spbr::FrameSettings& settings) {
    settings_ = settings;
    const int w = settings.camera.width, h = settings.camera.height;
    if (w != targetWidth_ || h != targetHeight_) {
        glDeleteTextures(1, &accumulation_);
        glDeleteRenderbuffers(1, &depthStencil_);
        glGenTextures(1, &accumulation_);
        glBindTexture(GL_TEXTURE_2D, accumulation_);
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, w, h, 0, GL_RGBA, GL_FLOAT, nullptr);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
        glBindTexture(GL_TEXTURE_2D, 0);
        glGenRenderbuffers(1, &depthStencil_);
        glBindRenderbuffer(GL_RENDERBUFFER, depthStencil_);
        glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH32F_STENCIL8, w, h);
        glBindRenderbuffer(GL_RENDERBUFFER, 0);
        glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
        glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, accumulation_, 0);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, depthStencil_);
        LUCENT_CHECK(glCheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE);
        targetWidth_ = w, targetHeight_ = h;
    }
    glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
    glDisable(GL_SCISSOR_TEST);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glDepthMask(GL_TRUE);
    glStencilMask(0xFF);
    glClearColor(0, 0, 0, 0);
    glClearDepth(1.0);
    glClearStencil(0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    subsetsDone_ = 0;
    slabsUsed_ = 0;
}

void GlRenderer::SetFrameUniforms() {
    const GLuint p = splatProgram_;
    // The same constants the CPU rasterizer draws with.
    const spbr::SplatConstants c = spbr::MakeSplatConstants(ranges_, settings_);
    const camera::PixelProjection& pr = c.proj;
    SetVec3(p, "uEye", pr.eye);
    SetVec3(p, "uRight", pr.right);
    SetVec3(p, "uUp", pr.up);
    SetVec3(p, "uForward", pr.forward);
    glUniform1i(Uniform(p, "uOrthographic"), pr.orthographic ? 1 : 0);
    glUniform1f(Uniform(p, "uFocalPx"), pr.focalPx);
    glUniform1f(Uniform(p, "uPxPerWorld"), pr.pxPerWorld);
    glUniform2f(Uniform(p, "uCentrePx"), pr.cx, pr.cy);
    glUniform2f(Uniform(p, "uViewportPx"), float(c.width), float(c.height));
    glUniform1f(Uniform(p, "uSideScale"), c.sideScale);
    glUniform1f(Uniform(p, "uNearDepth"), c.nearDepth);
    // The depths the cloud's box spans along the view, mapped into each slab.
    float dMin = std::numeric_limits<float>::infinity(), dMax = -dMin;
    for (int i = 0; i < 8; ++i) {
        const Eigen::Vector3f corner(i & 1 ? boundsMax_.x() : boundsMin_.x(), i & 2 ? boundsMax_.y() : boundsMin_.y(),
                                     i & 4 ? boundsMax_.z() : boundsMin_.z());
        const float d = (corner - pr.eye).dot(pr.forward);
        dMin = std::min(dMin, d), dMax = std::max(dMax, d);
    }
    if (!pr.orthographic) dMin = std::max(dMin, c.nearDepth);
    if (!(dMax > dMin)) dMax = dMin + 1.f;
    glUniform1f(Uniform(p, "uDepthMin"), dMin);
    glUniform1f(Uniform(p, "uDepthMax"), dMax);
    glUniform1f(Uniform(p, "uSlabs"), float(kDepthSlabs));
    glUniform1i(Uniform(p, "uMaxSplat"), c.maxSplat);
    glUniform1i(Uniform(p, "uShade"), c.shade ? 1 : 0);
    SetVec3(p, "uLight", c.light);
    SetVec3(p, "uBackground", c.background);
    glUniform1f(Uniform(p, "uKd"), c.kd);
    glUniform1f(Uniform(p, "uKa"), c.ka);
    glUniform1i(Uniform(p, "uChunkShift"), kChunkShift);
    glUniform1i(Uniform(p, "uChunks"), kChunkTextureUnit);
}

void GlRenderer::DrawSubset(int subset) {
    firsts_.clear(), counts_.clear();
    ranges_.ForEachRangeOfSubset(subset, [&](std::size_t b, std::size_t e) {
        if (e > b) firsts_.push_back(GLint(b)), counts_.push_back(GLsizei(e - b));
    });
    if (firsts_.empty()) return;
    if (slabsUsed_ == kDepthSlabs) {  // every slab taken: start over with a cleared depth
        glDepthMask(GL_TRUE);
        glStencilMask(0xFF);
        glClear(GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
        slabsUsed_ = 0;
    }
    glUniform1ui(Uniform(splatProgram_, "uSubsetKey"), spbr::SplatSizeDraw(settings_.seed, subset).SubsetKey());
    glUniform1f(Uniform(splatProgram_, "uSlab"), float(slabsUsed_));
    const auto drawCount = GLsizei(firsts_.size());
    // Pass 1: this subset's nearest depth per pixel.
    glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    glDepthMask(GL_TRUE);
    glDepthFunc(GL_LESS);
    glDisable(GL_STENCIL_TEST);
    glDisable(GL_BLEND);
    glMultiDrawArrays(GL_POINTS, firsts_.data(), counts_.data(), drawCount);
    // Pass 2: the fragments at that depth add their colour, one per pixel (stencil).
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glDepthMask(GL_FALSE);
    glDepthFunc(GL_EQUAL);
    glEnable(GL_STENCIL_TEST);
    glStencilMask(0xFF);
    glStencilFunc(GL_NOTEQUAL, slabsUsed_ + 1, 0xFF);
    glStencilOp(GL_KEEP, GL_KEEP, GL_REPLACE);
    glEnable(GL_BLEND);
    glBlendFunc(GL_ONE, GL_ONE);
    glMultiDrawArrays(GL_POINTS, firsts_.data(), counts_.data(), drawCount);
    ++slabsUsed_;
}

void GlRenderer::RenderSubsets(int first, int count) {
    first = std::max(first, ranges_.subsetBegin);
    const int last = std::min(first + count, ranges_.subsetEnd);
    if (last <= first) return;
    glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
    glViewport(0, 0, targetWidth_, targetHeight_);
    glEnable(GL_DEPTH_TEST);
    glEnable(GL_PROGRAM_POINT_SIZE);
    glUseProgram(splatProgram_);
    glActiveTexture(GL_TEXTURE0 + kChunkTextureUnit);
    glBindTexture(GL_TEXTURE_BUFFER, chunkTexture_);
    SetFrameUniforms();
    glBindVertexArray(vao_);
    for (int j = first; j < last; ++j) DrawSubset(j);
    glBindVertexArray(0);
    glDisable(GL_STENCIL_TEST);
    glDisable(GL_BLEND);
    glDisable(GL_DEPTH_TEST);
    glDepthMask(GL_TRUE);
    glDepthFunc(GL_LESS);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    subsetsDone_ += last - first;
}

ImageRGB GlRenderer::Resolve() const {
    ImageRGB image;
    Resolve(image);
    return image;
}

void GlRenderer::Resolve(ImageRGB& image) const {
    const int w = targetWidth_, h = targetHeight_;
    if (image.width != w || image.height != h) image = ImageRGB(w, h);
    std::vector<float> sums(std::size_t(w) * std::size_t(h) * 4);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glReadPixels(0, 0, w, h, GL_RGBA, GL_FLOAT, sums.data());
    glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
    const Eigen::Vector3f bg = settings_.shading.background;
    const std::size_t pixels = std::size_t(w) * std::size_t(h);
    for (std::size_t px = 0; px < pixels; ++px) {  // framebuffer row 0 is the image's top row
        const float* s = &sums[px * 4];
        for (int ch = 0; ch < 3; ++ch)
            image.rgb[px * 3 + std::size_t(ch)] = spbr::ResolveChannel(s[ch], s[3], subsetsDone_, bg[ch]);
    }
}

void GlRenderer::DrawResolved(int x, int y, int viewportWidth, int viewportHeight) const {
    glViewport(0, 0, viewportWidth, viewportHeight);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_BLEND);
    glUseProgram(resolveProgram_);
    glActiveTexture(GL_TEXTURE0 + kAccumulationTextureUnit);
    glBindTexture(GL_TEXTURE_2D, accumulation_);
    glUniform1i(Uniform(resolveProgram_, "uAccumulation"), kAccumulationTextureUnit);
    SetVec3(resolveProgram_, "uBackground", settings_.shading.background);
    glUniform1f(Uniform(resolveProgram_, "uSubsets"), float(subsetsDone_));
    glUniform2i(Uniform(resolveProgram_, "uOffsetPx"), x, y);
    glBindVertexArray(emptyVao_);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glBindVertexArray(0);
    glBindTexture(GL_TEXTURE_2D, 0);
    glUseProgram(0);
}

void GlRenderer::Finish() const { glFinish(); }

}  // namespace lucent::render_gpu
