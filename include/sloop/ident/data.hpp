#pragma once
// Sampled input-output data for identification: one row per sample, one
// column per channel (the layout of the CSV files and of MATLAB's iddata),
// with the checks every identification routine relies on.

#include <sloop/blocks/static_blocks.hpp>
#include <sloop/io/csv.hpp>

#include <Eigen/Core>

#include <stdexcept>
#include <string>
#include <vector>

namespace sloop {

// u is N x Nu, y is N x Ny: row k holds the samples taken at t = k * dt.
struct identification_data {
    Eigen::MatrixXd u;
    Eigen::MatrixXd y;
    double dt = 1.0;

    [[nodiscard]] Eigen::Index samples() const { return u.rows(); }
    [[nodiscard]] Eigen::Index inputs() const { return u.cols(); }
    [[nodiscard]] Eigen::Index outputs() const { return y.cols(); }
};

namespace detail {

template <class Derived>
void check_finite_samples(const Eigen::MatrixBase<Derived>& m, const char* who, const char* what) {
    for (Eigen::Index j = 0; j < m.cols(); ++j)
        for (Eigen::Index i = 0; i < m.rows(); ++i)
            if (!std::isfinite(m(i, j)))
                throw std::invalid_argument(std::string(who) + ": " + what + " sample " + std::to_string(i) +
                                            " of channel " + std::to_string(j) + " is not finite");
}

// The checks shared by every identification routine: equal lengths, finite
// samples, and enough of them for the requested use.
template <class DU, class DY>
void check_io(const Eigen::MatrixBase<DU>& u, const Eigen::MatrixBase<DY>& y, Eigen::Index min_samples,
              const char* who) {
    if (u.rows() != y.rows())
        throw std::invalid_argument(std::string(who) + ": the input has " + std::to_string(u.rows()) +
                                    " samples but the output has " + std::to_string(y.rows()) +
                                    " (one row per sample)");
    if (u.cols() < 1 || y.cols() < 1)
        throw std::invalid_argument(std::string(who) + ": at least one input and one output channel are needed");
    if (u.rows() < min_samples)
        throw std::invalid_argument(std::string(who) + ": the record has " + std::to_string(u.rows()) +
                                    " samples, at least " + std::to_string(min_samples) + " are needed");
    check_finite_samples(u, who, "input");
    check_finite_samples(y, who, "output");
}

}  // namespace detail

// Builds checked data; a record shorter than min_samples is rejected.
template <class DU, class DY>
[[nodiscard]] identification_data make_identification_data(const Eigen::MatrixBase<DU>& u,
                                                           const Eigen::MatrixBase<DY>& y, double dt = 1.0,
                                                           Eigen::Index min_samples = 2) {
    detail::check_io(u, y, min_samples, "make_identification_data");
    detail::require_sample_time("make_identification_data", "dt", dt);
    return identification_data{u.template cast<double>(), y.template cast<double>(), dt};
}

// Builds checked data from named columns of a table (read_csv, parse_csv);
// a missing name is an error that lists the columns the table has.
[[nodiscard]] inline identification_data make_identification_data(const table& t,
                                                                  const std::vector<std::string>& input_names,
                                                                  const std::vector<std::string>& output_names,
                                                                  double dt = 1.0, Eigen::Index min_samples = 2) {
    auto gather = [&](const std::vector<std::string>& names) {
        Eigen::MatrixXd m(static_cast<Eigen::Index>(t.rows()), static_cast<Eigen::Index>(names.size()));
        for (std::size_t j = 0; j < names.size(); ++j) m.col(static_cast<Eigen::Index>(j)) = t.vector_of(names[j]);
        return m;
    };
    const Eigen::MatrixXd u = gather(input_names), y = gather(output_names);
    try {
        return make_identification_data(u, y, dt, min_samples);
    } catch (const std::invalid_argument& e) {
        if (t.source.empty()) throw;
        throw std::invalid_argument(std::string(e.what()) + " (data from '" + t.source + "')");
    }
}

// Reads the named input and output columns of a CSV file (one header line).
inline identification_data read_identification_data(const std::string& path,
                                                    const std::vector<std::string>& input_names,
                                                    const std::vector<std::string>& output_names, double dt = 1.0,
                                                    const csv_options& options = {}) {
    return make_identification_data(read_csv(path, options), input_names, output_names, dt);
}

// Writes t, the inputs and the outputs, with the given column names.
inline void write_identification_data(const std::string& path, const identification_data& d,
                                      const std::vector<std::string>& input_names,
                                      const std::vector<std::string>& output_names) {
    if (static_cast<Eigen::Index>(input_names.size()) != d.inputs() ||
        static_cast<Eigen::Index>(output_names.size()) != d.outputs())
        throw std::invalid_argument("write_identification_data: one name per input and per output channel is needed");
    std::vector<std::string> names{"t"};
    std::vector<std::vector<double>> cols(1);
    for (Eigen::Index k = 0; k < d.samples(); ++k) cols[0].push_back(static_cast<double>(k) * d.dt);
    auto add = [&](const Eigen::MatrixXd& m, const std::vector<std::string>& n) {
        for (Eigen::Index j = 0; j < m.cols(); ++j) {
            names.push_back(n[static_cast<std::size_t>(j)]);
            cols.emplace_back(m.col(j).data(), m.col(j).data() + m.rows());
        }
    };
    add(d.u, input_names);
    add(d.y, output_names);
    write_csv(path, names, cols);
}

// The names before issue 16 (no abbreviation in public names), kept for one
// release (README, changelog).
using id_data [[deprecated("use identification_data")]] = identification_data;

template <class DU, class DY>
[[deprecated("use make_identification_data")]] [[nodiscard]] identification_data make_id_data(
    const Eigen::MatrixBase<DU>& u, const Eigen::MatrixBase<DY>& y, double dt = 1.0, Eigen::Index min_samples = 2) {
    return make_identification_data(u, y, dt, min_samples);
}
[[deprecated("use make_identification_data")]] [[nodiscard]] inline identification_data make_id_data(
    const table& t, const std::vector<std::string>& input_names, const std::vector<std::string>& output_names,
    double dt = 1.0, Eigen::Index min_samples = 2) {
    return make_identification_data(t, input_names, output_names, dt, min_samples);
}
[[deprecated("use read_identification_data")]] inline identification_data read_id_data(
    const std::string& path, const std::vector<std::string>& input_names,
    const std::vector<std::string>& output_names, double dt = 1.0, const csv_options& options = {}) {
    return read_identification_data(path, input_names, output_names, dt, options);
}
[[deprecated("use write_identification_data")]] inline void write_id_data(
    const std::string& path, const identification_data& d, const std::vector<std::string>& input_names,
    const std::vector<std::string>& output_names) {
    write_identification_data(path, d, input_names, output_names);
}

}  // namespace sloop
