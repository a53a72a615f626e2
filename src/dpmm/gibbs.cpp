// The non-template members of GibbsSampler (gibbs.hpp): construction, the one-component start, the
// scores of a state and the SPD inverse. The draws, templated on the engine, stay in the header.

#include "garrt/dpmm/gibbs.hpp"

#include "garrt/dpmm/summary.hpp"

#include <cmath>
#include <limits>

namespace garrt::dpmm {

GibbsSampler::GibbsSampler(const FitData& data, const FitOptions& options, const KappaPrior& kappa_prior)
    : data_(&data), opt_(options), kprior_(&kappa_prior),
      antipodal_(options.orientation_model == density::OrientationModel::kAntipodalVmf) {
  // The prior of the mean orientations lives in the data (FitData::prior_t); the options must agree.
  check_arg(data.prior_t == (options.mean_prior == MeanPrior::kData ? data.t : 0.0), "garrt::dpmm::GibbsSampler",
            "the data were made under another mean_prior than the options' (", to_string(options.mean_prior), ")");
  const std::size_t n = data.size();
  log_int_.resize(n + 2);
  log_int_[0] = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < log_int_.size(); ++i) log_int_[i] = std::log(static_cast<double>(i));
  aux_.resize(static_cast<std::size_t>(opt_.auxiliary));
  logw_.reserve(64);
  lp_.reserve(64);
  lo_.reserve(64);
}

void GibbsSampler::initialize() {
  const FitData& d = *data_;
  const std::size_t n = d.size();
  state_ = ChainState{};
  ClusterParams p;
  p.mu = Eigen::Vector3d::Zero();
  p.precision = d.cov_inv;
  p.m = d.m0;
  p.kappa = std::max(d.t, 1e-3);
  p.refresh();
  const std::int32_t s = state_.open(p);
  state_.assign.assign(n, s);
  state_.sign.assign(n, 1);
  Cluster& c = state_.cluster(s);
  for (std::size_t i = 0; i < n; ++i) {
    if (antipodal_ && d.m0.dot(d.q[i]) < 0.0) state_.sign[i] = -1;
    c.stats.add(d.y[i], signed_q(i));
  }
  start_hyperparameters();
}

void GibbsSampler::start_hyperparameters() {
  const FitData& d = *data_;
  state_.hyper = Hyper{};
  state_.hyper.lambda.setZero();
  state_.hyper.r = d.cov_inv;
  state_.hyper.w = d.cov;
  state_.hyper.beta = kD;
  state_.hyper.alpha = 1.0;
}

double GibbsSampler::log_likelihood() const {
  const FitData& d = *data_;
  double s = 0.0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    const ClusterParams& p = state_.cluster(state_.assign[i]).params;
    s += p.log_lik_position(d.y[i]) + p.log_lik_orientation(d.q[i], antipodal_);
  }
  return s;
}

double GibbsSampler::log_posterior(double log_lik) const {
  const FitData& d = *data_;
  const Hyper& h = state_.hyper;
  double lp = log_lik;
  const stats::MultivariateNormal<3> mean_prior = stats::MultivariateNormal<3>::from_precision(h.lambda, h.r);
  const stats::Wishart<3> prec_prior(h.beta, inverse_spd(h.beta * h.w));
  const double log_c_t = stats::log_vmf_normalizer(4, data_->prior_t);
  std::vector<int> sizes;
  for (std::int32_t s : state_.active) {
    const Cluster& c = state_.cluster(s);
    lp += mean_prior.log_pdf(c.params.mu) + prec_prior.log_pdf(c.params.precision) + log_c_t +
          data_->prior_t * data_->m0.dot(c.params.m) + kprior_->log_pdf(c.params.kappa);
    sizes.push_back(c.stats.n);
  }
  lp += stats::MultivariateNormal<3>(Eigen::Vector3d::Zero(), d.cov).log_pdf(h.lambda);
  lp += stats::Wishart<3>(kD, inverse_spd(kD * d.cov)).log_pdf(h.r);
  lp += stats::Wishart<3>(kD, d.cov / kD).log_pdf(h.w);
  lp += log_beta_prior(h.beta) + log_alpha_prior(h.alpha);
  lp += log_crp(h.alpha, sizes, static_cast<int>(d.size()));
  return lp;
}

double GibbsSampler::log_prior_component(const ClusterParams& p) const {
  const Hyper& h = state_.hyper;
  return stats::MultivariateNormal<3>::from_precision(h.lambda, h.r).log_pdf(p.mu) +
         stats::Wishart<3>(h.beta, inverse_spd(h.beta * h.w)).log_pdf(p.precision) +
         stats::log_vmf_normalizer(4, data_->prior_t) + data_->prior_t * data_->m0.dot(p.m) +
         kprior_->log_pdf(p.kappa);
}

int GibbsSampler::k_above(std::optional<double> min_weight) const {
  std::vector<int> counts;
  for (std::int32_t s : state_.active) counts.push_back(state_.cluster(s).stats.n);
  int k = 0;
  for (char kept : kept_components(counts, min_weight)) k += kept;
  return k;
}

Eigen::Matrix3d GibbsSampler::inverse_spd(const Eigen::Matrix3d& a) { return dpmm::inverse_spd(a); }

}  // namespace garrt::dpmm
