// Time functions of transient loads (transient_integrator.h: LoadChannels).
#include <fmt/format.h>

#include <algorithm>
#include <limits>

#include "flexrom/core/transient_integrator.h"

namespace flexrom::core {

double LoadChannels::end_time() const { return std::numeric_limits<double>::infinity(); }

SampledChannels::SampledChannels(Eigen::VectorXd times, Eigen::MatrixXd samples)
    : times_(std::move(times)), samples_(std::move(samples)) {
  if (times_.size() < 2) throw InputError("sampled load: at least two time samples are needed");
  if (samples_.cols() != times_.size())
    throw InputError(fmt::format("sampled load: {} time samples but {} columns of values", times_.size(),
                                 samples_.cols()));
  interval_ = std::numeric_limits<double>::infinity();
  for (long k = 1; k < times_.size(); ++k) {
    double d = times_[k] - times_[k - 1];
    if (!(d > 0)) throw InputError(fmt::format("sampled load: times must increase (sample {} at {} after {})", k,
                                               times_[k], times_[k - 1]));
    interval_ = std::min(interval_, d);
  }
}

void SampledChannels::values(double t, Eigen::VectorXd& c) const {
  const long n = times_.size();
  // Round-off at the ends (t = t_end computed as a sum of steps) is clamped; the integrator checks
  // the record covers the run before it starts.
  const double slack = 1e-9 * interval_;
  if (t < times_[0] - slack || t > times_[n - 1] + slack)
    throw InputError(fmt::format("sampled load: t = {} is outside the record [{}, {}]", t, times_[0], times_[n - 1]));
  t = std::clamp(t, times_[0], times_[n - 1]);
  long k = long(std::upper_bound(times_.data(), times_.data() + n, t) - times_.data()) - 1;
  k = std::clamp(k, 0L, n - 2);
  const double w = (t - times_[k]) / (times_[k + 1] - times_[k]);
  c = (1 - w) * samples_.col(k) + w * samples_.col(k + 1);
}

void FunctionChannels::values(double t, Eigen::VectorXd& c) const {
  c.resize(long(f_.size()));
  for (size_t k = 0; k < f_.size(); ++k) c[long(k)] = f_[k](t);
}

}  // namespace flexrom::core
