#pragma once
// Bode and Nyquist tables as CSV files (columns w, magnitude_db, phase_deg
// and w, re, im), through io's write_csv: the file is replaced only once the
// whole table is written.

#include <sloop/frequency/bode.hpp>
#include <sloop/io/csv.hpp>

#include <string>

namespace sloop {

inline void write_csv(const std::string& path, const bode_table& t) {
    write_csv(path, {"w", "magnitude_db", "phase_deg"}, {t.w, t.magnitude, t.phase});
}

inline void write_csv(const std::string& path, const nyquist_table& t) {
    write_csv(path, {"w", "re", "im"}, {t.w, t.re, t.im});
}

}  // namespace sloop
