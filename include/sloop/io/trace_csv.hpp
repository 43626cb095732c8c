#pragma once
// A simulated trace as CSV: t, r, y, u, v, e (components numbered when a
// signal has more than one). Written for anything shaped like sloop::trace
// (loop/simulate), so that io stays below the layers that run loops.

#include <sloop/io/csv.hpp>

#include <string>
#include <type_traits>
#include <vector>

namespace sloop {

// The members write_csv reads: a time series and five series of fixed-size
// vectors, one entry per sample.
template <class T>
concept TraceLike = requires(const T& tr) {
    tr.time.size();
    tr.reference.size();
    tr.output.size();
    tr.command.size();
    tr.drive.size();
    tr.error.size();
};

template <TraceLike Trace>
void write_csv(const std::string& path, const Trace& tr) {
    std::vector<std::string> names{"t"};
    std::vector<std::vector<double>> cols(1);
    for (const auto& t : tr.time) cols[0].push_back(value_of(t));
    auto add = [&](const std::string& base, const auto& series) {
        using sample = typename std::remove_cvref_t<decltype(series)>::value_type;
        constexpr int n = sample::RowsAtCompileTime;
        static_assert(n > 0, "write_csv: the signals of a trace are fixed-size vectors");
        for (int i = 0; i < n; ++i) {
            names.push_back(n == 1 ? base : base + std::to_string(i + 1));
            std::vector<double> c;
            c.reserve(series.size());
            for (const auto& s : series) c.push_back(value_of(s(i)));
            cols.push_back(std::move(c));
        }
    };
    add("r", tr.reference);
    add("y", tr.output);
    add("u", tr.command);
    add("v", tr.drive);
    add("e", tr.error);
    write_csv(path, names, cols);
}

}  // namespace sloop
