#include "lucent/io/VideoFile.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/core.h>

extern char** environ;

namespace lucent::io {

struct VideoWriter::Process {
    std::filesystem::path target, temporary, log;
    int width = 0, height = 0;
    pid_t pid = -1;
    int pipe = -1;  // ffmpeg's stdin
    std::vector<unsigned char> row;

    // ffmpeg's last line of complaint, for the error message.
    std::string LastLogLine() const {
        std::ifstream in(log);
        std::string line, last;
        while (std::getline(in, line))
            if (!line.empty()) last = line;
        return last.empty() ? std::string("no message") : last;
    }
    int Wait() {
        if (pipe >= 0) ::close(pipe), pipe = -1;
        int status = 0;
        if (pid > 0) {
            while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
            }
            pid = -1;
        }
        return status;
    }
    void Abandon() {
        if (pid > 0) ::kill(pid, SIGTERM);
        Wait();
        std::error_code ec;
        std::filesystem::remove(temporary, ec);
        std::filesystem::remove(log, ec);
    }
};

bool IsVideoPath(const std::filesystem::path& path) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return ext == ".mp4" || ext == ".mkv" || ext == ".mov";
}

VideoWriter::VideoWriter(std::unique_ptr<Process> process) : process_(std::move(process)) {}
VideoWriter::VideoWriter(VideoWriter&&) noexcept = default;
VideoWriter& VideoWriter::operator=(VideoWriter&& other) noexcept {
    if (this != &other) {
        if (process_) process_->Abandon();
        process_ = std::move(other.process_);
    }
    return *this;
}
VideoWriter::~VideoWriter() {
    if (process_) process_->Abandon();
}

Result<VideoWriter> VideoWriter::Open(const std::filesystem::path& target, int width, int height, double fps) {
    if (width < 1 || height < 1) return Fail(fmt::format("{}: a video needs a positive size", target.string()));
    if (!(fps > 0 && fps <= 1000)) return Fail(fmt::format("fps: must lie in (0, 1000], got {}", fps));
    auto p = std::make_unique<Process>();
    p->target = target;
    p->width = width, p->height = height;
    const std::filesystem::path folder = target.has_parent_path() ? target.parent_path() : ".";
    const std::string stem = fmt::format(".{}.{}.tmp", target.filename().string(), ::getpid());
    p->temporary = folder / (stem + target.extension().string());
    p->log = folder / (stem + ".log");

    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) return Fail(fmt::format("{}: cannot make a pipe: {}", target.string(), std::strerror(errno)));
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, fds[0], STDIN_FILENO);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, p->log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const std::string size = fmt::format("{}x{}", width, height), rate = fmt::format("{}", fps);
    const std::string output = p->temporary.string();
    // yuv420p plays everywhere; CRF 12 keeps SPBR's fine grain (about 41 dB PSNR on a small
    // noisy test render, where 4:2:0 chroma alone caps it near 42 dB).
    std::vector<std::string> args = {"ffmpeg", "-hide_banner", "-loglevel", "error", "-nostdin", "-y",
                                     "-f", "rawvideo", "-pix_fmt", "rgb24", "-s", size, "-framerate", rate,
                                     "-i", "pipe:0", "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264",
                                     "-preset", "medium", "-crf", "12", "-pix_fmt", "yuv420p",
                                     "-movflags", "+faststart", output};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    const int spawned = ::posix_spawnp(&p->pid, "ffmpeg", &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    ::close(fds[0]);
    if (spawned != 0) {
        ::close(fds[1]);
        p->pid = -1;
        std::error_code ec;
        std::filesystem::remove(p->log, ec);
        return Fail(fmt::format("{}: cannot start ffmpeg ({}): install Debian's ffmpeg, or write numbered PNG "
                                "frames with -o frame_%04d.png",
                                target.string(), std::strerror(spawned)));
    }
    p->pipe = fds[1];
    std::signal(SIGPIPE, SIG_IGN);  // ffmpeg gone: write() says EPIPE, which Write reports
    return VideoWriter(std::move(p));
}

Result<void> VideoWriter::Write(const ImageRGB& frame) {
    Process& p = *process_;
    if (frame.width != p.width || frame.height != p.height)
        return Fail(fmt::format("{}: a {}x{} frame in a {}x{} video", p.target.string(), frame.width, frame.height,
                                p.width, p.height));
    p.row.resize(std::size_t(p.width) * 3);
    for (int y = 0; y < p.height; ++y) {
        const float* src = &frame.rgb[std::size_t(y) * p.row.size()];
        for (std::size_t i = 0; i < p.row.size(); ++i)
            p.row[i] = DisplayByte(src[i]);
        std::size_t done = 0;
        while (done < p.row.size()) {
            const ssize_t n = ::write(p.pipe, p.row.data() + done, p.row.size() - done);
            if (n < 0 && errno == EINTR) continue;
            if (n <= 0) {
                const std::string why = p.LastLogLine();
                p.Abandon();
                return Fail(fmt::format("{}: ffmpeg stopped: {}", p.target.string(), why));
            }
            done += std::size_t(n);
        }
    }
    return {};
}

Result<void> VideoWriter::Finish() {
    Process& p = *process_;
    const int status = p.Wait();
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        const std::string why = p.LastLogLine();
        p.Abandon();
        return Fail(fmt::format("{}: ffmpeg failed: {}", p.target.string(), why));
    }
    std::error_code ec;
    std::filesystem::rename(p.temporary, p.target, ec);
    std::filesystem::remove(p.log);
    if (ec) {
        p.Abandon();
        return Fail(fmt::format("{}: cannot rename the finished video into place: {}", p.target.string(), ec.message()));
    }
    process_.reset();
    return {};
}

}  // namespace lucent::io
