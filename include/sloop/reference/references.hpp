#pragma once
// Reference signals. All are zero before t = 0 (a loop starts at rest), so a
// reference that is non-zero at t = 0 is a step there. Piecewise-constant ones
// (step, pwm) also say when they next change, and walk their constant
// segments by index (segments()), which exact cost integrals use: an edge is
// computed once, from the integer period index, and value(t) agrees with it.

#include <sloop/blocks/static_blocks.hpp>
#include <sloop/core/concepts.hpp>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

namespace sloop {

// One constant piece of a piecewise-constant reference: `value` on
// [start, end); end is +inf for the last piece.
template <class S>
struct reference_segment {
    S start;
    S end;
    S value;
};

template <class S>
struct step;

// The segments of a step, from t = 0 on (it holds a copy: three numbers).
template <class S>
class step_segments {
public:
    explicit step_segments(const step<S>& s);
    [[nodiscard]] reference_segment<S> next();

private:
    S amplitude_, time_, offset_;
    int index_ = 0;
};

template <class S>
struct step {
    using scalar_type = S;
    S amplitude = S(1);
    S time = S(0);  // when the step happens
    S offset = S(0);

    [[nodiscard]] S value(S t) const {
        if (t < S(0)) return S(0);
        return t >= time ? offset + amplitude : offset;
    }
    // First instant strictly after t at which the value jumps (+inf if none).
    [[nodiscard]] S next_change(S t) const {
        if (t < S(0) && S(0) < time) return S(0);
        return t < time ? time : std::numeric_limits<S>::infinity();
    }
    // The constant pieces in order: [0, time) at offset (when time > 0),
    // then [time, +inf) at offset + amplitude.
    [[nodiscard]] step_segments<S> segments() const { return step_segments<S>(*this); }

    // Called once where a loop or a cost is built (closed_loop, run, exact_ise).
    void validate() const {
        detail::require_finite("step", "amplitude", amplitude, "a finite value");
        detail::require_finite("step", "offset", offset, "a finite value");
        detail::require_finite("step", "time", time, "a finite value (the instant of the step, s)");
    }
};

template <class S>
step_segments<S>::step_segments(const step<S>& s) : amplitude_(s.amplitude), time_(s.time), offset_(s.offset) {}

template <class S>
reference_segment<S> step_segments<S>::next() {
    const S inf = std::numeric_limits<S>::infinity();
    const S high = offset_ + amplitude_;
    // A step at or before t = 0, or one that does not change the level, is
    // a single piece from t = 0 on.
    const bool two = time_ > S(0) && high != offset_;
    const int i = index_++;
    if (two && i == 0) return {S(0), time_, offset_};
    if (two && i == 1) return {time_, inf, high};
    if (i == 0) return {S(0), inf, time_ > S(0) ? offset_ : high};
    return {inf, inf, high};  // past the last piece: nothing more
}

template <class S>
struct pwm;

// The segments of a pwm, from t = 0 on: each edge from its period index.
// It refers to the pwm (no copy of the duty sequence), which must outlive it.
template <class S>
class pwm_segments {
public:
    explicit pwm_segments(const pwm<S>& p);
    [[nodiscard]] reference_segment<S> next();

private:
    const pwm<S>* p_;
    long long k_ = 0;  // the elementary piece where the current segment begins
    int half_ = 0;
    S start_ = S(0);
    bool done_ = false;
};

// High (offset + amplitude) for the first `duty` fraction of each period,
// low (offset) for the rest, starting high at t = 0. A non-empty
// duty_sequence replaces `duty`: period k uses duty_sequence[k % size],
// which is the paper's duty-cycle PWM (its Fig. 13).
//
// Period k has two elementary pieces: high on [k / f, (k + d_k) / f) and
// low on [(k + d_k) / f, (k + 1) / f), either possibly empty. Those two
// expressions, evaluated on the integer k, are the only edge times there
// are: value(t) locates t among them, next_change and segments() return
// them. (Evaluating t * f at an edge can round below k + d_k and put the
// edge instant on the wrong level.)
template <class S>
struct pwm {
    using scalar_type = S;
    S amplitude = S(1);
    S frequency = S(1);  // Hz
    S duty = S(0.5);     // fraction of the period spent high, in [0, 1]
    S offset = S(0);
    std::vector<S> duty_sequence{};

    [[nodiscard]] S duty_of_period(long long k) const {
        if (duty_sequence.empty()) return duty;
        const auto n = static_cast<long long>(duty_sequence.size());
        // one division for the periods t >= 0 has (the value(t) path), two before
        return duty_sequence[static_cast<std::size_t>(k >= 0 ? k % n : ((k % n) + n) % n)];
    }

    // The edges, from the integer period index: period k begins at
    // period_start(k) and falls at period_fall(k).
    [[nodiscard]] S period_start(long long k) const { return S(k) / frequency; }
    [[nodiscard]] S period_fall(long long k) const { return (S(k) + duty_of_period(k)) / frequency; }

    [[nodiscard]] S value(S t) const {
        if (t < S(0)) return S(0);
        return locate(t).half == 0 ? offset + amplitude : offset;
    }

    // First instant strictly after t at which the value jumps (+inf if none):
    // the start of the next segment segments() walks.
    [[nodiscard]] S next_change(S t) const {
        if (t < S(0)) return S(0);
        const piece p = locate(t);
        return find_change(p.k, p.half).start;
    }

    [[nodiscard]] pwm_segments<S> segments() const& { return pwm_segments<S>(*this); }
    void segments() const&& = delete;  // the walker would outlive a temporary pwm

    // Called once where a loop or a cost is built (closed_loop, run, exact_ise).
    void validate() const {
        detail::require_finite("pwm", "amplitude", amplitude, "a finite value");
        detail::require_finite("pwm", "offset", offset, "a finite value");
        if (!(frequency > S(0)) || !is_finite(frequency))
            throw detail::parameter_error("pwm", "frequency", value_of(frequency), "a finite value > 0 (Hz)");
        if (!(duty >= S(0) && duty <= S(1)))
            throw detail::parameter_error("pwm", "duty", value_of(duty), "a value in [0, 1]");
        for (std::size_t i = 0; i < duty_sequence.size(); ++i)
            if (!(duty_sequence[i] >= S(0) && duty_sequence[i] <= S(1)))
                throw detail::parameter_error("pwm", "duty_sequence[" + std::to_string(i) + "]",
                                              value_of(duty_sequence[i]), "a value in [0, 1]");
    }

    // An elementary piece: period k, half 0 (high) or 1 (low).
    struct piece {
        long long k;
        int half;
    };
    struct change {
        S start;  // +inf when the level never changes again
        piece at;
    };

    [[nodiscard]] S piece_begin(piece p) const { return p.half == 0 ? period_start(p.k) : period_fall(p.k); }
    [[nodiscard]] S piece_end(piece p) const { return p.half == 0 ? period_fall(p.k) : period_start(p.k + 1); }

    // The elementary piece holding t >= 0.
    [[nodiscard]] piece locate(S t) const {
        using std::floor;
        // Beyond 2^52 periods (in double) k / f no longer separates consecutive edges.
        constexpr int bits = std::numeric_limits<S>::digits < 53 ? std::numeric_limits<S>::digits : 53;
        constexpr double max_periods = static_cast<double>(1LL << (bits - 1));
        const S periods = t * frequency;
        if (!(value_of(periods) < max_periods)) [[unlikely]]
            unresolved_time(value_of(t));
        const S whole = floor(periods);
        auto k = static_cast<long long>(whole);
        // Fast path, the per-sample one: t * f and the edges k / f and
        // (k + d) / f each carry at most two roundings, so farther than 4 eps
        // (k + 2) from every edge in units of periods, t * f decides as the
        // edges do.
        const S frac = periods - whole;  // exact
        const S d = duty_of_period(k);
        const S margin = S(4) * std::numeric_limits<S>::epsilon() * (whole + S(2));
        if (frac >= margin && frac <= S(1) - margin && (frac < d - margin || frac >= d + margin))
            return {k, frac < d ? 0 : 1};
        // Near an edge: settle k on the edges themselves (t * f and k / f
        // round differently; one step at most, bounded for safety).
        for (int i = 0; i < 4 && k > 0 && period_start(k) > t; ++i) --k;
        for (int i = 0; i < 4 && period_start(k + 1) <= t; ++i) ++k;
        return {k, t < period_fall(k) ? 0 : 1};
    }

    // Out of line: the message is built only on the throwing path, and the
    // per-sample value(t) stays small enough to inline.
    [[noreturn]] static void unresolved_time(double t) {
        throw detail::parameter_error("pwm", "t", t,
                                      "a finite time with t * frequency below 2^52 periods (2^23 in float), "
                                      "where the period index is exact");
    }

    // True when the signal never changes level from t = 0 on: every period
    // high, or every period low, or both levels equal.
    [[nodiscard]] bool constant_level() const {
        if (offset + amplitude == offset) return true;
        bool all_high = true, all_low = true;
        auto see = [&](S d) {
            all_high = all_high && d >= S(1);
            all_low = all_low && d <= S(0);
        };
        if (duty_sequence.empty())
            see(duty);
        else
            for (S d : duty_sequence) see(d);
        return all_high || all_low;
    }

    // The first non-empty elementary piece after p whose level differs from
    // p's. The pattern repeats every size(duty_sequence) periods, so a change
    // is found within that many periods plus one; past that (only when
    // rounding swallows a pulse a few ulps wide) the level is taken as held.
    [[nodiscard]] change find_change(long long k, int half) const {
        const S inf = std::numeric_limits<S>::infinity();
        if (constant_level()) return {inf, {k, half}};
        const long long periods = static_cast<long long>(duty_sequence.size()) + 2;
        piece q{k, half};
        for (long long i = 0; i < 2 * periods; ++i) {
            q = q.half == 0 ? piece{q.k, 1} : piece{q.k + 1, 0};
            if (q.half != half && piece_begin(q) < piece_end(q)) return {piece_begin(q), q};
        }
        return {inf, q};
    }
};

template <class S>
pwm_segments<S>::pwm_segments(const pwm<S>& p) : p_(&p) {
    // The first segment begins with the first non-empty piece of period 0
    // (a zero first duty starts the signal low).
    const typename pwm<S>::piece high{0, 0};
    if (!(p.piece_begin(high) < p.piece_end(high))) half_ = 1;
}

template <class S>
reference_segment<S> pwm_segments<S>::next() {
    const S inf = std::numeric_limits<S>::infinity();
    const S level = half_ == 0 ? p_->offset + p_->amplitude : p_->offset;
    if (done_) return {inf, inf, level};
    const auto c = p_->find_change(k_, half_);
    const reference_segment<S> s{start_, c.start, level};
    if (!(c.start < inf)) {
        done_ = true;
    } else {
        start_ = c.start;
        k_ = c.at.k;
        half_ = c.at.half;
    }
    return s;
}

// Symmetric triangle from offset (t = 0) up to offset + amplitude at half a
// period and back: continuous at t = 0, like a ramp-up experiment.
template <class S>
struct triangle {
    using scalar_type = S;
    S amplitude = S(1);
    S frequency = S(1);
    S offset = S(0);

    [[nodiscard]] S value(S t) const {
        using std::abs;
        using std::floor;
        if (t < S(0)) return S(0);
        const S p = t * frequency;
        const S phase = p - floor(p);
        return offset + amplitude * (S(1) - abs(S(2) * phase - S(1)));
    }

    void validate() const {
        detail::require_finite("triangle", "amplitude", amplitude, "a finite value");
        detail::require_finite("triangle", "offset", offset, "a finite value");
        if (!(frequency > S(0)) || !is_finite(frequency))
            throw detail::parameter_error("triangle", "frequency", value_of(frequency), "a finite value > 0 (Hz)");
    }
};

template <class S>
struct sine {
    using scalar_type = S;
    S amplitude = S(1);
    S frequency = S(1);
    S phase = S(0);  // radians
    S offset = S(0);

    [[nodiscard]] S value(S t) const {
        using std::sin;
        if (t < S(0)) return S(0);
        return offset + amplitude * sin(S(2) * std::numbers::pi_v<S> * frequency * t + phase);
    }

    void validate() const {
        detail::require_finite("sine", "amplitude", amplitude, "a finite value");
        detail::require_finite("sine", "offset", offset, "a finite value");
        detail::require_finite("sine", "phase", phase, "a finite value (radians)");
        if (!(frequency > S(0)) || !is_finite(frequency))
            throw detail::parameter_error("sine", "frequency", value_of(frequency), "a finite value > 0 (Hz)");
    }
};

template <class R>
concept PiecewiseConstantReference = Reference<R> && requires(const R& r, scalar_t<R> t) {
    { r.next_change(t) } -> std::convertible_to<scalar_t<R>>;
};

// A piecewise-constant reference that walks its own segments by index.
template <class R>
concept SegmentedReference = PiecewiseConstantReference<R> && requires(const R& r) {
    { r.segments().next() } -> std::same_as<reference_segment<scalar_t<R>>>;
};

// The segments of a reference that only offers value(t) and next_change(t)
// (a user's own type): each piece's level is read at its midpoint, never at
// the edge, where the reference's own rounding may still see the old level.
template <PiecewiseConstantReference R>
class generic_segments {
public:
    using S = scalar_t<R>;
    explicit generic_segments(const R& r) : r_(&r) {}

    [[nodiscard]] reference_segment<S> next() {
        using std::abs;
        const S inf = std::numeric_limits<S>::infinity();
        if (done_) return {inf, inf, S(r_->value(t_))};
        const S end = S(r_->next_change(t_));
        if (!(end > t_))
            throw std::domain_error("reference segments: next_change(t) = " + detail::format_number(value_of(end)) +
                                    " at t = " + detail::format_number(value_of(t_)) +
                                    ", expected a time strictly after t");
        S probe = t_ + (end - t_) / S(2);
        if (!(end < inf)) probe = t_ + std::max(S(1), abs(t_));
        if (!(probe > t_ && probe < end)) probe = t_;  // a piece one ulp wide
        const reference_segment<S> s{t_, end, S(r_->value(probe))};
        if (end < inf)
            t_ = end;
        else
            done_ = true;
        return s;
    }

private:
    const R* r_;
    S t_ = S(0);
    bool done_ = false;
};

// The segment walker of any piecewise-constant reference, from t = 0 on:
// its own when it has one, the generic one otherwise.
template <PiecewiseConstantReference R>
[[nodiscard]] auto segments_of(const R& r) {
    if constexpr (SegmentedReference<R>)
        return r.segments();
    else
        return generic_segments<R>(r);
}
template <PiecewiseConstantReference R>
void segments_of(const R&&) = delete;  // the walker may refer to the reference: not to a temporary

}  // namespace sloop
