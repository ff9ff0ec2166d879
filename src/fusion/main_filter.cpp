#include <fednav/fusion/main_filter.hpp>

#include <fednav/core/error.hpp>

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

namespace fednav::fusion {
namespace {

// Renormalises factors to sum 1 after lifting each to `floor`.
std::vector<double> normalise(std::vector<double> beta, double floor) {
  double sum = 0.0;
  for (double& b : beta) {
    if (!std::isfinite(b)) b = floor;
    b = std::max(b, floor);
    sum += b;
  }
  for (double& b : beta) b /= sum;
  return beta;
}

FusedEstimate pass_through(const LocalEstimate& only) { return {only.x, only.P, {1.0}, true}; }

// Carlson 1990: the master fuses by information; β_i are fixed.
class ClassicMainFilter final : public MainFilter {
 public:
  ClassicMainFilter(const MainFilterConfig& config, bool reset) : config_(config), reset_(reset) {}
  FusedEstimate fuse(const std::vector<LocalEstimate>& inputs) override {
    FusedEstimate out = inputs.size() == 1 ? pass_through(inputs[0])
                                           : information_fusion(inputs, std::vector<double>(inputs.size(), 1.0));
    std::vector<double> beta;
    for (const auto& in : inputs) beta.push_back(nominal_beta(in.id));
    out.beta = normalise(beta, 0.0);
    out.reset = reset_;
    return out;
  }
  [[nodiscard]] double nominal_beta(SubFilterKind id) const override {
    return id == SubFilterKind::kLidar ? config_.classic_beta_lidar : 1.0 - config_.classic_beta_lidar;
  }

 private:
  MainFilterConfig config_;
  bool reset_;
};

// Minimum-variance fusion with each covariance inflated by its sub-filter's innovation statistics
// s_i = max(1, mean NIS/m): a sub-filter whose innovations are larger than its covariance predicts
// gets less weight; β_i are the information shares over the share states (the position; see the
// hybrid below), used to split the process noise of the next interval. The sub-filters keep their
// own covariances (no reset), so a state that only one sub-filter observes keeps its information
// there.
class AdaptiveMainFilter final : public MainFilter {
 public:
  AdaptiveMainFilter(const MainFilterConfig& config, std::vector<int> share_states)
      : config_(config), share_states_(std::move(share_states)) {}
  FusedEstimate fuse(const std::vector<LocalEstimate>& inputs) override {
    if (inputs.size() == 1) {
      FusedEstimate one = pass_through(inputs[0]);
      one.reset = false;
      return one;
    }
    std::vector<double> scale;
    for (const auto& in : inputs) scale.push_back(std::max(1.0, in.innovation_ratio));
    FusedEstimate out = information_fusion(inputs, scale, share_states_);
    out.beta = normalise(out.beta, config_.min_beta);
    out.reset = false;
    return out;
  }
  [[nodiscard]] double nominal_beta(SubFilterKind /*id*/) const override { return 0.5; }

 private:
  MainFilterConfig config_;
  std::vector<int> share_states_;
};

// The hybrid filter, corrected (docs/fusion.md, "hybrid"): eq. 18 X = a X̂₁ + b X̂₂ with a + b = I
// read as matrix weights, chosen by minimum variance, a_i = P_g (s_i P_i)⁻¹ with
// P_g⁻¹ = Σ (s_i P_i)⁻¹; s_i ≥ 1 is each sub-filter's innovation-covariance scale estimated by
// weighted least squares over its last k innovations (recent ones weigh more, the role eq. 19 gives
// its window), so a degrading sensor loses weight. β_i, the sub-filters' shares of the position
// information (the trace of a_i over the position states), floored at min_beta, are the dynamic
// information-distribution factors of the fusion reset P_i = P_g/β_i, Q_i = Q/β_i. Why the
// position and not every state (tr(a_i)/n): a VO filter holds most of the information on velocity,
// attitude and biases, so its share of all states pushed the LiDAR's β to the floor, and a LiDAR
// filter reset to 20x the fused covariance each epoch could no longer tell its drift states from
// the INS errors (bench_fusion with a precise VO: hybrid 2.3–3.2x the centralised EKF; docs/fusion.md).
class HybridMainFilter final : public MainFilter {
 public:
  HybridMainFilter(const MainFilterConfig& config, std::vector<int> share_states)
      : config_(config), share_states_(std::move(share_states)) {}
  FusedEstimate fuse(const std::vector<LocalEstimate>& inputs) override {
    if (inputs.size() == 1) return pass_through(inputs[0]);
    std::vector<double> scale;
    for (const auto& in : inputs)
      scale.push_back(std::isfinite(in.innovation_scale) ? std::max(1.0, in.innovation_scale) : 1.0);
    FusedEstimate out = information_fusion(inputs, scale, share_states_);
    out.beta = normalise(out.beta, config_.min_beta);
    out.reset = true;
    return out;
  }
  [[nodiscard]] double nominal_beta(SubFilterKind /*id*/) const override { return 0.5; }

 private:
  MainFilterConfig config_;
  std::vector<int> share_states_;
};

// eqs. 18–19 as printed: X = Σ a_i X̂_i with Σ a_i = 1, the a_i minimising
//   Σ_t w_t ‖X_INS(t) − Σ_i a_i X̂_i(t)‖²  over the last k epochs, w_t = decay^(age).
// With X̂_i = X_INS − δx̂_i (the INS corrected by sub-filter i) the residual is Σ_i a_i δx̂_i, so
// the weights minimise the size of the fused correction. That is ill-posed as an accuracy
// criterion (it favours the sub-filter that corrects least, and is degenerate when the corrections
// agree); it is implemented as printed, each state scaled by the fused standard deviation so that
// metres and radians can be summed, with the constrained least-squares solution
//   a = M⁻¹ 1 / (1ᵀ M⁻¹ 1),   M_ij = Σ_t w_t (D δx̂_i)ᵀ (D δx̂_j),
// regularised by 1e-9 tr(M), floored at min_beta and renormalised; a degenerate M keeps the
// previous weights. a_i are the dynamic information-distribution factors β_i: the sub-filters are
// reset to P_i = P_g/β_i, Q_i = Q/β_i. The fused covariance a²P₁ + b²P₂ treats the estimates as
// independent.
class PaperWlsMainFilter final : public MainFilter {
 public:
  explicit PaperWlsMainFilter(const MainFilterConfig& config) : config_(config) {}
  FusedEstimate fuse(const std::vector<LocalEstimate>& inputs) override {
    if (inputs.size() == 1) {
      history_.clear();
      return pass_through(inputs[0]);
    }
    std::vector<SubFilterKind> ids;
    for (const auto& in : inputs) ids.push_back(in.id);
    if (ids != ids_) {
      history_.clear();
      ids_ = ids;
      weights_.assign(inputs.size(), 1.0 / static_cast<double>(inputs.size()));
    }
    const int n = static_cast<int>(inputs[0].x.size());
    const int m = static_cast<int>(inputs.size());
    Eigen::VectorXd variance = Eigen::VectorXd::Zero(n);
    for (const auto& in : inputs) variance += in.P.diagonal();
    const Eigen::VectorXd D = (variance / m).cwiseMax(1e-30).cwiseSqrt().cwiseInverse();
    Eigen::MatrixXd epoch(n, m);
    for (int i = 0; i < m; ++i) epoch.col(i) = D.cwiseProduct(inputs[i].x);
    history_.push_back(epoch);
    while (static_cast<int>(history_.size()) > std::max(1, config_.wls_window)) history_.pop_front();

    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(m, m);
    double w = 1.0;
    for (auto it = history_.rbegin(); it != history_.rend(); ++it, w *= config_.wls_decay) {
      M += w * it->transpose() * *it;
    }
    M.diagonal().array() += 1e-9 * std::max(M.trace(), 1e-300);
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(M);
    const Eigen::VectorXd y = ldlt.solve(Eigen::VectorXd::Ones(m));
    const double denom = y.sum();
    if (ldlt.info() == Eigen::Success && std::isfinite(denom) && std::abs(denom) > 1e-300) {
      std::vector<double> a(m);
      for (int i = 0; i < m; ++i) a[i] = y[i] / denom;
      weights_ = normalise(a, config_.min_beta);
    }
    FusedEstimate out;  // eq. 18
    out.x = Eigen::VectorXd::Zero(n);
    out.P = Eigen::MatrixXd::Zero(n, n);
    for (int i = 0; i < m; ++i) {
      out.x += weights_[i] * inputs[i].x;
      out.P += weights_[i] * weights_[i] * inputs[i].P;  // independent estimates
    }
    out.beta = weights_;
    out.reset = true;
    return out;
  }
  [[nodiscard]] double nominal_beta(SubFilterKind /*id*/) const override { return 0.5; }

 private:
  MainFilterConfig config_;
  std::vector<SubFilterKind> ids_;
  std::vector<double> weights_;
  std::deque<Eigen::MatrixXd> history_;
};

}  // namespace

MainFilterMode parse_main_filter_mode(const std::string& name) {
  for (const MainFilterMode mode : all_main_filter_modes()) {
    if (to_string(mode) == name) return mode;
  }
  throw Error("unknown main-filter mode '" + name +
              "' (valid: paper-wls, hybrid, classic, classic-no-reset, adaptive, centralized)");
}

std::string to_string(MainFilterMode mode) {
  switch (mode) {
    case MainFilterMode::kPaperWls:
      return "paper-wls";
    case MainFilterMode::kClassic:
      return "classic";
    case MainFilterMode::kClassicNoReset:
      return "classic-no-reset";
    case MainFilterMode::kAdaptive:
      return "adaptive";
    case MainFilterMode::kCentralized:
      return "centralized";
    case MainFilterMode::kHybrid:
      return "hybrid";
  }
  return "unknown";
}

std::vector<MainFilterMode> all_main_filter_modes() {
  return {MainFilterMode::kPaperWls,       MainFilterMode::kHybrid,   MainFilterMode::kClassic,
          MainFilterMode::kClassicNoReset, MainFilterMode::kAdaptive, MainFilterMode::kCentralized};
}

std::unique_ptr<MainFilter> make_main_filter(MainFilterMode mode, const MainFilterConfig& config,
                                             std::vector<int> share_states) {
  if (!(config.classic_beta_lidar > 0.0 && config.classic_beta_lidar < 1.0)) {
    throw Error("main filter: classic_beta_lidar must be in (0, 1)");
  }
  if (!(config.wls_decay > 0.0 && config.wls_decay <= 1.0) || config.wls_window < 1) {
    throw Error("main filter: wls_decay must be in (0, 1] and wls_window at least 1");
  }
  if (!(config.min_beta >= 0.0 && config.min_beta < 0.5)) throw Error("main filter: min_beta must be in [0, 0.5)");
  if (!(config.hybrid_consistency_probability > 0.0 && config.hybrid_consistency_probability < 1.0)) {
    throw Error("main filter: hybrid_consistency_probability must be in (0, 1)");
  }
  switch (mode) {
    case MainFilterMode::kPaperWls:
      return std::make_unique<PaperWlsMainFilter>(config);
    case MainFilterMode::kClassic:
      return std::make_unique<ClassicMainFilter>(config, true);
    case MainFilterMode::kClassicNoReset:
      return std::make_unique<ClassicMainFilter>(config, false);
    case MainFilterMode::kAdaptive:
      return std::make_unique<AdaptiveMainFilter>(config, std::move(share_states));
    case MainFilterMode::kHybrid:
      return std::make_unique<HybridMainFilter>(config, std::move(share_states));
    case MainFilterMode::kCentralized:
      break;
  }
  throw Error("main filter: the centralized mode has no main filter (the navigator runs one EKF)");
}

FusedEstimate information_fusion(const std::vector<LocalEstimate>& inputs, const std::vector<double>& scale,
                                 const std::vector<int>& share_states) {
  const int n = static_cast<int>(inputs.at(0).x.size());
  for (int k : share_states) {
    if (k < 0 || k >= n) {
      throw Error("information fusion: share state " + std::to_string(k) + " outside the " + std::to_string(n) +
                  " common states");
    }
  }
  Eigen::MatrixXd Y = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd y = Eigen::VectorXd::Zero(n);
  std::vector<Eigen::MatrixXd> Yi;
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(inputs[i].P);
    Yi.push_back(ldlt.solve(I) / scale[i]);
    Y += Yi.back();
    y += Yi.back() * inputs[i].x;
  }
  Y = 0.5 * (Y + Y.transpose()).eval();
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(Y);
  FusedEstimate out;
  out.P = ldlt.solve(I);
  out.P = 0.5 * (out.P + out.P.transpose()).eval();
  out.x = out.P * y;
  for (const auto& Yk : Yi) {
    const Eigen::MatrixXd share = Yk * out.P;  // Σ_i share = I
    if (share_states.empty()) {
      out.beta.push_back(share.trace() / n);
    } else {
      double sum = 0.0;
      for (int k : share_states) sum += share(k, k);
      out.beta.push_back(sum / static_cast<double>(share_states.size()));
    }
  }
  return out;
}

}  // namespace fednav::fusion
