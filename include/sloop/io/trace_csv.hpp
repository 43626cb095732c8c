#pragma once
// A simulated trace as CSV: t, r, y, u, v, e (components numbered when a
// signal has more than one).

#include <sloop/io/csv.hpp>
#include <sloop/sim/simulate.hpp>

namespace sloop {

template <class K, int Ny, int Nc, int Nu>
void write_csv(const std::string& path, const trace<K, Ny, Nc, Nu>& tr) {
    std::vector<std::string> names{"t"};
    std::vector<std::vector<double>> cols(1);
    for (const auto& t : tr.time) cols[0].push_back(value_of(t));
    auto add = [&](const std::string& base, const auto& series, int n) {
        for (int i = 0; i < n; ++i) {
            names.push_back(n == 1 ? base : base + std::to_string(i + 1));
            std::vector<double> c;
            c.reserve(series.size());
            for (const auto& s : series) c.push_back(value_of(s(i)));
            cols.push_back(std::move(c));
        }
    };
    add("r", tr.reference, Ny);
    add("y", tr.output, Ny);
    add("u", tr.command, Nc);
    add("v", tr.drive, Nu);
    add("e", tr.error, Ny);
    write_csv(path, names, cols);
}

}  // namespace sloop
