#pragma once
// Mathematical constants, written once (std::numbers is C++20).
namespace brt {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2 * kPi;
constexpr double kFourPi = 4 * kPi;
constexpr double kInvPi = 1 / kPi;
constexpr double kDegrees = 180 / kPi;  // degrees per radian

}  // namespace brt
