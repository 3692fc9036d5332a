#pragma once
// SPBR files, the format of the method's original software (beta-13b), so that existing
// users' files render unchanged:
//   #/SPBR_ASCII_Data   then lines "x y z nx ny nz [R G B]" (also "x y z")
//   #/SPBR_Binary_Data  then, after #/EndHeader, 27-byte little-endian records
//                       (float x y z, float nx ny nz, uint8 R G B)
// Header directives become SpbrSettings for the renderer; the caller applies them and
// lets command-line options override. Two directives change the geometry and are
// applied here: #/Origin O with #/BaseVector e1 e2 (a point p is O + p.x e1 + p.y e2 +
// p.z (e1 x e2); O becomes the cloud's origin, so UTM origins keep their precision) and
// #/ReverseNormals 1. Unknown directives warn and are ignored; "#" lines without "/" are
// comments.
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>

#include <Eigen/Core>

#include "lucent/core/PointCloud.h"
#include "lucent/io/ReadPointCloud.h"

namespace lucent::io {

struct SpbrSettings {
    using Rgb = std::array<std::uint8_t, 3>;
    struct Lambert {
        float kd = 0.6f, ka = 0.4f;  // diffuse and ambient weights (SPBR's defaults)
    };
    struct Phong {
        float kd = 0.5f, ka = 0.3f, ks = 0.8f, shininess = 100.f;
    };
    std::optional<int> repeatLevel;          // #/RepeatLevel (SPBR's default: 1)
    std::optional<int> imageResolutionPx;    // #/ImageResolution: square image side
    std::optional<Rgb> background;           // #/BGColorRGBByte
    std::optional<Rgb> forcedColour;         // #/ColorRGB (0-1, converted) or #/ColorRGBByte
    std::optional<bool> shading;             // #/Shading 1|0 (SPBR's default: on)
    std::optional<Lambert> lambert;          // #/LambertShading kd ka
    std::optional<Phong> phong;              // #/PhongShading kd ka ks shininess
    std::optional<Eigen::Vector3d> cameraPosition, lookAt;  // world coordinates
    std::optional<double> viewAngleDeg;      // #/ViewAngle
    std::optional<bool> orthographic;        // #/OrthogonalCamera (true) / #/PerspectiveCamera
    std::optional<double> cameraZoom;        // #/CameraZoom
    std::optional<std::uint64_t> numParticles;  // #/NumParticles as stated
    bool reverseNormals = false;             // #/ReverseNormals (already applied to the cloud)
    std::optional<Eigen::Vector3d> origin;   // #/Origin (already applied)
    std::optional<std::array<Eigen::Vector3d, 2>> baseVectors;  // #/BaseVector (already applied)
};

struct SpbrFile {
    PointCloud cloud;
    SpbrSettings settings;
};

// The reader for the format table: the settings are dropped.
Result<PointCloud> ReadSpbr(const std::filesystem::path& path, const ReadOptions& options);
Result<SpbrFile> ReadSpbrFile(const std::filesystem::path& path, const ReadOptions& options);
Result<SpbrFile> DecodeSpbr(std::span<const std::uint8_t> bytes, const std::string& name, const ReadOptions& options);

// Writes SPBR binary atomically: #/Origin (the cloud's, so offsets stay float-precise), the given
// settings as directives, #/NumParticles, then records. Missing normals are written as
// zero, missing colour as mid grey (128).
Result<void> WriteSpbr(const PointCloud& cloud, const std::filesystem::path& path, const WriteOptions& options);
Result<void> WriteSpbrFile(const PointCloud& cloud, const SpbrSettings& settings, const std::filesystem::path& path,
                           const WriteOptions& options);

}  // namespace lucent::io
