#pragma once
// π for the runtime: M_PI is POSIX, not C++17, and newlib's <cmath> hides it under -std=c++17.
namespace heavekit::runtime {
inline constexpr double pi = 3.14159265358979323846264338327950288;
}  // namespace heavekit::runtime
