#pragma once
// The recent past of a few signals, for delayed feedback: a sample (time, every channel's
// value and rate) is appended at every step the integrator accepts, and a value at any
// earlier time is read back by cubic Hermite interpolation between the two samples around
// it. With exact rates the interpolation error is O(h^4) in the step h, the order of the
// Runge-Kutta-Merson integrator; a rate given as NaN is estimated from the samples (the
// three-point difference, O(h^2), so O(h^3) values). Before the first sample the signal is
// the first sample held constant (the past before a run is its initial state); after the
// last, the last held. Samples older than the longest delay (span) are dropped, so the line
// holds span / step samples however long the run.
#include <cstddef>
#include <deque>
#include <vector>

namespace sinew::dynamics {

class DelayLine {
public:
    DelayLine() = default;
    DelayLine(int channels, double span) { reset(channels, span); }

    // Empties the line and sets its shape: channels signals, read at most span seconds back.
    void reset(int channels, double span);
    void clear();

    int channels() const { return channels_; }
    double span() const { return span_; }
    bool empty() const { return times_.empty(); }
    size_t size() const { return times_.size(); }
    double firstTime() const { return times_.front(); }
    double lastTime() const { return times_.back(); }

    // Appends the sample at time t (values and rates: one per channel; rates may be null or
    // hold NaN: estimated). A t at or before the last sample first drops the samples at or
    // after it (the trajectory was taken back).
    void append(double t, const double* values, const double* rates);

    // Channel c's value at time t.
    double value(int c, double t) const;

private:
    double estimatedRate(int c, double t, double v) const;

    int channels_ = 0;
    double span_ = 0;
    std::deque<double> times_;
    std::deque<double> data_;  // per sample, per channel: value, rate
};

}  // namespace sinew::dynamics
