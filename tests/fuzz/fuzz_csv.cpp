// libFuzzer target: parse_csv on arbitrary bytes. Either a table whose
// columns all have the header's length and hold finite numbers, and which
// format_csv writes back to the same names and bits, or a
// std::runtime_error named "parse_csv: ...". Anything else is a crash.
#include "fuzz_check.hpp"

#include <sloop/io/csv.hpp>

#include <bit>
#include <cstddef>
#include <cstdint>
#include <stdexcept>

using sloop_fuzz::require;

namespace {

void check_table(const sloop::table& t) {
    require(!t.names.empty(), "a table without columns");
    require(t.columns.size() == t.names.size(), "one column per name");
    for (std::size_t j = 0; j < t.names.size(); ++j) {
        require(t.columns[j].size() == t.rows(), "columns of unequal length");
        for (std::size_t k = 0; k < j; ++k) require(t.names[j] != t.names[k], "a duplicate column name");
        for (double v : t.columns[j]) require(std::isfinite(v), "a non-finite value was read");
        (void)t.column(t.names[j]);
    }
    // What was read is written back and read again to the same bits.
    const sloop::table again = sloop::parse_csv(sloop::format_csv(t.names, t.columns), "<round trip>");
    require(again.names == t.names, "the names change in a write-read round trip");
    for (std::size_t j = 0; j < t.names.size(); ++j) {
        require(again.columns[j].size() == t.columns[j].size(), "the row count changes in a round trip");
        for (std::size_t i = 0; i < t.columns[j].size(); ++i)
            require(std::bit_cast<std::uint64_t>(again.columns[j][i]) == std::bit_cast<std::uint64_t>(t.columns[j][i]),
                    "a value changes in a write-read round trip");
    }
}

void parse(std::string_view text, const sloop::csv_options& options) {
    try {
        check_table(sloop::parse_csv(text, "<fuzz>", options));
    } catch (const std::runtime_error& e) {
        sloop_fuzz::require_named(e.what(), "parse_csv: ");
    } catch (const std::out_of_range& e) {
        sloop_fuzz::fail("table::column threw for a name the table has", e.what());
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    parse(text, {});  // the separator detected
    // and chosen: the input's length picks one, so every input tries one
    constexpr char chosen[] = {',', ';', '\t', '|'};
    parse(text, {.separator = chosen[size % 4]});
    return 0;
}
