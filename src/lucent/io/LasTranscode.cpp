#include "lucent/io/LasTranscode.h"

#include "lucent/io/LasFileWriter.h"
#include "lucent/io/LasReader.h"

namespace lucent::io {

Result<void> TranscodeLas(const std::filesystem::path& input, const std::filesystem::path& output, bool compress,
                          const ReadOptions& readOptions, const WriteOptions& writeOptions) {
    auto parts = ReadLasParts(input, readOptions);
    if (!parts) return Fail(parts.error());
    auto writer = LasFileWriter::Create(output, std::move(*parts), compress, writeOptions);
    if (!writer) return Fail(writer.error());
    LUCENT_TRY(ReadLasRecords(input, [&](const std::uint8_t* records, std::size_t count) { return writer->Append(records, count); },
                              readOptions));
    return writer->Finish();
}

}  // namespace lucent::io
