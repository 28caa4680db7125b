#include "numpy_args.hpp"

#include <cmath>
#include <sstream>

namespace quatasc::python {

namespace {

std::string type_name(py::handle object) { return py::str(py::type::handle_of(object).attr("__name__")); }

std::string actual_shape(const py::array& a) {
  std::ostringstream s;
  s << '(';
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s << (i ? ", " : "") << a.shape(i);
  s << (a.ndim() == 1 ? ",)" : ")");
  return s.str();
}

[[noreturn]] void shape_error(const char* name, const std::string& expected, const py::array& a) {
  throw py::value_error(std::string(name) + ": expected shape " + expected + ", got " + actual_shape(a));
}

// Strides in elements, or false when the array must be copied first (negative or
// non-element strides).
bool element_strides(const py::array& a, py::ssize_t* out) {
  for (py::ssize_t i = 0; i < a.ndim(); ++i) {
    const py::ssize_t s = a.strides(i);
    if (s < 0 || s % static_cast<py::ssize_t>(sizeof(double)) != 0) return false;
    out[i] = s / static_cast<py::ssize_t>(sizeof(double));
  }
  return true;
}

void make_contiguous(py::array_t<double>& keep) {
  keep = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(keep);
}

}  // namespace

std::string shape_text(std::initializer_list<Eigen::Index> sizes, const char* symbol) {
  std::ostringstream s;
  s << '(';
  int i = 0;
  for (const Eigen::Index n : sizes) {
    s << (i++ ? ", " : "");
    if (n < 0)
      s << symbol;
    else
      s << n;
  }
  s << (sizes.size() == 1 ? ",)" : ")");
  return s.str();
}

py::array_t<double> as_float_array(py::handle object, const char* name) {
  auto a = py::array_t<double>::ensure(object);
  if (!a) throw py::value_error(std::string(name) + ": expected a float64 array, got " + type_name(object));
  return a;
}

StridedVector vector_arg(py::handle object, const char* name, Eigen::Index n, py::array_t<double>& keep) {
  keep = as_float_array(object, name);
  if (keep.ndim() != 1 || (n >= 0 && keep.shape(0) != n)) shape_error(name, shape_text({n}), keep);
  py::ssize_t stride[1];
  if (!element_strides(keep, stride)) {
    make_contiguous(keep);
    stride[0] = 1;
  }
  return {keep.data(), static_cast<Eigen::Index>(keep.shape(0)), Eigen::InnerStride<Eigen::Dynamic>(stride[0])};
}

StridedMatrix matrix_arg(py::handle object, const char* name, Eigen::Index rows, Eigen::Index cols,
                         py::array_t<double>& keep) {
  keep = as_float_array(object, name);
  const char* symbol = rows < 0 && cols < 0 ? "m, n" : "n";
  if (keep.ndim() != 2 || (rows >= 0 && keep.shape(0) != rows) || (cols >= 0 && keep.shape(1) != cols)) {
    std::string expected = rows < 0 && cols < 0 ? "(m, n)" : shape_text({rows, cols}, symbol);
    shape_error(name, expected, keep);
  }
  py::ssize_t stride[2];
  if (!element_strides(keep, stride)) {
    make_contiguous(keep);
    stride[0] = keep.shape(1);
    stride[1] = 1;
  }
  // numpy (i, j) is at i·stride[0] + j·stride[1]; Eigen's column-major Stride<outer, inner>
  // puts (i, j) at j·outer + i·inner.
  return {keep.data(), static_cast<Eigen::Index>(keep.shape(0)), static_cast<Eigen::Index>(keep.shape(1)),
          Eigen::Stride<Eigen::Dynamic, Eigen::Dynamic>(stride[1], stride[0])};
}

Eigen::Isometry3d pose_arg(py::handle object, const char* name) {
  py::array_t<double> keep;
  const StridedMatrix T = matrix_arg(object, name, 4, 4, keep);
  const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
  const bool finite = T.allFinite();
  const bool last_row = T(3, 0) == 0 && T(3, 1) == 0 && T(3, 2) == 0 && T(3, 3) == 1;
  if (!finite || !last_row || (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-6 || R.determinant() < 0)
    throw py::value_error(std::string(name) +
                          ": expected a 4x4 rigid transform (orthonormal rotation, det +1, last row [0, 0, 0, 1])");
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R;
  X.translation() = T.topRightCorner<3, 1>();
  return X;
}

py::array pose_to_array(const Eigen::Isometry3d& X) {
  py::array_t<double> out({4, 4});
  auto m = out.mutable_unchecked<2>();
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) m(i, j) = X.matrix()(i, j);
  return out;
}

Eigen::Quaterniond quaternion_arg(py::handle object, const char* name) {
  py::array_t<double> keep;
  const StridedVector v = vector_arg(object, name, 4, keep);
  const double norm = v.norm();
  if (!std::isfinite(norm) || norm < 1e-12)
    throw py::value_error(std::string(name) + ": expected a finite non-zero quaternion [w, x, y, z]");
  return Eigen::Quaterniond(v[0] / norm, v[1] / norm, v[2] / norm, v[3] / norm);
}

py::array quaternion_to_array(const Eigen::Quaterniond& Q) {
  py::array_t<double> out(4);
  auto m = out.mutable_unchecked<1>();
  m(0) = Q.w(), m(1) = Q.x(), m(2) = Q.y(), m(3) = Q.z();
  return out;
}

geometry::EulerSequence sequence_arg(py::handle object) {
  if (py::isinstance<geometry::EulerSequence>(object)) return object.cast<geometry::EulerSequence>();
  if (py::isinstance<py::str>(object)) {
    const std::string text = object.cast<std::string>();
    if (const auto s = geometry::parse_euler_sequence(text)) return *s;
    std::string list;
    for (const auto s : geometry::kAllEulerSequences) list += (list.empty() ? "" : ", ") + std::string(to_string(s));
    throw py::value_error("sequence: unknown Euler sequence '" + text + "'; sequences are [" + list + "]");
  }
  throw py::value_error("sequence: expected a string such as 'ZYZ' or a quatasc.geometry.EulerSequence, got " +
                        type_name(object));
}

py::array_t<double> copy_vector(const Eigen::Ref<const Eigen::VectorXd>& v) {
  py::array_t<double> out(v.size());
  std::copy(v.data(), v.data() + v.size(), out.mutable_data());
  return out;
}

}  // namespace quatasc::python
