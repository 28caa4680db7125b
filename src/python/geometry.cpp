// quatasc.geometry: Euler angles of the 12 sequences (intrinsic, as geometry/euler.hpp) and
// unit quaternions [w, x, y, z].

#include "bindings.hpp"
#include "numpy_args.hpp"

#include <quatasc/geometry/euler.hpp>

namespace quatasc::python {

void bind_geometry(py::module_& m) {
  using geometry::EulerSequence;
  py::enum_<EulerSequence> sequence(m, "EulerSequence",
                                    "The 12 Euler sequences; intrinsic (rotating axes): ZYZ (phi, theta, psi) is "
                                    "R = Rz(phi) Ry(theta) Rz(psi).");
  for (const EulerSequence s : geometry::kAllEulerSequences) sequence.value(to_string(s), s);

  m.def(
      "euler_to_quaternion",
      [](py::handle seq, py::handle angles) {
        const EulerSequence s = sequence_arg(seq);
        py::array_t<double> keep;
        const Eigen::Vector3d a = vector_arg(angles, "angles", 3, keep);
        return quaternion_to_array(geometry::euler_to_quaternion(s, a));
      },
      py::arg("sequence"), py::arg("angles"),
      "The unit quaternion [w, x, y, z] (w >= 0) of R = R_a0(angles[0]) R_a1(angles[1]) R_a2(angles[2]) [rad]; "
      "sequence: 'ZYZ' (any case) or EulerSequence.ZYZ.");
  m.def(
      "quaternion_to_euler",
      [](py::handle seq, py::handle quaternion) {
        const EulerSequence s = sequence_arg(seq);
        const Eigen::Vector3d a = geometry::quaternion_to_euler(s, quaternion_arg(quaternion, "quaternion"));
        return copy_vector(a);
      },
      py::arg("sequence"), py::arg("quaternion"),
      "Euler angles [rad] of a quaternion [w, x, y, z] (normalised first) on the conventional branch: proper "
      "sequences' middle angle in [0, pi], Tait-Bryan's in [-pi/2, pi/2], outer angles in (-pi, pi]; at a "
      "singularity the last angle is 0.");
  m.def(
      "is_proper", [](py::handle seq) { return geometry::is_proper(sequence_arg(seq)); }, py::arg("sequence"),
      "True for the proper (symmetric) sequences XYX XZX YXY YZY ZXZ ZYZ.");
  m.attr("SEQUENCES") = [] {
    py::list names;
    for (const EulerSequence s : geometry::kAllEulerSequences) names.append(to_string(s));
    return py::tuple(names);
  }();
}

}  // namespace quatasc::python
