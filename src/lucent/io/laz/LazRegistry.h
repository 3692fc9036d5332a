#pragma once
// The one place that maps a LASzip VLR to the code that handles its chunks: a table of
// compressors (pointwise, pointwise chunked, layered chunked) in LazRegistry.cpp, and
// for the pointwise ones a table of item codecs by (item type, item version). Adding a
// compressor or an item version is one row there plus its own files.
#include <memory>

#include "lucent/core/Result.h"
#include "lucent/io/laz/ChunkCodec.h"
#include "lucent/io/laz/LaszipVlr.h"
#include "lucent/io/laz/PointwiseItem.h"

namespace lucent::io::laz {

// A decoder (or encoder) for the VLR's chunks, or an error naming the first item or
// compressor that Lucent cannot code ("LASzip VLR: item RGB12 version 1 is not supported").
// `name` prefixes errors.
Result<std::unique_ptr<ChunkDecoder>> MakeChunkDecoder(const LaszipVlr& vlr, const ChunkRequest& request,
                                                       const std::string& name);
Result<std::unique_ptr<ChunkEncoder>> MakeChunkEncoder(const LaszipVlr& vlr, const std::string& name);

// The pointwise item codec for an item, or null when the (type, version) has none.
std::unique_ptr<PointwiseItem> MakePointwiseItem(const LaszipItem& item);

}  // namespace lucent::io::laz
