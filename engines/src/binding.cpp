// Thin pybind11 binding of the PIM interface law: numpy arrays in, numpy arrays out, one
// call per time step for every interface contact of the scene.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "pim/contact_law.hpp"
#include "pim/interface_system.hpp"

namespace py = pybind11;
using namespace pim;

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;
using IdArray = py::array_t<long, py::array::c_style | py::array::forcecast>;

std::vector<Vec3> points(const Array& a, const char* name) {
    if (a.ndim() != 2 || a.shape(1) != 2)
        throw std::invalid_argument(std::string(name) + " must have shape (n, 2), in m");
    auto r = a.unchecked<2>();
    std::vector<Vec3> out(r.shape(0));
    for (py::ssize_t i = 0; i < r.shape(0); ++i) out[i] = {r(i, 0), r(i, 1), 0.0};
    return out;
}

Array xy(const std::vector<Vec3>& v) {
    Array a({static_cast<py::ssize_t>(v.size()), py::ssize_t{2}});
    auto w = a.mutable_unchecked<2>();
    for (std::size_t i = 0; i < v.size(); ++i) w(i, 0) = v[i].x, w(i, 1) = v[i].y;
    return a;
}

py::tuple step(InterfaceSystem& system, const Array& nodes, const IdArray& rock_ids,
               const Array& rock_positions, const Array& rock_radii,
               const Array& rock_rotation_increments, const IdArray& pair_bolt,
               const IdArray& pair_rock) {
    const auto ids = rock_ids.unchecked<1>();
    const auto radii = rock_radii.unchecked<1>();
    const auto turns = rock_rotation_increments.unchecked<1>();
    const std::vector<Vec3> centres = points(rock_positions, "rock_positions");
    const py::ssize_t n = ids.shape(0);
    if (static_cast<py::ssize_t>(centres.size()) != n || radii.shape(0) != n ||
        turns.shape(0) != n)
        throw std::invalid_argument("rock arrays must all have one entry per rock particle");
    std::vector<RockParticle> rocks(n);
    for (py::ssize_t i = 0; i < n; ++i) rocks[i] = {ids(i), centres[i], radii(i), turns(i)};
    const auto pb = pair_bolt.unchecked<1>();
    const auto pr = pair_rock.unchecked<1>();
    if (pb.shape(0) != pr.shape(0))
        throw std::invalid_argument("pair_bolt and pair_rock must have the same length");
    std::vector<std::pair<int, std::size_t>> pairs(pb.shape(0));
    for (py::ssize_t i = 0; i < pb.shape(0); ++i)
        pairs[i] = {static_cast<int>(pb(i)), static_cast<std::size_t>(pr(i))};
    // The GIL stays held: the step is short, and handing the GIL to YADE's server threads
    // and back cost more than the step itself.
    const StepForces f = system.step(points(nodes, "node_positions"), rocks, pairs);
    Array torque(static_cast<py::ssize_t>(f.rock_torque.size()));
    auto t = torque.mutable_unchecked<1>();
    for (std::size_t i = 0; i < f.rock_torque.size(); ++i) t(i) = f.rock_torque[i].z;
    return py::make_tuple(xy(f.rock_force), torque, xy(f.node_force));
}

py::dict contact_table(const InterfaceSystem& system) {
    std::vector<const InterfaceContact*> list;
    for (const auto& kv : system.contacts()) list.push_back(&kv.second);
    std::sort(list.begin(), list.end(), [](auto* a, auto* b) {
        return a->bolt < b->bolt || (a->bolt == b->bolt && a->rock_id < b->rock_id);
    });
    const py::ssize_t n = static_cast<py::ssize_t>(list.size());
    IdArray bolt(n), rock(n), side(n), slipping(n), bonded(n);
    Array s(n), area(n), fn(n), gap(n), slid(n);
    std::vector<Vec3> fs(n), normal(n), point(n);
    for (py::ssize_t i = 0; i < n; ++i) {
        const InterfaceContact& c = *list[i];
        bolt.mutable_at(i) = c.bolt, rock.mutable_at(i) = c.rock_id, side.mutable_at(i) = c.side;
        slipping.mutable_at(i) = c.force.slipping, bonded.mutable_at(i) = c.force.bonded;
        s.mutable_at(i) = c.arc_length, area.mutable_at(i) = c.area;
        fn.mutable_at(i) = c.force.normal_force, gap.mutable_at(i) = c.force.gap;
        slid.mutable_at(i) = c.force.slip_distance;
        fs[i] = c.force.shear_force, normal[i] = c.normal, point[i] = c.contact_point;
    }
    py::dict d;
    d["bolt"] = bolt, d["rock_id"] = rock, d["side"] = side, d["slipping"] = slipping;
    d["bonded"] = bonded;
    d["arc_length_m"] = s, d["area_m2"] = area, d["normal_force_N"] = fn, d["gap_m"] = gap;
    d["slip_distance_m"] = slid;
    d["shear_force_N"] = xy(fs), d["normal"] = xy(normal), d["contact_point_m"] = xy(point);
    return d;
}

// ---- gather and scatter over YADE's Python objects -------------------------------------
// YADE 2023.02 has no bulk numpy access to body states; these loops run the per-body
// attribute reads and force calls from C++, which costs less than a Python loop.
// Components of obj.<attribute> (a YADE Vector3) for each object; Vector3's
// __getinitargs__() returns (x, y, z) in one call, cheaper than indexing it three times.
template <class Store>
void gather(const py::list& objects, const char* attribute, Store store) {
    const py::str name(attribute), components("__getinitargs__");
    py::ssize_t i = 0;
    for (const py::handle obj : objects) {
        PyObject* vector = PyObject_GetAttr(obj.ptr(), name.ptr());
        if (!vector) throw py::error_already_set();
        PyObject* xyz = PyObject_CallMethodNoArgs(vector, components.ptr());
        Py_DECREF(vector);
        if (!xyz) throw py::error_already_set();
        store(i++, PyFloat_AsDouble(PyTuple_GET_ITEM(xyz, 0)),
              PyFloat_AsDouble(PyTuple_GET_ITEM(xyz, 1)), PyFloat_AsDouble(PyTuple_GET_ITEM(xyz, 2)));
        Py_DECREF(xyz);
    }
}

Array gather_xy(const py::list& objects, const char* attribute) {
    Array a({static_cast<py::ssize_t>(objects.size()), py::ssize_t{2}});
    auto w = a.mutable_unchecked<2>();
    gather(objects, attribute, [&](py::ssize_t i, double x, double y, double) {
        w(i, 0) = x;
        w(i, 1) = y;
    });
    return a;
}

Array gather_z(const py::list& objects, const char* attribute) {
    Array a(static_cast<py::ssize_t>(objects.size()));
    auto w = a.mutable_unchecked<1>();
    gather(objects, attribute, [&](py::ssize_t i, double, double, double z) { w(i) = z; });
    return a;
}

// forces.addF(id, (fx, fy, 0)) and forces.addT(id, (0, 0, tz)) for every body with a
// non-zero load (YADE converts the tuples; cheaper than building Vector3 objects).
void add_loads(const py::object& forces, const IdArray& ids,
               const Array& force_xy, py::object torque_z) {
    const auto id = ids.unchecked<1>();
    const auto f = force_xy.unchecked<2>();
    if (f.shape(0) != id.shape(0)) throw std::invalid_argument("one force per body id");
    const py::object add_force = forces.attr("addF"), add_torque = forces.attr("addT");
    const bool with_torque = !torque_z.is_none();
    Array t_array = with_torque ? torque_z.cast<Array>() : Array(0);
    const auto t = t_array.unchecked<1>();
    for (py::ssize_t i = 0; i < id.shape(0); ++i) {
        if (f(i, 0) != 0.0 || f(i, 1) != 0.0) add_force(id(i), py::make_tuple(f(i, 0), f(i, 1), 0.0));
        if (with_torque && t(i) != 0.0) add_torque(id(i), py::make_tuple(0.0, 0.0, t(i)));
    }
}

}  // namespace

PYBIND11_MODULE(_pim, m) {
    m.doc() = "PIM bolt-rock interface law (C++17 core in engines/include/pim).";

    py::class_<InterfaceParameters>(m, "InterfaceParameters")
        .def(py::init([](double kn, double ks, double mu, double c, bool brittle, double psi,
                         double slip_limit) {
                 InterfaceParameters p{kn, ks, mu, c, brittle, psi, slip_limit};
                 p.validate();
                 return p;
             }),
             py::arg("normal_stiffness"), py::arg("shear_stiffness"),
             py::arg("friction_coefficient"), py::arg("cohesion"),
             py::arg("cohesion_breaks_on_slip") = false, py::arg("dilation_angle_deg") = 0.0,
             py::arg("dilation_slip_limit") = 0.0)
        .def_readonly("normal_stiffness", &InterfaceParameters::normal_stiffness)
        .def_readonly("shear_stiffness", &InterfaceParameters::shear_stiffness)
        .def_readonly("friction_coefficient", &InterfaceParameters::friction_coefficient)
        .def_readonly("cohesion", &InterfaceParameters::cohesion)
        .def_readonly("cohesion_breaks_on_slip", &InterfaceParameters::cohesion_breaks_on_slip)
        .def_readonly("dilation_angle_deg", &InterfaceParameters::dilation_angle_deg)
        .def_readonly("dilation_slip_limit", &InterfaceParameters::dilation_slip_limit);

    py::class_<Corrections>(m, "Corrections")
        .def(py::init<bool, bool, bool, bool, bool>(),
             py::arg("area_equalization") = true, py::arg("normal_stiffness_adjustment") = true,
             py::arg("shear_stiffness_adjustment") = true,
             py::arg("surplus_force_recapture") = true,
             py::arg("normal_force_redistribution") = true)
        .def_readwrite("area_equalization", &Corrections::area_equalization)
        .def_readwrite("normal_stiffness_adjustment", &Corrections::normal_stiffness_adjustment)
        .def_readwrite("shear_stiffness_adjustment", &Corrections::shear_stiffness_adjustment)
        .def_readwrite("surplus_force_recapture", &Corrections::surplus_force_recapture)
        .def_readwrite("normal_force_redistribution", &Corrections::normal_force_redistribution);

    py::class_<InterfaceSystem>(m, "InterfaceSystem")
        .def(py::init<InterfaceParameters, Corrections, double>(), py::arg("parameters"),
             py::arg("corrections"), py::arg("slab_thickness_m"))
        .def("add_bolt", &InterfaceSystem::add_bolt, py::arg("radius_m"), py::arg("node_count"))
        .def_property_readonly("node_count", &InterfaceSystem::node_count)
        .def_property_readonly("bolt_count", &InterfaceSystem::bolt_count)
        .def("step", &step, py::arg("node_positions"), py::arg("rock_ids"),
             py::arg("rock_positions"), py::arg("rock_radii"),
             py::arg("rock_rotation_increments"), py::arg("pair_bolt"), py::arg("pair_rock"),
             "One time step; returns (rock_force (k,2) N, rock_torque (k,) N m, "
             "node_force (M,2) N).")
        .def("contacts", &contact_table, "Every interface contact as a dict of numpy arrays.")
        .def("max_contact_stiffness_on_rock", &InterfaceSystem::max_contact_stiffness_on_rock,
             py::arg("rock_radius_m"), py::arg("bolt_radius_m"))
        .def("max_contact_stiffness_on_node", &InterfaceSystem::max_contact_stiffness_on_node,
             py::arg("bolt"), py::arg("ball_spacing_m"), py::arg("largest_rock_radius_m"));

    m.def("gather_xy", &gather_xy, py::arg("objects"), py::arg("attribute"),
          "(n, 2) array of the x, y components of obj.<attribute> for each object.");
    m.def("gather_z", &gather_z, py::arg("objects"), py::arg("attribute"),
          "(n,) array of the z component of obj.<attribute> for each object.");
    m.def("add_loads", &add_loads, py::arg("forces"), py::arg("ids"),
          py::arg("force_xy"), py::arg("torque_z") = py::none(),
          "forces.addF / addT for every body with a non-zero force or torque.");
}
