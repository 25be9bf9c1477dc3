// Compile-time checks of the inline maths in g2u/math.hpp (and a home for the library's first TU).
#include "g2u/math.hpp"

namespace g2u {
namespace {
constexpr Vec3 kX{1, 0, 0};
constexpr Vec3 kY{0, 1, 0};
static_assert(cross(kX, kY) == Vec3{0, 0, 1});
static_assert(rotate(Quat{}, kX) == kX);
}  // namespace
}  // namespace g2u
