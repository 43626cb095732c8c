#pragma once
// simulate(loop, horizon): the loop's signals at every sample, as a trace
// with the columns time, reference, output, command, drive and error.

#include <sloop/loop/run.hpp>

#include <vector>

namespace sloop {

template <class K, int Ny, int Nc, int Nu>
struct trace {
    std::vector<K> time;
    std::vector<vector<K, Ny>> reference, output, error;
    std::vector<vector<K, Nc>> command;
    std::vector<vector<K, Nu>> drive;
    // True when the loop diverged: the trace then ends at the last finite sample.
    bool diverged = false;

    [[nodiscard]] std::size_t size() const { return time.size(); }

    void reserve(std::size_t n) {
        time.reserve(n);
        reference.reserve(n);
        output.reserve(n);
        error.reserve(n);
        command.reserve(n);
        drive.reserve(n);
    }
};

template <class L>
using trace_t = trace<typename L::scalar_type, L::measured, L::commands, L::actuated>;

template <ClosedLoop L>
[[nodiscard]] trace_t<L> simulate(const L& loop, const horizon<double>& h, run_options opt = {}) {
    trace_t<L> tr;
    tr.reserve(static_cast<std::size_t>(h.steps()));
    tr.diverged = !run(
        loop, h,
        [&](const sample_t<L>& s) {
            tr.time.push_back(s.t);
            tr.reference.push_back(s.r);
            tr.output.push_back(s.y);
            tr.command.push_back(s.u);
            tr.drive.push_back(s.v);
            tr.error.push_back(s.e);
        },
        opt);
    return tr;
}

}  // namespace sloop
