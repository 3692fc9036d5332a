// lucent.read, write, normals, planes, render, prepare, save_png: each one library job,
// run by Job (GIL released, Ctrl+C cancels, warnings as LucentWarning).
#include "Functions.h"

#include <mutex>

#include <fmt/core.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "Jobs.h"
#include "PyCloud.h"
#include "RenderKeywords.h"
#include "lucent/analysis/SceneLights.h"
#include "lucent/index/NormalEstimation.h"
#include "lucent/io/FilePaths.h"
#include "lucent/io/ImageFile.h"
#include "lucent/io/ReadPointCloud.h"
#include "lucent/pipelines/Scene.h"
#include "lucent/pipelines/SceneAnalysis.h"
#include "lucent/render_cpu/StochasticRenderer.h"

namespace py = pybind11;

namespace lucent::python {
namespace {

// The image as an (H, W, 3) float32 array that owns its pixels (no copy).
py::array ImageArray(ImageRGB image) {
    auto* pixels = new std::vector<float>(std::move(image.rgb));
    py::capsule owner(pixels, [](void* p) { delete static_cast<std::vector<float>*>(p); });
    const py::ssize_t h = image.height, w = image.width;
    return py::array_t<float>({h, w, py::ssize_t(3)}, {w * 3 * py::ssize_t(sizeof(float)), 3 * py::ssize_t(sizeof(float)), py::ssize_t(sizeof(float))},
                              pixels->data(), owner);
}

ImageRGB ImageOf(const py::array& array) {
    const auto a = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(array);
    if (!a || a.ndim() != 3 || a.shape(2) != 3) throw py::value_error("image: expected an (H, W, 3) array");
    ImageRGB image(int(a.shape(1)), int(a.shape(0)));
    std::copy(a.data(), a.data() + a.size(), image.rgb.begin());
    return image;
}

// One cloud or a sequence of clouds (rendered together as one scene, in order).
std::vector<const PyCloud*> Inputs(const py::object& clouds) {
    std::vector<const PyCloud*> inputs;
    if (py::isinstance<PyCloud>(clouds)) {
        inputs.push_back(&clouds.cast<const PyCloud&>());
    } else if (py::isinstance<py::sequence>(clouds)) {
        for (const py::handle c : clouds) {
            if (!py::isinstance<PyCloud>(c)) throw py::type_error("clouds: expected a lucent.PointCloud or a list of them");
            inputs.push_back(&c.cast<const PyCloud&>());
        }
    } else {
        throw py::type_error("clouds: expected a lucent.PointCloud or a list of them");
    }
    if (inputs.empty()) throw py::value_error("clouds: no cloud given");
    return inputs;
}

const io::SpbrSettings* SpbrOf(const std::vector<const PyCloud*>& inputs) {
    for (const PyCloud* c : inputs)
        if (c->spbr) return &*c->spbr;
    return nullptr;
}

// The scene of the inputs as `lucent render` makes it of files (pipelines::SceneBuilder),
// from copies: the caller's clouds are not changed.
Result<pipelines::Scene> SceneOf(const std::vector<const PyCloud*>& inputs, const pipelines::RenderRequest& r,
                                 const pipelines::JobControl& job) {
    io::ReadOptions options;
    options.warn = job.warn;
    pipelines::SceneBuilder builder(options, r.colour);
    for (std::size_t k = 0; k < inputs.size(); ++k) {
        const std::string name = inputs.size() == 1 ? "the cloud" : fmt::format("cloud {} of {}", k + 1, inputs.size());
        const bool forcedColour = inputs[k]->spbr && inputs[k]->spbr->forcedColour;
        LUCENT_TRY(builder.Add(*inputs[k]->cloud, name, forcedColour));
    }
    return builder.Finish("the cloud");
}

// What PrepareCloud made of the cloud depends on these; a render whose options differ in
// them would not give the image a fresh preparation gives.
struct PreparationKey {
    std::optional<Eigen::Vector3d> up;
    pipelines::UpRule upRule = pipelines::UpRule::Default;
    std::optional<ColourMode> colour;
    bool needsNormals = false, needsOrientations = false;
};

PreparationKey KeyOf(const pipelines::RenderRequest& r) {
    PreparationKey k;
    k.up = r.up, k.upRule = r.upRule, k.colour = r.colour;
    k.needsOrientations = analysis::SceneLightNeedsOrientations(r.light.sceneName);
    k.needsNormals = r.shading || r.upRule == pipelines::UpRule::Auto || k.needsOrientations;
    return k;
}

constexpr const char* kPrepareAgain = ": differs from what the cloud was prepared with; pass it to lucent.prepare";

void CheckSamePreparation(const PreparationKey& base, const PreparationKey& now, const pipelines::PreparedCloud& p) {
    if (base.up != now.up || base.upRule != now.upRule) throw py::value_error(std::string("up") + kPrepareAgain);
    if (base.colour != now.colour) throw py::value_error(std::string("color") + kPrepareAgain);
    if (base.needsNormals != now.needsNormals && (p.estimatedNormals || !p.cloud.HasNormals()))
        throw py::value_error(std::string("shading") + kPrepareAgain);
    if (now.needsOrientations && !p.orientations) throw py::value_error(std::string("light") + kPrepareAgain);
}

// lucent.prepare's result: the cloud made ready once (normals, up, colours, the density
// estimate after the first render), rendered again with other cameras, lights or
// backgrounds without redoing that work.
struct PyPrepared {
    std::mutex mutex;  // one render at a time: renders update the cached density estimate
    pipelines::PreparedCloud cloud;
    py::dict keywords;  // the options given to prepare: the defaults of each render
    std::optional<io::SpbrSettings> spbr;
    PreparationKey key;
    pipelines::RenderReport report;  // of the last render
};

py::dict ReportDict(const pipelines::RenderReport& r) {
    py::dict d;
    d["eye"] = std::vector<double>{r.camera.eye.x(), r.camera.eye.y(), r.camera.eye.z()};
    d["look_at"] = std::vector<double>{r.camera.lookAt.x(), r.camera.lookAt.y(), r.camera.lookAt.z()};
    d["up"] = std::vector<double>{r.up.x(), r.up.y(), r.up.z()};
    d["light_world"] = std::vector<double>{r.lightWorld.x(), r.lightWorld.y(), r.lightWorld.z()};
    d["point_size"] = r.pointSizePx;
    d["cross_section"] = r.crossSection;
    d["points"] = r.points;
    d["stored_splats"] = r.storedSplats;
    d["draws"] = r.draws;
    d["estimated_normals"] = r.estimatedNormals;
    d["color"] = std::string(Name(r.colour));
    d["buffer_bytes"] = r.bufferBytes;
    d["seconds_prepare"] = r.secondsPrepare;
    d["seconds_render"] = r.secondsRender;
    pipelines::RenderRequest used = r.resolved;
    used.pointSizePx = r.pointSizePx;  // auto resolved, as in the PNG of `lucent render`
    d["command"] = "lucent render" + pipelines::EquivalentOptions(used, r.camera);
    return d;
}

PyCloud Read(const std::filesystem::path& path, const py::object& progress) {
    Job job(progress);
    const pipelines::JobControl& control = job.Control();
    io::ReadOptions options;
    options.warn = control.warn;
    options.progress = control.progress;
    PyCloud out;
    if (io::LowerExtension(path) == ".spbr") {
        auto file = job.Run<io::SpbrFile>([&] { return io::ReadSpbrFile(path, options); });
        pipelines::ApplyForcedColour(file);
        *out.cloud = std::move(file.cloud);
        out.spbr = std::move(file.settings);
    } else {
        *out.cloud = job.Run<PointCloud>([&] { return io::ReadPointCloud(path, options); });
    }
    return out;
}

void Write(const std::filesystem::path& path, const PyCloud& cloud, bool binary, const py::object& progress) {
    Job job(progress);
    io::WriteOptions options;
    options.binary = binary;
    options.progress = job.Control().progress;
    job.RunVoid([&] { return io::WritePointCloud(*cloud.cloud, path, options); });
}

py::object Normals(const PyCloud& in, const py::object& radius, const py::object& knn, const py::object& maxNn,
                   bool curvature, int threads, const py::object& seed, const py::object& progress) {
    if (!radius.is_none() && !knn.is_none()) throw py::value_error("radius: radius and knn exclude each other");
    index::NormalOptions options;
    if (!radius.is_none()) {
        options.radius = radius.cast<double>();
        if (!(options.radius > 0)) throw py::value_error(fmt::format("radius: must be a positive length, got {}", options.radius));
    }
    if (!knn.is_none()) {
        options.knn = knn.cast<int>();
        if (options.knn <= 0) throw py::value_error(fmt::format("knn: must be a positive number of points, got {}", options.knn));
    }
    if (!maxNn.is_none()) {
        options.maxNeighbours = maxNn.cast<int>();
        if (options.maxNeighbours < 0) throw py::value_error("max_nn: must be 0 (no cap) or positive");
        if (options.knn > 0) throw py::value_error("max_nn: caps a radius neighbourhood; it does not apply to knn");
    }
    if (threads < 0) throw py::value_error(fmt::format("threads: must be 0 (all) or positive, got {}", threads));
    options.curvature = curvature;
    options.threads = threads;
    if (!seed.is_none()) options.seed = seed.cast<std::uint64_t>();
    Job job(progress);
    options.cancel = job.Control().cancel;
    // The positions only: all the estimate reads (12 bytes per point, + 12 of normals).
    PointCloud positions;
    const PointCloud& c = *in.cloud;
    positions.origin = c.origin;
    positions.x = c.x, positions.y = c.y, positions.z = c.z;
    job.Run<index::NormalSummary>([&] { return index::EstimateNormals(positions, options, job.Control().progress); });
    const py::ssize_t n = py::ssize_t(positions.Size());
    py::array_t<float> normals({n, py::ssize_t(3)});
    float* d = normals.mutable_data();
    for (std::size_t i = 0; i < positions.Size(); ++i)
        d[3 * i] = positions.nx[i], d[3 * i + 1] = positions.ny[i], d[3 * i + 2] = positions.nz[i];
    if (!curvature) return normals;
    const auto& k = positions.FindAttribute("curvature")->As<float>();
    return py::make_tuple(normals, py::array_t<float>(n, k.data()));
}

py::object Planes(const py::object& clouds, const py::object& up, int threads, const py::object& progress) {
    std::optional<Eigen::Vector3d> givenUp;
    if (!up.is_none()) {
        const auto v = up.cast<std::vector<double>>();
        const Eigen::Vector3d u = v.size() == 3 ? Eigen::Vector3d(v[0], v[1], v[2]) : Eigen::Vector3d::Zero();
        if (!(u.norm() > 0)) throw py::value_error("up: must be a non-zero direction x, y, z");
        givenUp = u.normalized();
    }
    const auto inputs = Inputs(clouds);
    Job job(progress);
    std::vector<std::string> warnings;
    const std::string json = job.Run<std::string>([&]() -> Result<std::string> {
        // As `lucent planes`: the scene of the inputs, non-finite points dropped.
        pipelines::RenderRequest defaults;
        auto scene = SceneOf(inputs, defaults, job.Control());
        if (!scene) return Fail(scene.error());
        const std::size_t dropped = index::DropNonFinitePoints(scene->cloud);
        if (dropped) job.Control().Warn(fmt::format("dropped {} points with NaN or infinite coordinates", dropped));
        auto analysed = pipelines::AnalyseScene(scene->cloud, givenUp, threads, job.Control());
        if (!analysed) return Fail(analysed.error());
        return pipelines::OrientationsJson(analysed->orientations);
    });
    return py::module_::import("json").attr("loads")(json);
}

py::array RenderImage(const py::object& clouds, const py::object& progress, const py::kwargs& keywords) {
    const auto inputs = Inputs(clouds);
    const pipelines::RenderRequest request = ToRequest(ParseRenderKeywords(keywords), SpbrOf(inputs));
    Job job(progress);
    auto result = job.Run<pipelines::RenderResult>([&]() -> Result<pipelines::RenderResult> {
        auto scene = SceneOf(inputs, request, job.Control());
        if (!scene) return Fail(scene.error());
        return pipelines::RenderCloud(std::move(scene->cloud), request, job.Control(), std::move(scene->inputEnds));
    });
    return ImageArray(std::move(result.image));
}

std::unique_ptr<PyPrepared> Prepare(const py::object& clouds, const py::object& progress, const py::kwargs& keywords) {
    const auto inputs = Inputs(clouds);
    auto out = std::make_unique<PyPrepared>();
    out->keywords = keywords.attr("copy")();
    if (const io::SpbrSettings* s = SpbrOf(inputs)) out->spbr = *s;
    const pipelines::RenderRequest request = ToRequest(ParseRenderKeywords(keywords), out->spbr ? &*out->spbr : nullptr);
    out->key = KeyOf(request);
    Job job(progress);
    out->cloud = job.Run<pipelines::PreparedCloud>([&]() -> Result<pipelines::PreparedCloud> {
        auto scene = SceneOf(inputs, request, job.Control());
        if (!scene) return Fail(scene.error());
        return pipelines::PrepareCloud(std::move(scene->cloud), request, job.Control(), std::move(scene->inputEnds));
    });
    return out;
}

py::array RenderPrepared(PyPrepared& p, const py::object& progress, const py::kwargs& overrides) {
    py::dict merged = p.keywords.attr("copy")();  // py::dict(d) would alias d
    for (const auto& [key, value] : overrides) merged[key] = value;
    const pipelines::RenderRequest request = ToRequest(ParseRenderKeywords(merged), p.spbr ? &*p.spbr : nullptr);
    CheckSamePreparation(p.key, KeyOf(request), p.cloud);
    Job job(progress);
    pipelines::RenderReport report;
    ImageRGB image = job.Run<ImageRGB>([&]() -> Result<ImageRGB> {
        const std::lock_guard lock(p.mutex);
        auto prepared = pipelines::PrepareRender(p.cloud, request, job.Control());
        if (!prepared) return Fail(prepared.error());
        const auto start = std::chrono::steady_clock::now();
        render_cpu::StochasticRenderer cpu(prepared->buffer);
        ImageRGB rendered = cpu.Render(prepared->frame, job.Control().progress, job.Control().cancel);
        if (IsCancelled(job.Control().cancel)) return Fail("cancelled");
        report = prepared->report;
        report.draws = cpu.Stats().draws;
        report.renderer = "cpu";
        report.secondsRender = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        return rendered;
    });
    p.report = report;
    return ImageArray(std::move(image));
}

void SaveImage(const std::filesystem::path& path, const py::array& image, const py::object& progress) {
    ImageRGB rgb = ImageOf(image);
    Job job(progress);
    job.RunVoid([&]() -> Result<void> {
        LUCENT_TRY(io::CheckImageOutput(path));
        return io::WriteImage(rgb, path);
    });
}

}  // namespace

void AddFunctions(py::module_& m) {
    const std::string options = RenderKeywordList();
    m.def("read", &Read, py::arg("path"), py::kw_only(), py::arg("progress") = py::none(),
          "Reads a point cloud file of any format Lucent reads (by extension: .ply .las .laz .pcd .pts .xyz .e57 "
          ".spbr ...). An SPBR file's header settings become the defaults of a render's options.");
    m.def("write", &Write, py::arg("path"), py::arg("cloud"), py::kw_only(), py::arg("binary") = true,
          py::arg("progress") = py::none(),
          "Writes the cloud by extension (.ply, .las, .pcd, ...), atomically (a temporary file renamed).");
    m.def("normals", &Normals, py::arg("cloud"), py::kw_only(), py::arg("radius") = py::none(), py::arg("knn") = py::none(),
          py::arg("max_nn") = py::none(), py::arg("curvature") = false, py::arg("threads") = 0,
          py::arg("seed") = py::none(), py::arg("progress") = py::none(),
          "A PCA normal per point (paper Step 1), as `lucent normals`: (N, 3) float32, unit or zero (fewer than 3 "
          "neighbours, or a non-finite point). radius: ball radius (default: median distance to the 20th nearest "
          "neighbour); knn: the K nearest points instead; max_nn: cap on the ball. With curvature=True returns "
          "(normals, curvature). The cloud is not changed. Memory: 24 bytes per point beside the grid.");
    m.def("planes", &Planes, py::arg("clouds"), py::kw_only(), py::arg("up") = py::none(), py::arg("threads") = 0,
          py::arg("progress") = py::none(),
          "The dominant surface directions and planes, as `lucent planes --json`: {up, up_reason, directions: "
          "[{normal, fraction, kind, planes: [{offset, fraction, extent_min, extent_max}]}]}. Normals are "
          "estimated (on a copy) when the cloud has none.");
    m.def("render", &RenderImage, py::arg("clouds"), py::kw_only(), py::arg("progress") = py::none(),
          ("Renders one cloud or a list of clouds (one scene) transparently, as `lucent render`: an (H, W, 3) float32 "
           "array of the PFM's linear values, rows top to bottom. Options, named as the CLI's with underscores: " +
           options +
           ". Values as Python numbers, tuples or None (opacity=None: natural density; point_size=None: auto), or "
           "the CLI's text ('walls', '#ffffff', '1,2,3'). The clouds are copied, not changed.")
              .c_str());
    m.def("prepare", &Prepare, py::arg("clouds"), py::kw_only(), py::arg("progress") = py::none(),
          ("Prepares clouds for several renders: the normals, up, colours (and, at the first render, the density "
           "estimate) are made once. Returns a Prepared whose render(**options) takes the same options as "
           "lucent.render (" + options + "); those given here are its defaults.").c_str());
    m.def("save_png", &SaveImage, py::arg("path"), py::arg("image"), py::kw_only(), py::arg("progress") = py::none(),
          "Writes an (H, W, 3) linear image: .png (8-bit, as `lucent render -o x.png`) or .pfm (float).");
    py::class_<PyPrepared>(m, "Prepared", "Clouds prepared once for several renders (see lucent.prepare).")
        .def("render", &RenderPrepared, py::kw_only(), py::arg("progress") = py::none(),
             "Renders with the prepare options, overridden by those given (camera, light, background, size, "
             "opacity, ...). The same image as lucent.render with the merged options. Options that change the "
             "preparation itself (up, color, shading off or on, a light read from the scan) raise ValueError.")
        .def_property_readonly(
            "report", [](const PyPrepared& p) { return ReportDict(p.report); },
            "What the last render used: eye, look_at, up, light_world, point_size, cross_section, counts, timings, "
            "and the equivalent `lucent render` command.")
        .def("__len__", [](const PyPrepared& p) { return p.cloud.cloud.Size(); });
}

}  // namespace lucent::python
