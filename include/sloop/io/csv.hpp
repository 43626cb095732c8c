#pragma once
// CSV in and out: a trace written with one column per signal component, and
// a numeric table read from a file with one header line (the data sets in
// ../shared/data), with errors that say which line is wrong.

#include <sloop/core/types.hpp>

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace sloop {

struct table {
    std::vector<std::string> names;
    std::vector<std::vector<double>> columns;  // columns[j][i]: row i of column j

    [[nodiscard]] std::size_t rows() const { return columns.empty() ? 0 : columns.front().size(); }

    [[nodiscard]] const std::vector<double>& column(const std::string& name) const {
        for (std::size_t j = 0; j < names.size(); ++j)
            if (names[j] == name) return columns[j];
        throw std::out_of_range("table: no column named '" + name + "'");
    }

    [[nodiscard]] Eigen::VectorXd vector_of(const std::string& name) const {
        const auto& c = column(name);
        return Eigen::Map<const Eigen::VectorXd>(c.data(), static_cast<Eigen::Index>(c.size()));
    }
};

namespace detail {
inline std::vector<std::string> split_csv_line(const std::string& line) {
    std::vector<std::string> out;
    std::string cell;
    std::istringstream in(line);
    while (std::getline(in, cell, ',')) {
        const auto b = cell.find_first_not_of(" \t\r");
        const auto e = cell.find_last_not_of(" \t\r");
        out.push_back(b == std::string::npos ? std::string{} : cell.substr(b, e - b + 1));
    }
    if (!line.empty() && line.back() == ',') out.emplace_back();
    return out;
}
}  // namespace detail

// Reads a CSV file with one header line. Every cell must be a finite number.
inline table read_csv(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error("read_csv: cannot open '" + path + "'");
    std::string line;
    if (!std::getline(in, line)) throw std::runtime_error("read_csv: '" + path + "' is empty");
    table t;
    t.names = detail::split_csv_line(line);
    t.columns.resize(t.names.size());
    std::size_t lineno = 1;
    while (std::getline(in, line)) {
        ++lineno;
        if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
        const auto cells = detail::split_csv_line(line);
        if (cells.size() != t.names.size())
            throw std::runtime_error("read_csv: " + path + ":" + std::to_string(lineno) + ": expected " +
                                     std::to_string(t.names.size()) + " cells, found " +
                                     std::to_string(cells.size()));
        for (std::size_t j = 0; j < cells.size(); ++j) {
            std::size_t used = 0;
            double v = 0;
            try {
                v = std::stod(cells[j], &used);
            } catch (const std::exception&) {
                used = 0;
            }
            if (used == 0 || used != cells[j].size() || !std::isfinite(v))
                throw std::runtime_error("read_csv: " + path + ":" + std::to_string(lineno) + ": cell '" +
                                         cells[j] + "' in column '" + t.names[j] + "' is not a finite number");
            t.columns[j].push_back(v);
        }
    }
    return t;
}

// Writes named columns of equal length.
inline void write_csv(const std::string& path, const std::vector<std::string>& names,
                      const std::vector<std::vector<double>>& columns) {
    if (names.size() != columns.size())
        throw std::invalid_argument("write_csv: one name per column is needed");
    for (const auto& c : columns)
        if (c.size() != columns.front().size())
            throw std::invalid_argument("write_csv: all columns must have the same length");
    std::ofstream out(path);
    if (!out) throw std::runtime_error("write_csv: cannot write '" + path + "'");
    out.precision(17);
    for (std::size_t j = 0; j < names.size(); ++j) out << (j ? "," : "") << names[j];
    out << '\n';
    const std::size_t n = columns.empty() ? 0 : columns.front().size();
    for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t j = 0; j < columns.size(); ++j) out << (j ? "," : "") << columns[j][i];
        out << '\n';
    }
    if (!out) throw std::runtime_error("write_csv: writing '" + path + "' failed");
}

}  // namespace sloop
