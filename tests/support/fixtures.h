#pragma once
// Synthetic point sets with a known answer, shared by the tests of every module.

#include <cstdint>
#include <functional>
#include <vector>

#include "scanmend/core/point_cloud.h"

namespace scanmend::test {

/// `n` points spread evenly on a sphere (Fibonacci lattice), with outward unit normals.
PointCloud sample_sphere(std::size_t n, float radius = 1.0f, const Vec3f& center = Vec3f::Zero());

/// A torus around the z axis (major radius R, minor radius r) on a regular (u, v) grid,
/// nu × nv points, with outward unit normals.
PointCloud sample_torus(int nu, int nv, float R, float r);

/// A cylinder of radius r around the z axis, z in [0, height], on a regular grid, with
/// outward normals (no caps: an open surface).
PointCloud sample_cylinder(int n_around, int n_along, float r, float height);

/// A height field z = h(x, y) on a regular nx × ny grid of the given spacing starting at the
/// origin, with upward unit normals computed from h's finite differences.
PointCloud sample_height_field(int nx, int ny, float spacing,
                               const std::function<float(float, float)>& h);

/// The viewing ray (u, v, 1) of pixel (col, row) of a depth camera at the origin looking along
/// +z, `width` × `height` pixels of pitch `pitch` (1 / focal length) about the image's centre.
Vec3f depth_frame_ray(int width, int height, float pitch, float col, float row);

/// One depth frame of such a camera: the point depth(col, row) · ray for every pixel with
/// keep(col, row), row by row (no normals).
PointCloud sample_depth_frame(int width, int height, float pitch,
                              const std::function<float(int, int)>& depth,
                              const std::function<bool(int, int)>& keep);

/// Removes the points within `radius` of `center`; returns the removed points.
PointCloud punch_ball_hole(PointCloud& cloud, const Vec3f& center, float radius);

/// Adds isotropic Gaussian noise of standard deviation `sigma` to every position.
void add_gaussian_noise(PointCloud& cloud, float sigma, std::uint32_t seed);

/// Adds Gaussian noise of standard deviation `sigma` to every height (z), normals unchanged.
/// Box–Muller on a seeded mt19937 with the two draws sequenced, so the same on every standard
/// library (std::normal_distribution is not).
void add_height_noise(PointCloud& cloud, float sigma, std::uint32_t seed);

/// Appends `count` uniform random points in the cloud's bounding box grown by `margin`.
/// Returns their indices.
std::vector<Index> add_uniform_outliers(PointCloud& cloud, std::size_t count, float margin,
                                        std::uint32_t seed);

}  // namespace scanmend::test
