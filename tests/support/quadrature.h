#pragma once
// Reference quadrature for checking closed forms: Gauss-Legendre rules and integration over
// a spherical cap, independent of the code under test.
#include <functional>
#include <vector>

#include "core/math/vec3.h"

namespace brt::test {

struct QuadratureRule {
  std::vector<double> nodes, weights;  // on [-1, 1]
};

// n-point Gauss-Legendre rule (Newton iteration on the Legendre recurrence).
QuadratureRule gauss_legendre(int n);

// The integral of f over the cap of half-angle theta_max around the unit vector `pole`:
// composite Gauss-Legendre in theta (panels x 16 nodes), trapezoid in phi (phi_steps).
double integrate_cap(const std::function<double(Vec3)>& f, Vec3 pole, double theta_max, int panels = 64,
                     int phi_steps = 64);

}  // namespace brt::test
