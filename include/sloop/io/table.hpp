#pragma once
// A numeric table with named columns (what read_csv returns) and the
// options of the CSV reader.

#include <sloop/core/types.hpp>

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace sloop {

struct table {
    std::vector<std::string> names;
    std::vector<std::vector<double>> columns;  // columns[j][i]: row i of column j
    std::string source;                        // the file it was read from (for error messages), may be empty

    [[nodiscard]] std::size_t rows() const { return columns.empty() ? 0 : columns.front().size(); }

    [[nodiscard]] const std::vector<double>& column(const std::string& name) const {
        for (std::size_t j = 0; j < names.size(); ++j)
            if (names[j] == name) return columns[j];
        throw std::out_of_range(missing_column_message(name));
    }

    [[nodiscard]] Eigen::VectorXd vector_of(const std::string& name) const {
        const auto& c = column(name);
        return Eigen::Map<const Eigen::VectorXd>(c.data(), static_cast<Eigen::Index>(c.size()));
    }

private:
    // Lists the columns there are, and the one the caller probably meant when
    // the names differ only in case or surrounding blanks (the usual reasons
    // a name that "is there" is not found).
    [[nodiscard]] std::string missing_column_message(const std::string& name) const {
        const auto folded = [](std::string_view s) {
            const auto b = s.find_first_not_of(" \t");
            const auto e = s.find_last_not_of(" \t");
            std::string f(b == std::string_view::npos ? std::string_view{} : s.substr(b, e - b + 1));
            for (auto& c : f) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
            return f;
        };
        std::string m = "table: no column named '" + name + "'";
        if (!source.empty()) m += " in '" + source + "'";
        if (names.empty()) return m + "; the table has no columns";
        m += "; its " + std::to_string(names.size()) + " column" + (names.size() == 1 ? " is " : "s are ");
        constexpr std::size_t shown = 20;
        for (std::size_t j = 0; j < names.size() && j < shown; ++j) m += (j ? ", '" : "'") + names[j] + "'";
        if (names.size() > shown) m += ", ...";
        for (const auto& n : names)
            if (folded(n) == folded(name)) return m + " (did you mean '" + n + "'?)";
        return m;
    }
};

struct csv_options {
    // The cell separator: ',', ';', '\t' or '|', or 0 to detect it from the
    // header line (whichever of ',' ';' tab occurs most often outside quotes,
    // ',' on a tie or when there is none, i.e. a single column).
    char separator = 0;
};

}  // namespace sloop
