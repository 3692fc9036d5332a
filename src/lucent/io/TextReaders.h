#pragma once
// Plain-text point formats, one point per line, fields separated by blanks, tabs, commas
// or semicolons; '#' and '//' lines are comments. Numbers are parsed with
// std::from_chars. The first point, rounded to a metre, is the origin.
//
//  PTS (Leica): a line with the point count, then "x y z [intensity [r g b]]" (3, 4, 6 or
//       7 fields); several count+points blocks may follow each other. A count that
//       disagrees with the lines warns, and the lines win.
//  PTX (Leica): per scan, columns and rows, the scanner position and axes (4 lines), a
//       4x4 row-vector transform (4 lines), then columns x rows lines "x y z i [r g b]"
//       in the scanner's frame; the transform is applied. "0 0 0" marks no return
//       (dropped and counted).
//  XYZ/TXT/CSV: columns named by a header line ("x,y,z,red,..." or quoted, as CSV
//       writers put them: "X","Y","Z","M3C2 distance") or by `columns` (which then
//       replace a header line), else guessed from the first line's field count (see
//       TextColumns::Guess).
// Intensity is kept as a float32 "intensity" column. Colour is 8-bit (0-255) unless a
// value exceeds 255: then the file's colour is 16-bit, read as value / 256 as for LAS.
// A malformed line is skipped and counted (one warning) unless most lines are; with
// ReadOptions::strict the first one stops the read.
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "lucent/core/PointCloud.h"
#include "lucent/io/ReadPointCloud.h"

namespace lucent::io {

// The role of each field of a line.
struct TextColumns {
    enum class Role { X, Y, Z, Red, Green, Blue, Intensity, NormalX, NormalY, NormalZ, Attribute, Skip };
    struct Column {
        Role role;
        std::string name;  // for Attribute
    };
    std::vector<Column> columns;

    // "x,y,z,r,g,b,i,nx,ny,nz,-": names (also red/green/blue/intensity/normal_x...),
    // "-" or "_" to skip a field, any other word for a float32 attribute of that name.
    // Names may be quoted ("X","M3C2 distance"); blanks in a name become '_'.
    static Result<TextColumns> Parse(std::string_view spec);
    // The same from names already split (a header line's fields).
    static TextColumns FromNames(std::span<const std::string_view> names);
    // From a first data line's fields: 3 x y z; 4 + intensity; 6 + r g b when fields 4-6
    // are integers 0-255, else normals; 7 x y z i r g b; 9 x y z r g b nx ny nz; more:
    // extra fields become attributes "field_<n>" (1-based).
    static TextColumns Guess(std::span<const std::string_view> fields);
};

Result<PointCloud> ReadPts(const std::filesystem::path& path, const ReadOptions& options);
Result<PointCloud> ReadPtx(const std::filesystem::path& path, const ReadOptions& options);
// Guesses the columns unless `columns` is given.
Result<PointCloud> ReadXyz(const std::filesystem::path& path, const ReadOptions& options);
Result<PointCloud> ReadXyzColumns(const std::filesystem::path& path, const ReadOptions& options,
                                  const TextColumns& columns);

// PTS, XYZ, TXT or CSV in blocks (StreamPointCloud): the same points, columns, origin
// and colour as the whole read. A first pass parses every line, keeping nothing, to
// settle the columns and the colour depth (a value above 255 anywhere makes all colour
// 16-bit), and fails or warns as the whole read would; it is done once per file and
// process. Then each pass hands the rows on in blocks.
// The first pass also marks where every 2^18th row starts, so a record range (a rank's
// share, ReadOptions::firstRecord) starts at most that many rows early.
Result<void> StreamText(const std::filesystem::path& path, const ReadOptions& options, const BlockVisitor& visit);
// The rows StreamText numbers (the records of its ranges): its first pass counts them.
Result<std::uint64_t> TextRowCount(const std::filesystem::path& path, const ReadOptions& options = {});

Result<PointCloud> DecodePts(std::span<const std::uint8_t> bytes, const std::string& name, const ReadOptions& options);
Result<PointCloud> DecodePtx(std::span<const std::uint8_t> bytes, const std::string& name, const ReadOptions& options);
Result<PointCloud> DecodeXyz(std::span<const std::uint8_t> bytes, const std::string& name, const ReadOptions& options,
                             const TextColumns* columns = nullptr);

}  // namespace lucent::io
