#include "compressor/light/nnls.h"

#include <Eigen/Cholesky>
#include <vector>

namespace brt {
namespace {

// Solves A_FF x_F = b_F on the passive set F; the rest of x is zero.
Eigen::VectorXd solve_passive(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const std::vector<int>& passive) {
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

NnlsResult solve_nnls(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const Eigen::VectorXd* start) {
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
  if (start) {
    std::vector<int> passive;
    for (int i = 0; i < n; ++i)
      if ((*start)[i] > 0) passive.push_back(i), is_passive[i] = 1;
    result.x = solve_passive(A, b, passive);
    gradient = A * result.x - b;
    for (const int i : passive) gradient[i] = 0;
  }
  int best_infeasible = n + 1, full_exchanges_left = 3;
  const int max_iterations = 10 * n + 100;
  for (int iteration = 0; iteration < max_iterations; ++iteration) {
    const double value_tolerance = 1e-14 * std::max(1.0, result.x.cwiseAbs().maxCoeff());
    std::vector<int> infeasible;
    for (int i = 0; i < n; ++i)
      if (is_passive[i] ? result.x[i] < -value_tolerance : gradient[i] < -gradient_tolerance) infeasible.push_back(i);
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
                               double total, const Eigen::VectorXd* start) {
  if (!(total > 0)) return solve_nnls(A, Eigen::VectorXd::Zero(b.size()));  // x = 0
  // Each solve starts from the previous one's passive set: nearby multipliers share most
  // of it.
  Eigen::VectorXd previous = start ? *start : Eigen::VectorXd();
  auto solve_at = [&](double mu, double& sum) {
    NnlsResult r = solve_nnls(A, b + mu * g, previous.size() ? &previous : nullptr);
    sum = g.dot(r.x);
    previous = r.x;
    return r;
  };
  const double tolerance = 1e-9 * total;
  // Newton on the multiplier: while the passive set F stays, the sum is linear in mu with
  // slope g_F' A_FF^-1 g_F, so each step solves for where the current piece meets total.
  // Steps are kept inside the bracket [mu_lo, mu_hi] found so far (bisection otherwise).
  double mu_lo = -INFINITY, mu_hi = INFINITY, mu = 0, sum = 0;
  NnlsResult best = solve_at(0, sum);
  for (int iteration = 0; iteration < 100; ++iteration) {
    if (std::abs(sum - total) <= tolerance) break;
    (sum < total ? mu_lo : mu_hi) = mu;
    std::vector<int> passive;
    for (int i = 0; i < static_cast<int>(b.size()); ++i)
      if (best.x[i] > 0) passive.push_back(i);
    const double slope = passive.empty() ? 0.0 : g.dot(solve_passive(A, g, passive));
    // With nothing passive, step far enough to bring the first variable in.
    double next = slope > 0 ? mu + (total - sum) / slope : mu + std::abs(mu) + b.cwiseAbs().maxCoeff() / g.maxCoeff();
    if (!(next > mu_lo && next < mu_hi))
      next = std::isfinite(mu_lo) && std::isfinite(mu_hi) ? 0.5 * (mu_lo + mu_hi) : 2 * next - mu;
    if (!(std::abs(next - mu) > 1e-15 * std::abs(mu))) break;
    mu = next;
    best = solve_at(mu, sum);
  }
  return best;
}

}  // namespace brt
