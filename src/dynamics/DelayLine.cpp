#include "sinew/dynamics/DelayLine.h"

#include <algorithm>
#include <cmath>

#include "sinew/Assert.h"

namespace sinew::dynamics {

void DelayLine::reset(int channels, double span) {
    channels_ = std::max(0, channels);
    span_ = std::max(0.0, span);
    clear();
}

void DelayLine::clear() {
    times_.clear();
    data_.clear();
    // Gives the memory of a long run back (a deque keeps its blocks otherwise).
    times_.shrink_to_fit();
    data_.shrink_to_fit();
}

double DelayLine::estimatedRate(int c, double t, double v) const {
    const size_t n = times_.size();
    const size_t w = 2 * static_cast<size_t>(channels_);
    if (n == 0) return 0;
    const double t1 = times_[n - 1], f1 = data_[(n - 1) * w + 2 * c];
    const double h2 = t - t1;
    if (n == 1) return (v - f1) / h2;
    // The three-point backward difference on an uneven grid, second order.
    const double t0 = times_[n - 2], f0 = data_[(n - 2) * w + 2 * c];
    const double h1 = t1 - t0;
    return f0 * h2 / (h1 * (h1 + h2)) - f1 * (h1 + h2) / (h1 * h2) +
           v * (h1 + 2 * h2) / (h2 * (h1 + h2));
}

void DelayLine::append(double t, const double* values, const double* rates) {
    if (!std::isfinite(t)) return;
    const size_t w = 2 * static_cast<size_t>(channels_);
    while (!times_.empty() && times_.back() >= t) {
        times_.pop_back();
        data_.resize(data_.size() - w);
    }
    for (int c = 0; c < channels_; ++c) {
        double r = rates ? rates[c] : std::nan("");
        if (!std::isfinite(r)) r = estimatedRate(c, t, values[c]);
        data_.push_back(values[c]);
        data_.push_back(r);
    }
    times_.push_back(t);
    SINEW_ASSERT(data_.size() == times_.size() * w,
                 "a delay line holds a value and a rate per channel for every sample");
    // Keep one sample at or before t - span: enough to read back span seconds.
    while (times_.size() > 2 && times_[1] <= t - span_) {
        times_.pop_front();
        data_.erase(data_.begin(), data_.begin() + static_cast<std::ptrdiff_t>(w));
    }
}

double DelayLine::value(int c, double t) const {
    const size_t w = 2 * static_cast<size_t>(channels_);
    const size_t n = times_.size();
    if (n == 0 || c < 0 || c >= channels_) return std::nan("");
    if (!(t > times_.front())) return data_[2 * c];
    if (!(t < times_.back())) return data_[(n - 1) * w + 2 * c];
    const size_t b =
        static_cast<size_t>(std::upper_bound(times_.begin(), times_.end(), t) - times_.begin());
    const size_t a = b - 1;
    const double ta = times_[a], h = times_[b] - ta, s = (t - ta) / h;
    const double fa = data_[a * w + 2 * c], ra = data_[a * w + 2 * c + 1];
    const double fb = data_[b * w + 2 * c], rb = data_[b * w + 2 * c + 1];
    const double s2 = s * s, s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * fa + (s3 - 2 * s2 + s) * h * ra + (-2 * s3 + 3 * s2) * fb +
           (s3 - s2) * h * rb;
}

}  // namespace sinew::dynamics
