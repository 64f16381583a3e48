// Vector arithmetic on the three-component double vectors of specs, cameras and rays
// (std::array<double, 3>, as the spec's JSON arrays are), done by GLM: dot, cross and length
// are glm's, on glm::dvec3 views of the arrays. glm's dot and cross evaluate the same
// products and sums in the same order as writing them out, so results are the same bits.
// unit() divides by the length: glm::normalize multiplies by the reciprocal square root,
// which rounds differently and would change the bits of every view direction.
#pragma once

#include <array>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

namespace dvrdiff {

inline glm::dvec3 to_glm(const std::array<double, 3>& a) noexcept { return {a[0], a[1], a[2]}; }
inline std::array<double, 3> from_glm(const glm::dvec3& v) noexcept { return {v.x, v.y, v.z}; }

inline double dot(const std::array<double, 3>& a, const std::array<double, 3>& b) noexcept {
  return glm::dot(to_glm(a), to_glm(b));
}
inline std::array<double, 3> cross(const std::array<double, 3>& a, const std::array<double, 3>& b) noexcept {
  return from_glm(glm::cross(to_glm(a), to_glm(b)));
}
inline std::array<double, 3> difference(const std::array<double, 3>& a, const std::array<double, 3>& b) noexcept {
  return from_glm(to_glm(a) - to_glm(b));
}
inline double length(const std::array<double, 3>& a) noexcept { return glm::length(to_glm(a)); }
inline std::array<double, 3> unit(const std::array<double, 3>& a) noexcept {
  return from_glm(to_glm(a) / length(a));
}

}  // namespace dvrdiff
