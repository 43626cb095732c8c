#pragma once
// The CSV reader's internals: numbers as strtod reads them (subnormals and
// underflow included), the text checked for UTF-16 and binary content, and
// a scanner for RFC 4180 records with LF, CRLF or CR line ends and a
// detected or chosen separator. read_csv and parse_csv (io/csv.hpp) are the
// public entry points.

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

// A cell or a name as it may appear in a message: at most 40 characters,
// control bytes written as \xNN, so that a binary cell cannot garble it.
inline std::string printable(std::string_view s) {
    constexpr std::size_t max = 40;
    std::string out;
    for (std::size_t i = 0; i < s.size() && i < max; ++i) {
        const auto c = static_cast<unsigned char>(s[i]);
        if (c < 0x20 || c == 0x7f) {
            constexpr char hex[] = "0123456789ABCDEF";
            out += "\\x";
            out += hex[c >> 4];
            out += hex[c & 15];
        } else {
            out += static_cast<char>(c);
        }
    }
    if (s.size() > max) out += "...";
    return out;
}

inline std::string separator_name(char sep) {
    switch (sep) {
        case '\t': return "tab";
        default: return std::string("'") + sep + "'";
    }
}

enum class number_status { ok, not_a_number, not_finite, overflow };

// For a decimal literal that from_chars read in full but could not
// represent: whether it underflows (the decimal exponent of its first
// significant digit is negative; strtod gives +-0) rather than overflows.
inline bool literal_underflows(std::string_view s) {
    std::size_t i = (!s.empty() && (s[0] == '-' || s[0] == '+')) ? 1 : 0;
    long long lead = 0;  // exponent of the first nonzero digit, before the explicit exponent
    bool seen_point = false, seen_digit = false;
    long long int_digits = 0, frac_zeros = 0;
    for (; i < s.size() && s[i] != 'e' && s[i] != 'E'; ++i) {
        if (s[i] == '.') {
            seen_point = true;
        } else if (!seen_digit && s[i] == '0') {
            if (seen_point) ++frac_zeros;
        } else {
            if (!seen_digit) lead = seen_point ? -(frac_zeros + 1) : 0;
            seen_digit = true;
            if (!seen_point) ++int_digits;
        }
    }
    if (int_digits > 0) lead = int_digits - 1;
    long long exp = 0;
    if (i < s.size()) {
        ++i;
        bool neg = false;
        if (i < s.size() && (s[i] == '-' || s[i] == '+')) neg = s[i++] == '-';
        for (; i < s.size(); ++i) exp = std::min(exp * 10 + (s[i] - '0'), 1'000'000'000'000LL);  // saturates
        if (neg) exp = -exp;
    }
    return lead + exp < 0;
}

// A cell as a double, locale-independent: a leading '+' is allowed, an
// underflowing literal reads as the +-0 or subnormal that strtod gives.
inline number_status parse_number(std::string_view cell, double& v) {
    const auto b = cell.find_first_not_of(" \t");
    if (b == std::string_view::npos) return number_status::not_a_number;
    cell = cell.substr(b, cell.find_last_not_of(" \t") - b + 1);
    std::string_view digits = cell;
    if (digits.size() > 1 && digits[0] == '+' && (std::isdigit(static_cast<unsigned char>(digits[1])) || digits[1] == '.'))
        digits.remove_prefix(1);
    const auto r = std::from_chars(digits.data(), digits.data() + digits.size(), v, std::chars_format::general);
    if (r.ptr != digits.data() + digits.size()) return number_status::not_a_number;
    if (r.ec == std::errc::result_out_of_range) {
        if (!literal_underflows(digits)) return number_status::overflow;
        v = digits[0] == '-' ? -0.0 : 0.0;
        return number_status::ok;
    }
    if (r.ec != std::errc{}) return number_status::not_a_number;
    return std::isfinite(v) ? number_status::ok : number_status::not_finite;
}

// The character set and layout of a whole file, checked before any parsing
// so that a UTF-16 or binary file gets one clear message instead of a
// confusing one about its first cell.
inline std::string_view check_text(std::string_view text, const std::string& where, const char* who) {
    const auto starts = [&](std::initializer_list<unsigned char> bom) {
        if (text.size() < bom.size()) return false;
        std::size_t i = 0;
        for (auto c : bom)
            if (static_cast<unsigned char>(text[i++]) != c) return false;
        return true;
    };
    if (starts({0xEF, 0xBB, 0xBF})) text.remove_prefix(3);  // UTF-8 byte-order mark (Excel, Notepad)
    else if (starts({0xFF, 0xFE}) || starts({0xFE, 0xFF}))
        throw std::runtime_error(std::string(who) + ": '" + where + "' is UTF-16 text (byte-order mark " +
                                 (starts({0xFF, 0xFE}) ? "FF FE" : "FE FF") +
                                 "); sloop reads UTF-8 or ASCII CSV, save the file as UTF-8");
    std::size_t line = 1;
    for (std::size_t i = 0; i < text.size(); ++i) {
        const auto c = static_cast<unsigned char>(text[i]);
        if (c == '\n' || (c == '\r' && (i + 1 == text.size() || text[i + 1] != '\n'))) ++line;
        if ((c >= 0x20 && c != 0x7f) || c == '\t' || c == '\n' || c == '\r') continue;
        const std::string at = std::string(who) + ": " + where + ":" + std::to_string(line) + ": ";
        if (c == 0)
            throw std::runtime_error(at + "a NUL byte: this is UTF-16 text without a byte-order mark or a binary "
                                          "file; sloop reads UTF-8 or ASCII CSV text");
        const bool gzip = starts({0x1F, 0x8B});
        throw std::runtime_error(at + "control byte " + printable(text.substr(i, 1)) + ": this is a binary file" +
                                 (gzip ? " (gzip-compressed: decompress it first)" : "") + ", not CSV text");
    }
    return text;
}

// One record: a line, or several when a quoted field holds line breaks.
struct csv_record {
    std::vector<std::string> fields;
    std::size_t line = 0;  // where the record starts, from 1
};

class csv_scanner {
public:
    csv_scanner(std::string_view text, const std::string& where, const char* who)
        : s_(text), where_(where), who_(who) {}

    void set_separator(char sep) { sep_ = sep; }
    [[nodiscard]] char separator() const { return sep_; }

    // Lines of nothing but blanks are skipped wherever they are.
    void skip_blank_lines() {
        for (;;) {
            std::size_t i = pos_;
            while (i < s_.size() && (s_[i] == ' ' || s_[i] == '\t')) ++i;
            if (i >= s_.size()) {
                pos_ = i;
                return;
            }
            if (s_[i] != '\n' && s_[i] != '\r') return;
            pos_ = i;
            end_line();
        }
    }

    // The separator of the next record: the most frequent of ',' ';' tab
    // outside quotes, ',' when there is none or on a tie.
    [[nodiscard]] char detect_separator() const {
        std::array<std::size_t, 3> n{};
        bool quoted = false;
        for (std::size_t i = pos_; i < s_.size(); ++i) {
            const char c = s_[i];
            if (c == '"') quoted = !quoted;  // a doubled quote toggles twice
            else if (quoted) continue;
            else if (c == '\n' || c == '\r') break;
            else if (c == ',') ++n[0];
            else if (c == ';') ++n[1];
            else if (c == '\t') ++n[2];
        }
        const auto best = static_cast<std::size_t>(std::max_element(n.begin(), n.end()) - n.begin());
        return n[best] == 0 ? ',' : ",;\t"[best];
    }

    // The next non-blank record; false at the end of the text.
    bool next(csv_record& r) {
        skip_blank_lines();
        r.fields.clear();
        r.line = line_;
        if (pos_ >= s_.size()) return false;
        for (;;) {
            std::string field;
            skip_blanks();
            if (pos_ < s_.size() && s_[pos_] == '"') {
                read_quoted(field, r.fields.size() + 1);
            } else {
                const std::size_t b = pos_;
                while (pos_ < s_.size() && s_[pos_] != sep_ && s_[pos_] != '\n' && s_[pos_] != '\r') ++pos_;
                field.assign(s_.substr(b, pos_ - b));
                while (!field.empty() && is_blank(field.back())) field.pop_back();
            }
            r.fields.push_back(std::move(field));
            if (pos_ < s_.size() && s_[pos_] == sep_) {
                ++pos_;
                continue;
            }
            end_line();
            return true;
        }
    }

    [[nodiscard]] std::string at(std::size_t line) const {
        return std::string(who_) + ": " + where_ + ":" + std::to_string(line) + ": ";
    }

private:
    [[nodiscard]] bool is_blank(char c) const { return c == ' ' || (c == '\t' && sep_ != '\t'); }
    void skip_blanks() {
        while (pos_ < s_.size() && is_blank(s_[pos_])) ++pos_;
    }
    // One line break: LF, CRLF or a lone CR.
    void end_line() {
        if (pos_ >= s_.size()) return;
        if (s_[pos_] == '\r' && pos_ + 1 < s_.size() && s_[pos_ + 1] == '\n') ++pos_;
        ++pos_;
        ++line_;
    }
    // RFC 4180: "" inside quotes is one quote; separators and line breaks
    // inside quotes belong to the field.
    void read_quoted(std::string& field, std::size_t column) {
        const std::size_t opened = line_;
        ++pos_;
        for (;;) {
            if (pos_ >= s_.size())
                throw std::runtime_error(at(opened) + "column " + std::to_string(column) +
                                         ": a quoted field is never closed (a '\"' is missing)");
            const char c = s_[pos_];
            if (c == '"') {
                if (pos_ + 1 < s_.size() && s_[pos_ + 1] == '"') {
                    field += '"';
                    pos_ += 2;
                    continue;
                }
                ++pos_;
                break;
            }
            if (c == '\n' || (c == '\r' && (pos_ + 1 >= s_.size() || s_[pos_ + 1] != '\n'))) ++line_;
            field += c;
            ++pos_;
        }
        skip_blanks();
        if (pos_ < s_.size() && s_[pos_] != sep_ && s_[pos_] != '\n' && s_[pos_] != '\r')
            throw std::runtime_error(at(line_) + "column " + std::to_string(column) + ": '" +
                                     printable(s_.substr(pos_, 1)) +
                                     "' after a closing quote (a quote inside a quoted field is written \"\")");
    }

    std::string_view s_;
    const std::string& where_;
    const char* who_;
    std::size_t pos_ = 0, line_ = 1;
    char sep_ = ',';
};

inline table parse_csv_text(std::string_view text, const std::string& where, const csv_options& options,
                            const char* who) {
    const char sep = options.separator;
    if (sep != 0 && sep != ',' && sep != ';' && sep != '\t' && sep != '|')
        throw std::invalid_argument(std::string(who) + ": csv_options::separator is '" + printable({&sep, 1}) +
                                    "'; expected ',', ';', '\\t', '|' or 0 (detect)");
    if (text.empty()) throw std::runtime_error(std::string(who) + ": '" + where + "' is empty");
    text = check_text(text, where, who);
    csv_scanner in(text, where, who);
    in.skip_blank_lines();
    in.set_separator(sep != 0 ? sep : in.detect_separator());
    csv_record rec;
    if (!in.next(rec)) throw std::runtime_error(std::string(who) + ": '" + where + "' is empty (no header line)");
    table t;
    t.source = where;
    t.names = std::move(rec.fields);
    for (std::size_t j = 0; j < t.names.size(); ++j)
        for (std::size_t k = 0; k < j; ++k)
            if (t.names[j] == t.names[k])
                throw std::runtime_error(in.at(rec.line) + "columns " + std::to_string(k + 1) + " and " +
                                         std::to_string(j + 1) + " are both named '" + printable(t.names[j]) + "'");
    t.columns.resize(t.names.size());
    while (in.next(rec)) {
        const auto& cells = rec.fields;
        if (cells.size() != t.names.size())
            throw std::runtime_error(in.at(rec.line) + "expected " + std::to_string(t.names.size()) +
                                     " cells, found " + std::to_string(cells.size()) + " (separator " +
                                     separator_name(in.separator()) + ")");
        for (std::size_t j = 0; j < cells.size(); ++j) {
            double v = 0;
            const auto st = parse_number(cells[j], v);
            if (st == number_status::ok) {
                t.columns[j].push_back(v);
                continue;
            }
            std::string m = in.at(rec.line) + "column " + std::to_string(j + 1) + " ('" + printable(t.names[j]) + "'): ";
            if (cells[j].find_first_not_of(" \t") == std::string::npos) {
                m += "the cell is empty";
            } else {
                m += "cell '" + printable(cells[j]) + "' ";
                if (st == number_status::not_finite) m += "is not a finite number";
                else if (st == number_status::overflow) m += "is out of the range of a double (above 1.8e308 in magnitude)";
                else m += "is not a number";
                if (st == number_status::not_a_number && in.separator() != ',' && cells[j].find(',') != std::string::npos)
                    m += " (sloop reads '.' as the decimal point, not ',')";
            }
            throw std::runtime_error(m);
        }
    }
    return t;
}

}  // namespace detail
}  // namespace sloop
