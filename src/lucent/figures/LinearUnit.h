#pragma once
// The unit a cloud's coordinates are in, read from its coordinate reference system: a
// scale 1:N and a scale bar mean nothing until the length of one unit is known.
#include <string>

#include "lucent/core/PointCloud.h"

namespace lucent::figures {

struct LinearUnit {
    std::string name = "metre";  // as the CRS names it
    std::string symbol = "m";    // for labels: m, ft, ft (US)
    double metres = 1;           // one unit in metres
    bool fromCrs = false;        // false: the CRS is unknown or names no unit, metres assumed
};

// The CRS's horizontal unit: the UNIT / LENGTHUNIT of the WKT's projected CRS, else
// GeoTIFF's ProjLinearUnitsGeoKey (3076: 9001 metre, 9002 foot, 9003 US survey foot),
// else metres.
LinearUnit LinearUnitOf(const CoordinateSystem& crs);

}  // namespace lucent::figures
