#include "garrt/density/gaussian_mixture_em.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <limits>
#include <thread>
#include <utility>

namespace garrt::density {

namespace {

constexpr double kLog2PiGmm = 1.8378770664093454836;

/// Cholesky factor of Σ; if Σ is not numerically positive definite, adds 10ʲ·reg (j = 0, 1, ...)
/// to its diagonal (changing Σ in place) until it is.
/// @throws InvalidArgument if no jitter up to 1e10·reg helps (or Σ is not finite).
Eigen::LLT<Eigen::MatrixXd> checked_cholesky(Eigen::MatrixXd& cov, double reg, const char* where) {
  check_arg(cov.allFinite(), where, "covariance is not finite");
  Eigen::LLT<Eigen::MatrixXd> llt(cov);
  double jitter = std::max(reg, 1e-12 * std::max(1.0, cov.diagonal().cwiseAbs().maxCoeff()));
  for (int j = 0; j < 11 && llt.info() != Eigen::Success; ++j, jitter *= 10.0) {
    cov.diagonal().array() += jitter;
    llt.compute(cov);
  }
  check_arg(llt.info() == Eigen::Success, where, "covariance is not positive definite");
  return llt;
}

/// Buffers of one EM run, allocated once: the temporaries of the E- and M-steps are n × D and
/// n × K, large enough that allocating them every iteration (page faults of fresh mmap blocks)
/// would cost more than the arithmetic.
struct EmWorkspace {
  Eigen::MatrixXd xt;        ///< D × n, the data, one point per column
  Eigen::MatrixXd diff;      ///< D × n
  Eigen::MatrixXd weighted;  ///< D × n
  Eigen::MatrixXd log_resp;  ///< K × n, log responsibilities (columns normalised)
  Eigen::MatrixXd resp;      ///< K × n

  EmWorkspace(const Eigen::MatrixXd& data, int k)
      : xt(data.transpose()), diff(xt.rows(), xt.cols()), weighted(xt.rows(), xt.cols()),
        log_resp(k, xt.cols()), resp(k, xt.cols()) {}
};

/// E-step: log responsibilities of the mixture into w.log_resp; returns the total
/// log-likelihood. Covariances may be jittered in place (see checked_cholesky()).
double e_step(GaussianMixtureFit& fit, double reg, EmWorkspace& w) {
  const Eigen::Index n = w.xt.cols(), d = w.xt.rows();
  const int k = fit.components();
  for (int j = 0; j < k; ++j) {
    const auto llt = checked_cholesky(fit.covariances[j], reg, "garrt::density::fit_gmm_em");
    w.diff = w.xt.colwise() - fit.means[j];
    llt.matrixL().solveInPlace(w.diff);
    const double c = std::log(fit.weights[j]) - 0.5 * static_cast<double>(d) * kLog2PiGmm -
                     llt.matrixLLT().diagonal().array().log().sum();
    w.log_resp.row(j) = (c - 0.5 * w.diff.colwise().squaredNorm().array()).matrix();
  }
  double total = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    auto col = w.log_resp.col(i);
    const double m = col.maxCoeff();
    const double lse = m + std::log((col.array() - m).exp().sum());
    col.array() -= lse;
    total += lse;
  }
  return total;
}

/// M-step from the responsibilities in w.resp (K × n, columns sum to 1).
void m_step(double reg, EmWorkspace& w, GaussianMixtureFit& fit) {
  const Eigen::Index d = w.xt.rows();
  const int k = static_cast<int>(w.resp.rows());
  fit.weights.assign(k, 0.0);
  fit.means.assign(k, Eigen::VectorXd::Zero(d));
  fit.covariances.assign(k, Eigen::MatrixXd::Zero(d, d));
  double total = 0.0;
  for (int j = 0; j < k; ++j) {
    const double nk = w.resp.row(j).sum() + 10.0 * std::numeric_limits<double>::epsilon();
    fit.weights[j] = nk;
    total += nk;
    fit.means[j].noalias() = w.xt * w.resp.row(j).transpose();
    fit.means[j] /= nk;
    w.diff = w.xt.colwise() - fit.means[j];
    w.weighted = w.diff.array().rowwise() * w.resp.row(j).array();
    Eigen::MatrixXd& cov = fit.covariances[j];
    cov.noalias() = w.weighted * w.diff.transpose();
    cov /= nk;
    cov = 0.5 * (cov + cov.transpose()).eval();
    cov.diagonal().array() += reg;
  }
  for (double& v : fit.weights) v /= total;
}

/// k-means++ seeding (Arthur & Vassilvitskii 2007): K seeds drawn with probability ∝ the squared
/// distance to the nearest seed so far; returns the label (nearest seed) of every row. A seed
/// duplicated among equal points leaves a component empty; the M-step keeps it finite.
template <class URBG>
std::vector<int> kmeans_plus_plus(const Eigen::MatrixXd& data, int k, URBG& g) {
  const Eigen::Index n = data.rows();
  Eigen::MatrixXd centres(k, data.cols());
  std::vector<double> d2(static_cast<std::size_t>(n), std::numeric_limits<double>::infinity());
  centres.row(0) = data.row(static_cast<Eigen::Index>(stats::uniform_index(g, static_cast<std::uint64_t>(n))));
  for (int c = 1; c < k; ++c) {
    double total = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) {
      d2[i] = std::min(d2[i], (data.row(i) - centres.row(c - 1)).squaredNorm());
      total += d2[i];
    }
    Eigen::Index pick = n - 1;
    if (total > 0.0) {
      double u = stats::uniform01(g) * total;
      for (Eigen::Index i = 0; i < n; ++i) {
        u -= d2[i];
        if (u < 0.0) {
          pick = i;
          break;
        }
      }
    } else {
      pick = static_cast<Eigen::Index>(stats::uniform_index(g, static_cast<std::uint64_t>(n)));
    }
    centres.row(c) = data.row(pick);
  }
  // Each point to its nearest seed. No Lloyd iterations: they would pull every restart to the
  // same k-means solution, and the diversity of the starts is what the restarts are for.
  std::vector<int> labels(static_cast<std::size_t>(n), 0);
  for (Eigen::Index i = 0; i < n; ++i) {
    double bd = std::numeric_limits<double>::infinity();
    for (int c = 0; c < k; ++c) {
      const double dd = (data.row(i) - centres.row(c)).squaredNorm();
      if (dd < bd) {
        bd = dd;
        labels[i] = c;
      }
    }
  }
  return labels;
}

void check_gmm_input(const Eigen::MatrixXd& data, const GmmEmOptions& o, const char* where) {
  check_arg(data.rows() >= 1 && data.cols() >= 1, where, "data must have at least one row and one column");
  check_arg(data.allFinite(), where, "data are not finite");
  check_arg(o.restarts >= 1, where, "restarts must be >= 1, got ", o.restarts);
  check_arg(o.max_iterations >= 1, where, "max_iterations must be >= 1, got ", o.max_iterations);
  check_arg(o.tolerance >= 0.0, where, "tolerance must be >= 0, got ", o.tolerance);
  check_arg(std::isfinite(o.covariance_regularisation) && o.covariance_regularisation >= 0.0, where,
            "covariance_regularisation must be finite and >= 0, got ", o.covariance_regularisation);
}

}  // namespace

double gmm_parameter_count(int components, int dimension) {
  const double k = components, d = dimension;
  return (k - 1.0) + k * d + k * d * (d + 1.0) / 2.0;
}

GaussianMixtureFit fit_gmm_em(const Eigen::MatrixXd& data, int components, const GmmEmOptions& options) {
  constexpr const char* kWhere = "garrt::density::fit_gmm_em";
  check_gmm_input(data, options, kWhere);
  const Eigen::Index n = data.rows();
  check_arg(components >= 1 && components <= n, kWhere, "components must be in [1, ", n, "], got ", components);
  const double reg = options.covariance_regularisation;
  const double nd = static_cast<double>(n);
  GaussianMixtureFit best;
  best.log_likelihood = -std::numeric_limits<double>::infinity();
  EmWorkspace w(data, components);
  for (int r = 0; r < options.restarts; ++r) {
    stats::Engine g = stats::make_engine(options.seed, 1000u * static_cast<std::uint64_t>(components) +
                                                           static_cast<std::uint64_t>(r));
    const std::vector<int> labels = kmeans_plus_plus(data, components, g);
    w.resp.setZero();
    for (Eigen::Index i = 0; i < n; ++i) w.resp(labels[i], i) = 1.0;
    GaussianMixtureFit fit;
    m_step(reg, w, fit);
    double ll = e_step(fit, reg, w);
    for (fit.iterations = 0; fit.iterations < options.max_iterations;) {
      w.resp = w.log_resp.array().exp();
      m_step(reg, w, fit);
      ++fit.iterations;
      const double next = e_step(fit, reg, w);
      const bool done = std::abs(next - ll) / nd < options.tolerance;
      ll = next;
      if (done) {
        fit.converged = true;
        break;
      }
    }
    fit.log_likelihood = ll;
    if (ll > best.log_likelihood) best = std::move(fit);
  }
  best.bic = -2.0 * best.log_likelihood + gmm_parameter_count(components, static_cast<int>(data.cols())) * std::log(nd);
  return best;
}

GaussianMixtureFit fit_gmm_bic(const Eigen::MatrixXd& data, const GmmEmOptions& options) {
  constexpr const char* kWhere = "garrt::density::fit_gmm_bic";
  check_gmm_input(data, options, kWhere);
  check_arg(options.max_components >= 1, kWhere, "max_components must be >= 1, got ", options.max_components);
  check_arg(options.threads >= 0, kWhere, "threads must be >= 0, got ", options.threads);
  const int k_max = static_cast<int>(std::min<Eigen::Index>(options.max_components, data.rows()));
  std::vector<GaussianMixtureFit> fits(static_cast<std::size_t>(k_max));
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(k_max));
  std::atomic<int> next{0};
  // Largest K first: they take longest, so the threads finish together.
  const auto work = [&] {
    for (int i = next++; i < k_max; i = next++) {
      const int k = k_max - i;
      try {
        fits[k - 1] = fit_gmm_em(data, k, options);
      } catch (...) {
        errors[k - 1] = std::current_exception();
      }
    }
  };
  const unsigned hardware = std::max(1u, std::thread::hardware_concurrency());
  const int threads = std::min(k_max, options.threads == 0 ? static_cast<int>(hardware) : options.threads);
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  for (const auto& e : errors) {
    if (e) std::rethrow_exception(e);
  }
  GaussianMixtureFit best;
  std::vector<double> bic_by_k;
  for (int k = 1; k <= k_max; ++k) {
    bic_by_k.push_back(fits[k - 1].bic);
    if (k == 1 || fits[k - 1].bic < best.bic) best = std::move(fits[k - 1]);
  }
  best.bic_by_k = std::move(bic_by_k);
  return best;
}

double GaussianMixtureFit::log_pdf(const Eigen::VectorXd& x) const {
  constexpr const char* kWhere = "garrt::density::GaussianMixtureFit::log_pdf";
  check_arg(!weights.empty(), kWhere, "the mixture has no components");
  check_arg(x.size() == means.front().size(), kWhere, "point has dimension ", x.size(), ", the mixture ",
            means.front().size());
  std::vector<double> terms(weights.size());
  for (std::size_t j = 0; j < weights.size(); ++j) {
    const Eigen::LLT<Eigen::MatrixXd> llt(covariances[j]);
    check_arg(llt.info() == Eigen::Success, kWhere, "covariance ", j, " is not positive definite");
    const Eigen::VectorXd z = llt.matrixL().solve(x - means[j]);
    terms[j] = std::log(weights[j]) - 0.5 * static_cast<double>(x.size()) * kLog2PiGmm -
               llt.matrixLLT().diagonal().array().log().sum() - 0.5 * z.squaredNorm();
  }
  const double m = *std::max_element(terms.begin(), terms.end());
  if (!std::isfinite(m)) return m;
  double s = 0.0;
  for (double t : terms) s += std::exp(t - m);
  return m + std::log(s);
}

}  // namespace garrt::density
