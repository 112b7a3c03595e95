#include "lcplan/train/network.h"

#include <cmath>

#include "lcplan/learn/random.h"

namespace lcplan::train {

using learn::UniformIn;

DenseLayer::DenseLayer(int inputs, int outputs, std::mt19937_64& rng)
    : w(outputs, inputs),
      dw(Eigen::MatrixXd::Zero(outputs, inputs)),
      b(Eigen::VectorXd::Zero(outputs)),
      db(Eigen::VectorXd::Zero(outputs)) {
  const double limit = std::sqrt(6.0 / (inputs + outputs));
  for (int i = 0; i < outputs; ++i) {
    for (int j = 0; j < inputs; ++j) w(i, j) = UniformIn(rng, -limit, limit);
  }
}

Eigen::MatrixXd DenseLayer::Forward(const Eigen::MatrixXd& in, bool cache) {
  if (cache) x = in;
  Eigen::MatrixXd out = w * in;
  out.colwise() += b;
  return out;
}

Eigen::MatrixXd DenseLayer::Backward(const Eigen::MatrixXd& d_out) {
  dw.noalias() += d_out * x.transpose();
  db += d_out.rowwise().sum();
  return w.transpose() * d_out;
}

BatchNormLayer::BatchNormLayer(int features)
    : gamma(Eigen::VectorXd::Ones(features)),
      beta(Eigen::VectorXd::Zero(features)),
      dgamma(Eigen::VectorXd::Zero(features)),
      dbeta(Eigen::VectorXd::Zero(features)),
      running_mean(Eigen::VectorXd::Zero(features)),
      running_var(Eigen::VectorXd::Ones(features)) {}

Eigen::MatrixXd BatchNormLayer::Forward(const Eigen::MatrixXd& in, bool training,
                                        bool update_running) {
  if (!training) {
    Eigen::VectorXd s, t;
    EvalAffine(&s, &t);
    Eigen::MatrixXd out = s.asDiagonal() * in;
    out.colwise() += t;
    return out;
  }
  const double n = static_cast<double>(in.cols());
  const Eigen::VectorXd mean = in.rowwise().mean();
  const Eigen::MatrixXd centered = in.colwise() - mean;
  const Eigen::VectorXd var = centered.array().square().rowwise().sum() / n;
  inv_std = (var.array() + eps).rsqrt();
  x_hat = inv_std.asDiagonal() * centered;
  if (update_running) {
    running_mean = (1 - momentum) * running_mean + momentum * mean;
    running_var = (1 - momentum) * running_var + momentum * var * (n / std::max(1.0, n - 1));
  }
  Eigen::MatrixXd out = gamma.asDiagonal() * x_hat;
  out.colwise() += beta;
  return out;
}

Eigen::MatrixXd BatchNormLayer::Backward(const Eigen::MatrixXd& d_out) {
  const double n = static_cast<double>(d_out.cols());
  dgamma += (d_out.array() * x_hat.array()).rowwise().sum().matrix();
  dbeta += d_out.rowwise().sum();
  const Eigen::MatrixXd d_xhat = gamma.asDiagonal() * d_out;
  const Eigen::VectorXd sum_d = d_xhat.rowwise().sum();
  const Eigen::VectorXd sum_dx = (d_xhat.array() * x_hat.array()).rowwise().sum().matrix();
  // dx = inv_std / n * (n dxhat - sum(dxhat) - xhat * sum(dxhat * xhat))
  Eigen::MatrixXd dx = n * d_xhat;
  dx.colwise() -= sum_d;
  dx -= (x_hat.array().colwise() * sum_dx.array()).matrix();
  return (inv_std / n).asDiagonal() * dx;
}

void BatchNormLayer::EvalAffine(Eigen::VectorXd* scale, Eigen::VectorXd* shift) const {
  *scale = gamma.array() * (running_var.array() + eps).rsqrt();
  *shift = beta.array() - scale->array() * running_mean.array();
}

Mlp::Mlp(int inputs, const std::vector<int>& hidden, int outputs, uint64_t seed)
    : inputs_(inputs), outputs_(outputs), hidden_(hidden) {
  std::mt19937_64 rng(seed);
  int width = inputs;
  for (int h : hidden) {
    dense_.emplace_back(width, h, rng);
    norms_.emplace_back(h);
    width = h;
  }
  dense_.emplace_back(width, outputs, rng);
  tanh_out_.resize(hidden.size());
}

Eigen::MatrixXd Mlp::Run(const Eigen::MatrixXd& x, bool training, bool cache, bool update_running) {
  Eigen::MatrixXd a = x;
  for (size_t l = 0; l < hidden_.size(); ++l) {
    a = dense_[l].Forward(a, cache);
    a = norms_[l].Forward(a, training, update_running);
    a = a.array().tanh().matrix();
    if (cache) tanh_out_[l] = a;
  }
  return dense_.back().Forward(a, cache);
}

Eigen::MatrixXd Mlp::Forward(const Eigen::MatrixXd& x, bool training) {
  return Run(x, training, training, training);
}

Eigen::MatrixXd Mlp::ForwardNoUpdate(const Eigen::MatrixXd& x) {
  return Run(x, true, false, false);
}

Eigen::MatrixXd Mlp::Backward(const Eigen::MatrixXd& d_out) {
  Eigen::MatrixXd d = dense_.back().Backward(d_out);
  for (size_t l = hidden_.size(); l-- > 0;) {
    d = (d.array() * (1.0 - tanh_out_[l].array().square())).matrix();
    d = norms_[l].Backward(d);
    d = dense_[l].Backward(d);
  }
  return d;
}

template <typename F>
void Mlp::ForEachArray(F&& fn) {
  for (DenseLayer& d : dense_) {
    fn(d.w.data(), d.dw.data(), d.w.size());
    fn(d.b.data(), d.db.data(), d.b.size());
  }
  for (BatchNormLayer& n : norms_) {
    fn(n.gamma.data(), n.dgamma.data(), n.gamma.size());
    fn(n.beta.data(), n.dbeta.data(), n.beta.size());
  }
}

void Mlp::ZeroGrad() {
  ForEachArray([](double*, double* g, Eigen::Index n) { std::fill(g, g + n, 0.0); });
}

void Mlp::AdamStep(double lr, double beta1, double beta2, double eps) {
  ++adam_t_;
  const double c1 = 1.0 - std::pow(beta1, adam_t_), c2 = 1.0 - std::pow(beta2, adam_t_);
  size_t k = 0;
  ForEachArray([&](double* p, double* g, Eigen::Index n) {
    if (adam_m_.size() <= k) {
      adam_m_.emplace_back(static_cast<size_t>(n), 0.0);
      adam_v_.emplace_back(static_cast<size_t>(n), 0.0);
    }
    std::vector<double>& m = adam_m_[k];
    std::vector<double>& v = adam_v_[k];
    for (Eigen::Index i = 0; i < n; ++i) {
      m[i] = beta1 * m[i] + (1 - beta1) * g[i];
      v[i] = beta2 * v[i] + (1 - beta2) * g[i] * g[i];
      p[i] -= lr * (m[i] / c1) / (std::sqrt(v[i] / c2) + eps);
    }
    ++k;
  });
}

std::vector<v1::DenseLayer> Mlp::Fold() const {
  std::vector<v1::DenseLayer> out;
  for (size_t l = 0; l < dense_.size(); ++l) {
    Eigen::MatrixXd w = dense_[l].w;
    Eigen::VectorXd b = dense_[l].b;
    const bool hidden = l < hidden_.size();
    if (hidden) {
      Eigen::VectorXd s, t;
      norms_[l].EvalAffine(&s, &t);
      w = s.asDiagonal() * w;
      b = (s.array() * b.array() + t.array()).matrix();
    }
    v1::DenseLayer d;
    d.set_inputs(static_cast<uint32_t>(w.cols()));
    d.set_outputs(static_cast<uint32_t>(w.rows()));
    for (Eigen::Index i = 0; i < w.rows(); ++i) {
      for (Eigen::Index j = 0; j < w.cols(); ++j) d.add_weights(w(i, j));
    }
    for (Eigen::Index i = 0; i < b.size(); ++i) d.add_bias(b(i));
    d.set_activation(hidden ? v1::ACTIVATION_TANH : v1::ACTIVATION_IDENTITY);
    out.push_back(std::move(d));
  }
  return out;
}

int Mlp::FoldedParameterCount() const {
  int n = 0;
  for (const DenseLayer& d : dense_) n += static_cast<int>(d.w.size() + d.b.size());
  return n;
}

std::vector<double> Mlp::Parameters() const {
  std::vector<double> out;
  const_cast<Mlp*>(this)->ForEachArray(
      [&](double* p, double*, Eigen::Index n) { out.insert(out.end(), p, p + n); });
  return out;
}

std::vector<double> Mlp::Gradients() const {
  std::vector<double> out;
  const_cast<Mlp*>(this)->ForEachArray(
      [&](double*, double* g, Eigen::Index n) { out.insert(out.end(), g, g + n); });
  return out;
}

void Mlp::SetParameters(const std::vector<double>& values) {
  size_t k = 0;
  ForEachArray([&](double* p, double*, Eigen::Index n) {
    for (Eigen::Index i = 0; i < n && k < values.size(); ++i) p[i] = values[k++];
  });
}

std::vector<double> Mlp::RunningStats() const {
  std::vector<double> out;
  for (const BatchNormLayer& n : norms_) {
    out.insert(out.end(), n.running_mean.data(), n.running_mean.data() + n.running_mean.size());
    out.insert(out.end(), n.running_var.data(), n.running_var.data() + n.running_var.size());
  }
  return out;
}

void Mlp::SetRunningStats(const std::vector<double>& values) {
  size_t k = 0;
  for (BatchNormLayer& n : norms_) {
    for (Eigen::Index i = 0; i < n.running_mean.size() && k < values.size(); ++i) {
      n.running_mean(i) = values[k++];
    }
    for (Eigen::Index i = 0; i < n.running_var.size() && k < values.size(); ++i) {
      n.running_var(i) = values[k++];
    }
  }
}

}  // namespace lcplan::train
