#pragma once
// A LAS or LAZ file written again as LAS or LAZ without touching its points: the header,
// VLRs, EVLRs and point records are copied as stored; only the compression bit, the
// offsets, VLR count and the LASzip VLR change. Lossless: no re-quantisation, every
// field (including those Lucent does not read, like the scan direction flag) survives.
#include <filesystem>

#include "lucent/core/Result.h"
#include "lucent/io/ReadPointCloud.h"

namespace lucent::io {

// `compress`: write LAZ, else LAS. Written atomically; errors name the file at fault.
Result<void> TranscodeLas(const std::filesystem::path& input, const std::filesystem::path& output, bool compress,
                          const ReadOptions& readOptions, const WriteOptions& writeOptions);

}  // namespace lucent::io
