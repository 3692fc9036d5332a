#pragma once
// H.264 video files (MP4) written by Debian's `ffmpeg` program: frames go to it down a
// pipe as raw 8-bit RGB (each linear value mapped as WritePng maps it), odd sizes padded
// to even with black (H.264's 4:2:0 needs even sides). Atomic like every output: ffmpeg
// writes a temporary file in the target's folder, renamed over the target by Finish();
// a writer destroyed unfinished removes it.
#include <filesystem>
#include <memory>

#include "lucent/core/Image.h"
#include "lucent/core/Result.h"

namespace lucent::io {

class VideoWriter {
public:
    // Fails (naming the file) when ffmpeg cannot be started; `fps` frames per second.
    static Result<VideoWriter> Open(const std::filesystem::path& target, int width, int height, double fps);

    VideoWriter(VideoWriter&&) noexcept;
    VideoWriter& operator=(VideoWriter&&) noexcept;
    ~VideoWriter();

    Result<void> Write(const ImageRGB& frame);  // width x height, as opened
    // Ends the stream, waits for ffmpeg and renames its output over the target.
    Result<void> Finish();

private:
    struct Process;
    explicit VideoWriter(std::unique_ptr<Process> process);
    std::unique_ptr<Process> process_;
};

// Whether `path` names a video (.mp4, .mkv, .mov) rather than numbered images.
bool IsVideoPath(const std::filesystem::path& path);

}  // namespace lucent::io
