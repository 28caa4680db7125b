#pragma once
// Shared pieces of the Python bindings: numpy arguments checked by name and shape, poses
// and quaternions as arrays, Euler sequences by name or enum, and configuration errors
// as ValueError.
//
// Copies. An argument that is already a float64 array is read in place (a strided view,
// any memory order); anything else (a list, an int array) is converted once. Where a C++
// function takes an Eigen::VectorXd / MatrixXd, the values are then copied into one: the
// `docs/python_guide.md#python-copies` lists which calls do.

#include <quatasc/geometry/euler.hpp>

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <string>

namespace quatasc::python {

namespace py = pybind11;

/// A read-only float64 view of an argument with its memory layout (strides in elements).
using StridedMatrix = Eigen::Map<const Eigen::MatrixXd, 0, Eigen::Stride<Eigen::Dynamic, Eigen::Dynamic>>;
using StridedVector = Eigen::Map<const Eigen::VectorXd, 0, Eigen::InnerStride<Eigen::Dynamic>>;

/// The argument as a float64 array (no copy when it is one), or ValueError
/// "<name>: expected a float64 array, got <type>".
py::array_t<double> as_float_array(py::handle object, const char* name);

/// A 1-D argument of length n (n < 0: any length); ValueError "<name>: expected shape (n,), got (..)".
/// `keep` holds the array the view points into.
StridedVector vector_arg(py::handle object, const char* name, Eigen::Index n, py::array_t<double>& keep);
/// A 2-D argument of shape (rows, cols) (a negative size: any); ValueError naming the
/// argument and the expected shape.
StridedMatrix matrix_arg(py::handle object, const char* name, Eigen::Index rows, Eigen::Index cols,
                         py::array_t<double>& keep);

/// "(6,)", "(6, n)": a shape as Python prints it; a negative size prints as `symbol`.
std::string shape_text(std::initializer_list<Eigen::Index> sizes, const char* symbol = "n");

/// A 4×4 homogeneous transform (rigid: orthonormal rotation within 1e-6, last row 0 0 0 1),
/// else ValueError naming the argument.
Eigen::Isometry3d pose_arg(py::handle object, const char* name);
/// A pose as a 4×4 array.
py::array pose_to_array(const Eigen::Isometry3d& X);

/// A quaternion [w, x, y, z]: finite, non-zero; normalised. ValueError otherwise.
Eigen::Quaterniond quaternion_arg(py::handle object, const char* name);
/// [w, x, y, z].
py::array quaternion_to_array(const Eigen::Quaterniond& Q);

/// "ZYZ" (any case) or quatasc.geometry.EulerSequence; ValueError listing the 12 otherwise.
geometry::EulerSequence sequence_arg(py::handle object);

/// A new 1-D float64 array holding a copy of `v`.
py::array_t<double> copy_vector(const Eigen::Ref<const Eigen::VectorXd>& v);

}  // namespace quatasc::python
