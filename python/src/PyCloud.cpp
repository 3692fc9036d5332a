#include "PyCloud.h"

#include <cmath>
#include <string>

#include <fmt/core.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

namespace py = pybind11;

namespace lucent::python {
namespace {

PyCloud& Self(const py::object& self) { return self.cast<PyCloud&>(); }

// A zero-copy numpy view of a column, kept alive by the Python cloud `owner`.
template <class T> py::array View(std::vector<T>& column, const py::object& owner) {
    return py::array_t<T>({py::ssize_t(column.size())}, {py::ssize_t(sizeof(T))}, column.data(), owner);
}

py::array AttributeView(Attribute& a, const py::object& owner) {
    return std::visit([&](auto& values) { return py::array(View(values, owner)); }, a.values);
}

// The reader's rule for double coordinates (PlyReader's ChooseOrigin, the text readers):
// the first point rounded to whole units, so offsets a few kilometres out stay exact to a
// fraction of a millimetre; a non-finite coordinate gives 0 on its axis.
Eigen::Vector3d OriginFromFirstPoint(const double* first) {
    Eigen::Vector3d origin = Eigen::Vector3d::Zero();
    for (int a = 0; a < 3; ++a) {
        const double v = std::round(first[a]);
        origin[a] = std::isfinite(v) ? v : 0.0;
    }
    return origin;
}

void CheckRows(const py::array& a, py::ssize_t n, py::ssize_t columns, const char* name) {
    const bool ok = a.ndim() == 2 && a.shape(0) == n && a.shape(1) == columns;
    if (!ok) {
        std::string shape;
        for (py::ssize_t d = 0; d < a.ndim(); ++d) shape += (d ? ", " : "") + std::to_string(a.shape(d));
        throw py::value_error(fmt::format("{}: expected an array of shape ({}, {}), got ({})", name, n, columns, shape));
    }
}

// Numpy dtype -> the column type Lucent stores it as, else a one-line error naming it.
template <class T> Attribute::Values ColumnOf(const py::array& a) {
    const auto typed = py::array_t<T, py::array::c_style | py::array::forcecast>::ensure(a);
    return std::vector<T>(typed.data(), typed.data() + typed.size());
}

Attribute::Values AttributeValues(const std::string& name, const py::array& a, py::ssize_t n) {
    if (a.ndim() != 1 || a.shape(0) != n)
        throw py::value_error(fmt::format("{}: expected a 1-D array of {} values (one per point)", name, n));
    const py::dtype dt = a.dtype();
    if (dt.is(py::dtype::of<std::int8_t>())) return ColumnOf<std::int8_t>(a);
    if (dt.is(py::dtype::of<std::uint8_t>())) return ColumnOf<std::uint8_t>(a);
    if (dt.is(py::dtype::of<std::int16_t>())) return ColumnOf<std::int16_t>(a);
    if (dt.is(py::dtype::of<std::uint16_t>())) return ColumnOf<std::uint16_t>(a);
    if (dt.is(py::dtype::of<std::int32_t>())) return ColumnOf<std::int32_t>(a);
    if (dt.is(py::dtype::of<std::uint32_t>())) return ColumnOf<std::uint32_t>(a);
    if (dt.is(py::dtype::of<float>())) return ColumnOf<float>(a);
    if (dt.is(py::dtype::of<double>())) return ColumnOf<double>(a);
    throw py::value_error(fmt::format("{}: dtype {} is not a column type Lucent keeps (int8, uint8, int16, uint16, "
                                      "int32, uint32, float32, float64): convert it with .astype(...)",
                                      name, py::str(py::object(dt)).cast<std::string>()));
}

std::vector<std::uint32_t> RgbaOf(const py::array& colour, py::ssize_t n) {
    if (colour.ndim() != 2 || colour.shape(0) != n || (colour.shape(1) != 3 && colour.shape(1) != 4))
        throw py::value_error(fmt::format("rgb: expected an array of shape ({}, 3) or ({}, 4) of 0..255", n, n));
    if (py::dtype(colour.dtype()).kind() != 'u' && py::dtype(colour.dtype()).kind() != 'i')
        throw py::value_error("rgb: expected integers 0..255 (e.g. dtype uint8)");
    const auto c = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(colour);
    const py::ssize_t k = colour.shape(1);
    std::vector<std::uint32_t> rgba(static_cast<std::size_t>(n));
    const std::int64_t* v = c.data();
    for (py::ssize_t i = 0; i < n; ++i) {
        for (py::ssize_t j = 0; j < k; ++j)
            if (v[i * k + j] < 0 || v[i * k + j] > 255)
                throw py::value_error(fmt::format("rgb: point {} has {} outside 0..255", i, v[i * k + j]));
        const auto r = std::uint8_t(v[i * k]), g = std::uint8_t(v[i * k + 1]), b = std::uint8_t(v[i * k + 2]);
        const std::uint32_t alpha = k == 4 ? std::uint32_t(v[i * k + 3]) : 255u;
        rgba[std::size_t(i)] = (PackRgb(r, g, b) & 0x00FFFFFFu) | (alpha << 24);
    }
    return rgba;
}

CoordinateSystem CrsOf(const py::object& crs) {
    CoordinateSystem c;
    if (crs.is_none()) return c;
    if (py::isinstance<py::str>(crs)) {
        c.wkt = crs.cast<std::string>();
        return c;
    }
    const auto d = crs.cast<py::dict>();
    if (d.contains("wkt")) c.wkt = d["wkt"].cast<std::string>();
    if (d.contains("geo_keys")) c.geoKeys = d["geo_keys"].cast<std::vector<std::uint16_t>>();
    if (d.contains("geo_doubles")) c.geoDoubles = d["geo_doubles"].cast<std::vector<double>>();
    if (d.contains("geo_ascii")) c.geoAscii = d["geo_ascii"].cast<std::string>();
    return c;
}

PyCloud MakeCloud(const py::array& xyzIn, const py::object& rgb, const py::object& normals, const py::object& origin,
                  const py::object& crs, const py::kwargs& attributes) {
    const auto xyz = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(xyzIn);
    if (!xyz) throw py::value_error("xyz: expected an (N, 3) array of numbers");
    const py::ssize_t n = xyz.ndim() >= 1 ? xyz.shape(0) : 0;
    CheckRows(xyz, n, 3, "xyz");
    PyCloud out;
    PointCloud& c = *out.cloud;
    const double* p = xyz.data();
    if (!origin.is_none()) {
        const auto o = origin.cast<std::vector<double>>();
        if (o.size() != 3) throw py::value_error("origin: expected three numbers x, y, z");
        c.origin = {o[0], o[1], o[2]};
    } else if (n > 0) {
        c.origin = OriginFromFirstPoint(p);
    }
    c.Resize(std::size_t(n));
    for (py::ssize_t i = 0; i < n; ++i) {
        c.x[std::size_t(i)] = float(p[3 * i] - c.origin.x());
        c.y[std::size_t(i)] = float(p[3 * i + 1] - c.origin.y());
        c.z[std::size_t(i)] = float(p[3 * i + 2] - c.origin.z());
    }
    if (!rgb.is_none()) c.rgba = RgbaOf(rgb.cast<py::array>(), n);
    if (!normals.is_none()) {
        const auto nrm = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(normals);
        if (!nrm) throw py::value_error("normals: expected an (N, 3) array of numbers");
        CheckRows(nrm, n, 3, "normals");
        c.nx.resize(std::size_t(n)), c.ny.resize(std::size_t(n)), c.nz.resize(std::size_t(n));
        for (py::ssize_t i = 0; i < n; ++i)
            c.nx[std::size_t(i)] = nrm.data()[3 * i], c.ny[std::size_t(i)] = nrm.data()[3 * i + 1],
            c.nz[std::size_t(i)] = nrm.data()[3 * i + 2];
    }
    for (const auto& [key, value] : attributes) {
        const std::string name = py::str(key);
        Attribute a;
        a.name = name;
        a.values = AttributeValues(name, py::array::ensure(value), n);
        c.attributes.push_back(std::move(a));
    }
    c.crs = CrsOf(crs);
    if (auto valid = c.Validate(); !valid) throw py::value_error(valid.error());
    return out;
}

}  // namespace

void AddPointCloudClass(py::module_& m) {
    py::class_<PyCloud>(m, "PointCloud", R"(A point cloud: float32 positions as offsets from a float64 origin, and
optional colour, normals and named attribute columns (intensity, classification, ...).

PointCloud(xyz, rgb=None, normals=None, origin=None, crs=None, **attributes)

xyz: (N, 3) world coordinates (float64). origin: where the float32 offsets start; by
default the first point rounded to whole units (the readers' rule), which keeps offsets
exact to a fraction of a millimetre within a few kilometres. rgb: (N, 3) or (N, 4)
integers 0..255. normals: (N, 3). crs: WKT text or a dict as returned by .crs.
attributes: 1-D arrays of N values, int8..uint32, float32 or float64 (kept in that type).
The arrays are copied in (12 bytes per point of position, +4 colour, +12 normals).)")
        .def(py::init(&MakeCloud), py::arg("xyz"), py::arg("rgb") = py::none(), py::arg("normals") = py::none(),
             py::arg("origin") = py::none(), py::arg("crs") = py::none())
        .def("__len__", [](const PyCloud& c) { return c.cloud->Size(); })
        .def("__repr__",
             [](const PyCloud& c) {
                 std::string columns = "x, y, z";
                 if (c.cloud->HasColour()) columns += ", rgba";
                 if (c.cloud->HasNormals()) columns += ", normals";
                 for (const auto& a : c.cloud->attributes) columns += ", " + a.name;
                 return fmt::format("<lucent.PointCloud of {} points: {}>", c.cloud->Size(), columns);
             })
        .def_property_readonly(
            "origin",
            [](const PyCloud& c) {
                const Eigen::Vector3d& o = c.cloud->origin;
                return py::array_t<double>(3, o.data());
            },
            "The float64 origin the float32 offsets x, y, z start from (a copy).")
        .def_property_readonly(
            "xyz",
            [](const PyCloud& c) {
                const PointCloud& p = *c.cloud;
                py::array_t<double> out({py::ssize_t(p.Size()), py::ssize_t(3)});
                double* d = out.mutable_data();
                for (std::size_t i = 0; i < p.Size(); ++i) {
                    const Eigen::Vector3d w = p.World(i);
                    d[3 * i] = w.x(), d[3 * i + 1] = w.y(), d[3 * i + 2] = w.z();
                }
                return out;
            },
            "World coordinates, (N, 3) float64: a new array each time (24 bytes per point).")
        .def_property_readonly(
            "normals",
            [](const PyCloud& c) -> py::object {
                const PointCloud& p = *c.cloud;
                if (!p.HasNormals()) return py::none();
                py::array_t<float> out({py::ssize_t(p.Size()), py::ssize_t(3)});
                float* d = out.mutable_data();
                for (std::size_t i = 0; i < p.Size(); ++i) d[3 * i] = p.nx[i], d[3 * i + 1] = p.ny[i], d[3 * i + 2] = p.nz[i];
                return out;
            },
            "Normals, (N, 3) float32, or None: a new array each time (12 bytes per point).")
        .def_property_readonly(
            "x", [](py::object self) { return View(Self(self).cloud->x, self); },
            "Offsets from origin along x, float32: a view of the stored column (no copy).")
        .def_property_readonly(
            "y", [](py::object self) { return View(Self(self).cloud->y, self); }, "As x, along y.")
        .def_property_readonly(
            "z", [](py::object self) { return View(Self(self).cloud->z, self); }, "As x, along z.")
        .def_property_readonly(
            "rgba",
            [](py::object self) -> py::object {
                auto& rgba = Self(self).cloud->rgba;
                if (rgba.empty()) return py::none();
                return py::array_t<std::uint8_t>({py::ssize_t(rgba.size()), py::ssize_t(4)}, {py::ssize_t(4), py::ssize_t(1)},
                                                 reinterpret_cast<std::uint8_t*>(rgba.data()), self);
            },
            "Colours, (N, 4) uint8 (r, g, b, a), or None: a view of the stored column (no copy).")
        .def_property_readonly(
            "attributes",
            [](py::object self) {
                py::dict out;
                for (auto& a : Self(self).cloud->attributes) out[py::str(a.name)] = AttributeView(a, self);
                return out;
            },
            "The named columns (intensity, classification, ...) as {name: 1-D array}, each a view of the stored "
            "column in its stored type (no copy).")
        .def_property_readonly(
            "crs",
            [](const PyCloud& c) -> py::object {
                const CoordinateSystem& s = c.cloud->crs;
                if (s.Empty()) return py::none();
                py::dict d;
                d["wkt"] = s.wkt;
                d["geo_keys"] = s.geoKeys;
                d["geo_doubles"] = s.geoDoubles;
                d["geo_ascii"] = s.geoAscii;
                d["description"] = s.Describe();
                return d;
            },
            "The coordinate reference system the file stated, as {wkt, geo_keys, geo_doubles, geo_ascii, "
            "description} (description: e.g. 'EPSG:26910'), or None when unknown.")
        .def_property_readonly(
            "memory_bytes", [](const PyCloud& c) { return c.cloud->MemoryBytes(); }, "Bytes held by the columns.");
}

}  // namespace lucent::python
