#pragma once
// Which per-point fields a read should fill besides the positions (always read): a hint
// from the caller, who knows what it will use. Readers whose files store points whole
// (PLY, text, E57, LAS, pointwise LAZ) may still fill every column; the LAS/LAZ reader
// leaves out the columns not asked for, and for layered LAZ (LAS 1.4 formats 6-10) does
// not decode their layers at all. A column asked for is filled exactly as in a full read.
#include <string_view>

namespace lucent::io {

struct PointFields {
    bool colour = true;          // rgba
    bool intensity = true;
    bool returns = true;         // return_number and number_of_returns
    bool classification = true;
    bool scanAngle = true;
    bool userData = true;
    bool pointSource = true;     // point_source_id
    bool gpsTime = true;
    bool nir = true;
    bool normals = true;         // nx, ny, nz and curvature, where a file stores them

    // The positions alone.
    static PointFields None() {
        PointFields f;
        f.colour = f.intensity = f.returns = f.classification = f.scanAngle = f.userData = f.pointSource = f.gpsTime =
            f.nir = f.normals = false;
        return f;
    }
    // Asks also for the column the readers name `column` ("class" is classification, as
    // the render options allow). False when no field has that name (a column of some
    // other format, say): the caller should then ask for everything.
    bool Add(std::string_view column) {
        if (column == "intensity") return intensity = true;
        if (column == "return_number" || column == "number_of_returns") return returns = true;
        if (column == "classification" || column == "class") return classification = true;
        if (column == "scan_angle") return scanAngle = true;
        if (column == "user_data") return userData = true;
        if (column == "point_source_id") return pointSource = true;
        if (column == "gps_time") return gpsTime = true;
        if (column == "nir") return nir = true;
        if (column == "curvature") return normals = true;
        return false;
    }
};

}  // namespace lucent::io
