#pragma once
// CSV in and out: a numeric table with one header line, read as people
// write it (a UTF-8 byte-order mark, RFC 4180 quotes, CRLF/LF/CR line ends,
// ',' ';' or tab separators, subnormal numbers), with errors that name the
// file, the line and the column; and tables written so that a failed write
// (a full disk) is an error and never leaves a truncated file in place.

#include <sloop/core/types.hpp>
#include <sloop/io/atomic_file.hpp>
#include <sloop/io/csv_parse.hpp>
#include <sloop/io/table.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <random>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace sloop {

namespace detail {

// A double in the shortest form that reads back to the same bits.
inline std::string_view format_number(double v, std::array<char, 32>& buf) {
    const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
    return {buf.data(), static_cast<std::size_t>(r.ptr - buf.data())};
}

// A name that read_csv would not give back as it is gets RFC 4180 quotes:
// separators of any kind (so that detection still finds ','), quotes, line
// breaks, blanks at either end, an empty name, a leading byte-order mark.
inline void append_name(std::string& out, const std::string& name) {
    const bool quote = name.empty() || name.find_first_of(",;\t|\"\r\n") != std::string::npos ||
                       name.front() == ' ' || name.back() == ' ' || name.rfind("\xEF\xBB\xBF", 0) == 0;
    if (!quote) {
        out += name;
        return;
    }
    out += '"';
    for (char c : name) {
        if (c == '"') out += '"';
        out += c;
    }
    out += '"';
}

inline void check_columns(const std::vector<std::string>& names, const std::vector<std::vector<double>>& columns,
                          const char* who) {
    if (names.size() != columns.size())
        throw std::invalid_argument(std::string(who) + ": one name per column is needed (" +
                                    std::to_string(names.size()) + " names, " + std::to_string(columns.size()) +
                                    " columns)");
    if (names.empty()) throw std::invalid_argument(std::string(who) + ": at least one column is needed");
    for (std::size_t j = 0; j < columns.size(); ++j)
        if (columns[j].size() != columns.front().size())
            throw std::invalid_argument(std::string(who) + ": all columns must have the same length (column '" +
                                        printable(names[j]) + "' has " + std::to_string(columns[j].size()) +
                                        " rows, column '" + printable(names[0]) + "' " +
                                        std::to_string(columns[0].size()) + ")");
    for (const auto& n : names)
        for (char c : n)
            if ((static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n' && c != '\r') || c == 0x7f)
                throw std::invalid_argument(std::string(who) + ": column name '" + printable(n) +
                                            "' holds a control character, which read_csv rejects");
}

// Formats the table in pieces of about 64 KiB and hands each to sink, so a
// long trace never needs its whole text in memory.
template <class Sink>
void format_table(const std::vector<std::string>& names, const std::vector<std::vector<double>>& columns, Sink&& sink) {
    std::string chunk;
    chunk.reserve(1 << 16);
    for (std::size_t j = 0; j < names.size(); ++j) {
        if (j) chunk += ',';
        append_name(chunk, names[j]);
    }
    chunk += '\n';
    std::array<char, 32> buf{};
    const std::size_t n = columns.empty() ? 0 : columns.front().size();
    for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t j = 0; j < columns.size(); ++j) {
            if (j) chunk += ',';
            chunk += format_number(columns[j][i], buf);
        }
        chunk += '\n';
        if (chunk.size() >= (1 << 16) - 1024) {
            sink(std::string_view(chunk));
            chunk.clear();
        }
    }
    if (!chunk.empty()) sink(std::string_view(chunk));
}

}  // namespace detail

// Parses CSV text held in memory; source names it in error messages.
[[nodiscard]] inline table parse_csv(std::string_view text, const std::string& source = "<text>",
                                     const csv_options& options = {}) {
    return detail::parse_csv_text(text, source, options, "parse_csv");
}

// Reads a CSV file with one header line; every other non-blank line holds
// one finite number per column. The header may be quoted, the file may start
// with a UTF-8 byte-order mark and end its lines with LF, CRLF or CR.
[[nodiscard]] inline table read_csv(const std::string& path, const csv_options& options = {}) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec))
        throw std::runtime_error("read_csv: cannot open '" + path + "': it is a folder, not a file");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error("read_csv: cannot open '" + path + "': " + detail::errno_text(errno));
    std::string text;
    char buf[1 << 16];
    while (in.read(buf, sizeof buf) || in.gcount() > 0) text.append(buf, static_cast<std::size_t>(in.gcount()));
    if (in.bad()) throw std::runtime_error("read_csv: reading '" + path + "' failed");
    return detail::parse_csv_text(text, path, options, "read_csv");
}

// The text write_csv writes: a header, then one line per row, numbers in the
// shortest form that reads back to the same double.
[[nodiscard]] inline std::string format_csv(const std::vector<std::string>& names,
                                            const std::vector<std::vector<double>>& columns) {
    detail::check_columns(names, columns, "format_csv");
    std::string out;
    detail::format_table(names, columns, [&](std::string_view s) { out += s; });
    return out;
}

// Writes named columns of equal length. The file is replaced only when the
// whole table has been written (see detail::replacing_file); any failure is
// a std::runtime_error that names the file and the reason.
inline void write_csv(const std::string& path, const std::vector<std::string>& names,
                      const std::vector<std::vector<double>>& columns) {
    detail::check_columns(names, columns, "write_csv");
    detail::replacing_file f(path, "write_csv");
    detail::format_table(names, columns, [&](std::string_view s) { f.write(s); });
    f.commit();
}

}  // namespace sloop
