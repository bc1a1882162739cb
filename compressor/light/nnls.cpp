#include "compressor/light/nnls.h"

#include <Eigen/Cholesky>
#include <vector>

namespace brt {
namespace {

// Solves A_FF x_F = b_F on the passive set F; the rest of x is zero.
Eigen::VectorXd solve_passive(const Eigen::MatrixXd& A, const Eigen::VectorXd& b,
                              const std::vector<int>& passive) {
  const int m = static_cast<int>(passive.size());
  Eigen::VectorXd x = Eigen::VectorXd::Zero(b.size());
  if (m == 0) return x;
  Eigen::MatrixXd sub(m, m);
  Eigen::VectorXd rhs(m);
  for (int i = 0; i < m; ++i) {
    rhs[i] = b[passive[i]];
    for (int j = 0; j < m; ++j) sub(i, j) = A(passive[i], passive[j]);
  }
  Eigen::LLT<Eigen::MatrixXd> llt(sub);
  const Eigen::VectorXd solution =
      llt.info() == Eigen::Success ? Eigen::VectorXd(llt.solve(rhs)) : Eigen::VectorXd(sub.ldlt().solve(rhs));
  for (int i = 0; i < m; ++i) x[passive[i]] = solution[i];
  return x;
}

}  // namespace

NnlsResult solve_nnls(const Eigen::MatrixXd& A, const Eigen::VectorXd& b) {
  const int n = static_cast<int>(b.size());
  NnlsResult result;
  result.x = Eigen::VectorXd::Zero(n);
  const double scale = std::max(b.cwiseAbs().maxCoeff(), A.diagonal().cwiseAbs().maxCoeff());
  if (n == 0 || scale == 0) {
    result.converged = true;
    return result;
  }
  // Relative tolerances: a gradient or value this close to 0 counts as 0.
  const double gradient_tolerance = 1e-12 * scale;
  std::vector<char> is_passive(n, 0);
  Eigen::VectorXd gradient = -b;
  int best_infeasible = n + 1, full_exchanges_left = 3;
  const int max_iterations = 10 * n + 100;
  for (int iteration = 0; iteration < max_iterations; ++iteration) {
    const double value_tolerance = 1e-14 * std::max(1.0, result.x.cwiseAbs().maxCoeff());
    std::vector<int> infeasible;
    for (int i = 0; i < n; ++i)
      if (is_passive[i] ? result.x[i] < -value_tolerance : gradient[i] < -gradient_tolerance)
        infeasible.push_back(i);
    result.iterations = iteration;
    if (infeasible.empty()) {
      result.converged = true;
      break;
    }
    // Exchange the whole infeasible set while that keeps shrinking it (with three tries of
    // grace); otherwise only its last member, which guarantees termination.
    if (static_cast<int>(infeasible.size()) < best_infeasible) {
      best_infeasible = static_cast<int>(infeasible.size());
      full_exchanges_left = 3;
    } else if (full_exchanges_left > 0) {
      --full_exchanges_left;
    } else {
      infeasible = {infeasible.back()};
    }
    for (const int i : infeasible) is_passive[i] = !is_passive[i];
    std::vector<int> passive;
    for (int i = 0; i < n; ++i)
      if (is_passive[i]) passive.push_back(i);
    result.x = solve_passive(A, b, passive);
    gradient = A * result.x - b;
    for (const int i : passive) gradient[i] = 0;
  }
  result.x = result.x.cwiseMax(0.0);
  return result;
}

NnlsResult solve_nnls_with_sum(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const Eigen::VectorXd& g,
                               double total) {
  if (!(total > 0)) return solve_nnls(A, Eigen::VectorXd::Zero(b.size()));  // x = 0
  auto solve_at = [&](double mu, double& sum) {
    NnlsResult r = solve_nnls(A, b + mu * g);
    sum = g.dot(r.x);
    return r;
  };
  const double tolerance = 1e-9 * total;
  double sum0 = 0;
  NnlsResult at0 = solve_at(0, sum0);
  if (std::abs(sum0 - total) <= tolerance) return at0;
  // Bracket [mu_lo, mu_hi] with sum(mu_lo) < total <= sum(mu_hi), moving away from 0 in
  // doubling steps; one step changes b by about its own size. Far enough below, x = 0.
  const double step = std::max(1e-300, b.cwiseAbs().maxCoeff() / g.maxCoeff());
  double mu_lo = 0, mu_hi = 0, lo_sum = sum0, hi_sum = sum0;
  NnlsResult lo = at0, hi = at0;
  const bool raise = sum0 < total;
  for (double d = step; d < 1e300; d *= 2) {
    double sum = 0;
    NnlsResult r = solve_at(raise ? d : -d, sum);
    const bool passed = raise ? sum >= total : sum < total;
    if (passed == raise) {
      mu_hi = raise ? d : -d, hi_sum = sum, hi = std::move(r);
    } else {
      mu_lo = raise ? d : -d, lo_sum = sum, lo = std::move(r);
    }
    if (passed) break;
  }
  // Illinois: regula falsi that halves the retained end's offset when one end is kept twice.
  int last_moved = 0;  // +1: lo moved last, -1: hi moved last
  for (int iteration = 0; iteration < 200 && hi_sum > lo_sum; ++iteration) {
    double mu = mu_lo + (total - lo_sum) * (mu_hi - mu_lo) / (hi_sum - lo_sum);
    if (!(mu > mu_lo && mu < mu_hi)) mu = 0.5 * (mu_lo + mu_hi);
    double sum = 0;
    NnlsResult r = solve_at(mu, sum);
    if (std::abs(sum - total) <= tolerance || !(mu_hi - mu_lo > 1e-15 * std::abs(mu))) return r;
    if (sum < total) {
      mu_lo = mu, lo_sum = sum, lo = std::move(r);
      if (last_moved == 1) hi_sum = total + 0.5 * (hi_sum - total);
      last_moved = 1;
    } else {
      mu_hi = mu, hi_sum = sum, hi = std::move(r);
      if (last_moved == -1) lo_sum = total - 0.5 * (total - lo_sum);
      last_moved = -1;
    }
  }
  return std::abs(g.dot(lo.x) - total) < std::abs(g.dot(hi.x) - total) ? lo : hi;
}

}  // namespace brt
