// read_csv on files as people write them: byte-order marks, quotes, the
// three line endings, ';' and tab separators, subnormal numbers; and the
// errors for what is not a CSV table (UTF-16, binary, a missing column).
#include <sloop/ident/data.hpp>
#include <sloop/io/csv.hpp>

#include <catch2/catch.hpp>

#include <bit>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

namespace io_csv_read_test {  // the names of this file stay its own in a unity build

using namespace sloop;

namespace {
std::string temp_path(const std::string& name) {
    return (std::filesystem::temp_directory_path() / ("sloop_csv_read_" + name)).string();
}
void write_bytes(const std::string& path, const std::string& bytes) {
    std::ofstream(path, std::ios::binary) << bytes;
}
// The independent answer for a number: glibc's strtod (correctly rounded,
// its own implementation, not the from_chars the reader uses).
double strtod_of(const std::string& s) {
    errno = 0;
    return std::strtod(s.c_str(), nullptr);
}
bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }
}  // namespace

TEST_CASE("subnormal and underflowing numbers read as strtod reads them", "[io][csv]") {
    // strtod sets ERANGE for all of these; only the overflow is an error.
    for (const std::string s : {"1e-310", "4.9e-324", "2.4703282292062328e-324", "2.4703282292062327e-324", "1e-400",
                                "-1e-400", "1e-320", "-2.2250738585072011e-308", "0.000001e-318", "1.5e-5000000000000",
                                "+1e-310", "  1e-310"}) {
        const auto t = parse_csv("x\n" + s + "\n");
        INFO(s);
        REQUIRE(t.rows() == 1);
        CHECK(same_bits(t.columns[0][0], strtod_of(s)));
    }
    CHECK(std::signbit(parse_csv("x\n-1e-400\n").columns[0][0]));
    CHECK(parse_csv("x\n4.9e-324\n").columns[0][0] == std::numeric_limits<double>::denorm_min());
    CHECK_THROWS_WITH(parse_csv("x\n1e309\n"), Catch::Contains("out of the range of a double"));
    CHECK_THROWS_WITH(parse_csv("x\n-1e99999999999999999999\n"), Catch::Contains("out of the range"));
}

TEST_CASE("random decimal literals read bit for bit as strtod reads them", "[io][csv][property]") {
    // Seeded: 1 to 25 significant digits, the point anywhere, exponents
    // across and beyond the double range (normal, subnormal, under- and
    // overflow). Exact agreement: both are correctly rounded.
    std::mt19937_64 rng(20240517);
    std::uniform_int_distribution<int> ndig(1, 25), digit(0, 9), wide(-420, 420), near_min(-345, -300), coin(0, 1);
    int overflows = 0, subnormals = 0;
    for (int k = 0; k < 600; ++k) {
        std::string s = coin(rng) ? "-" : "";
        const int n = ndig(rng);
        const int point = std::uniform_int_distribution<int>(0, n)(rng);
        for (int i = 0; i < n; ++i) {
            if (i == point && i > 0) s += '.';
            s += static_cast<char>('0' + (i == 0 ? 1 + digit(rng) % 9 : digit(rng)));
        }
        s += coin(rng) ? "e" : "E";
        s += std::to_string(k % 2 ? wide(rng) : near_min(rng));  // half near the subnormals
        const double expect = strtod_of(s);
        INFO(s);
        if (std::isinf(expect)) {
            ++overflows;
            CHECK_THROWS_WITH(parse_csv("v\n" + s + "\n"), Catch::Contains("out of the range"));
            continue;
        }
        subnormals += (expect != 0 && std::fpclassify(expect) == FP_SUBNORMAL);
        CHECK(same_bits(parse_csv("v\n" + s + "\n").columns[0][0], expect));
    }
    // the draw reaches every regime it is meant to test
    CHECK(overflows > 20);
    CHECK(subnormals > 50);
}

TEST_CASE("random doubles, subnormals included, read back from %.17g and from the shortest form", "[io][csv][property]") {
    std::mt19937_64 rng(7);
    std::vector<double> values;
    for (int k = 0; k < 300; ++k) {
        double v = std::bit_cast<double>(rng());
        if (k % 3 == 0) v = std::bit_cast<double>(rng() & 0x800FFFFFFFFFFFFFULL);  // subnormal or zero
        if (std::isfinite(v)) values.push_back(v);
    }
    std::string text17 = "v\n", shortest = "v\n";
    for (double v : values) {
        char b[40];
        std::snprintf(b, sizeof b, "%.17g\n", v);
        text17 += b;
    }
    shortest = format_csv({"v"}, {values});
    const auto a = parse_csv(text17), b = parse_csv(shortest);
    REQUIRE(a.rows() == values.size());
    REQUIRE(b.rows() == values.size());
    for (std::size_t i = 0; i < values.size(); ++i) {
        CHECK(same_bits(a.columns[0][i], values[i]));
        CHECK(same_bits(b.columns[0][i], values[i]));
    }
}

TEST_CASE("a byte-order mark, quotes and the three line endings give the same table", "[io][csv]") {
    const table plain = parse_csv("t,u,y\n0,1,2\n0.5,3,4\n");
    for (const std::string text : {
             "\xEF\xBB\xBFt,u,y\n0,1,2\n0.5,3,4\n",             // UTF-8 byte-order mark
             "\"t\",\"u\",\"y\"\n0,1,2\n0.5,3,4\n",              // quoted header
             "t,u,y\r\n0,1,2\r\n0.5,3,4\r\n",                    // Windows
             "t,u,y\r0,1,2\r0.5,3,4\r",                          // classic Mac OS, CR only
             "t,u,y\n0,1,2\r\n0.5,3,4",                          // mixed, no final line end
             "\xEF\xBB\xBF\"t\",\"u\",\"y\"\r0,\"1\",2\r\r0.5, 3 ,4\r",  // all at once, a blank line
             "\n  \nt , u , y\n0,1,2\n\n0.5,3,4\n\n",           // blank lines, blanks around names
             "t;u;y\n0;1;2\n0.5;3;4\n",                          // ';' detected
             "t\tu\ty\n0\t1\t2\n0.5\t3\t4\n",                    // tab detected
         }) {
        INFO(detail::printable(text));
        const table t = parse_csv(text);
        CHECK(t.names == plain.names);
        CHECK(t.columns == plain.columns);
    }
    // with the old reader, the byte-order mark became part of the first name
    CHECK(parse_csv("\xEF\xBB\xBFt,u\n1,2\n").column("t").front() == 1.0);
}

TEST_CASE("quoted fields follow RFC 4180", "[io][csv]") {
    const auto t = parse_csv("\"a \"\"b\"\"\",\"c,d\",\"e\nf\", \" g \"\n1,2,3,4\n5,6,7,8\n");
    CHECK(t.names == std::vector<std::string>{"a \"b\"", "c,d", "e\nf", " g "});
    CHECK(t.column("e\nf") == std::vector<double>{3, 7});
    // a line break inside quotes counts: the bad cell is on line 4
    CHECK_THROWS_WITH(parse_csv("\"a\nb\",c\n1,2\n3,x\n", "f.csv"), Catch::Contains("f.csv:4: column 2 ('c')"));
    CHECK_THROWS_WITH(parse_csv("a,\"b\n1,2\n"), Catch::Contains(":1: column 2: a quoted field is never closed"));
    CHECK_THROWS_WITH(parse_csv("a,\"b\"c\n"), Catch::Contains("'c' after a closing quote"));
    // a quote inside an unquoted field is kept as it is (as Python's csv does)
    CHECK(parse_csv("5\" disk,b\n1,2\n").names.front() == "5\" disk");
}

TEST_CASE("the separator is detected or chosen", "[io][csv]") {
    // ';' files with a decimal comma are what a German or French Excel writes
    CHECK_THROWS_WITH(parse_csv("u;y\n1;2,5\n", "eu.csv"),
                      Catch::Contains("eu.csv:2: column 2 ('y'): cell '2,5' is not a number") &&
                          Catch::Contains("decimal point"));
    // detection: the most frequent separator outside quotes, ',' on a tie
    CHECK(parse_csv("\"a;b\",c\n1,2\n").names == std::vector<std::string>{"a;b", "c"});
    CHECK(parse_csv("a,b;c\n1,2\n").names == std::vector<std::string>{"a", "b;c"});
    CHECK(parse_csv("single\n1\n2\n").column("single").size() == 2);
    // chosen: a ';' file whose header happens to hold more commas
    const auto t = parse_csv("x,1;y,2\n1;2\n", "<text>", csv_options{.separator = ';'});
    CHECK(t.names == std::vector<std::string>{"x,1", "y,2"});
    CHECK(parse_csv("a|b\n1|2\n", "<text>", {.separator = '|'}).column("b").front() == 2.0);
    CHECK_THROWS_AS(parse_csv("a\n", "<text>", {.separator = '.'}), std::invalid_argument);
    CHECK_THROWS_WITH(parse_csv("a\n", "<text>", {.separator = 'x'}), Catch::Contains("csv_options::separator"));
    // the count error names the separator in use
    CHECK_THROWS_WITH(parse_csv("a;b\n1,2\n"), Catch::Contains("expected 2 cells, found 1 (separator ';')"));
}

TEST_CASE("UTF-16 and binary files are refused with a reason", "[io][csv][errors]") {
    const auto path = temp_path("encoding.csv");
    const std::string utf16le("\xFF\xFEt\0,\0u\0\n\0", 10), utf16be("\xFE\xFF\0t\0,\0u\0\n", 10);
    write_bytes(path, utf16le);
    CHECK_THROWS_WITH(read_csv(path), Catch::Contains(path) && Catch::Contains("UTF-16") && Catch::Contains("FF FE"));
    write_bytes(path, utf16be);
    CHECK_THROWS_WITH(read_csv(path), Catch::Contains("UTF-16") && Catch::Contains("FE FF"));
    // UTF-16 without a byte-order mark: every other byte is NUL
    write_bytes(path, std::string("t\0,\0u\0\n\0001\0,\0002\0", 14));
    CHECK_THROWS_WITH(read_csv(path), Catch::Contains(path + ":1: a NUL byte"));
    write_bytes(path, "\x89PNG\r\n\x1a\n");
    CHECK_THROWS_WITH(read_csv(path), Catch::Contains(":2: control byte \\x1A") && Catch::Contains("binary"));
    write_bytes(path, "\x1f\x8b\x08\x00");
    CHECK_THROWS_WITH(read_csv(path), Catch::Contains("gzip"));
    write_bytes(path, "\xEF\xBB\xBF");
    CHECK_THROWS_WITH(read_csv(path), Catch::Contains("is empty"));
    std::remove(path.c_str());
    const auto folder = std::filesystem::temp_directory_path().string();
    CHECK_THROWS_WITH(read_csv(folder), Catch::Contains("cannot open") && Catch::Contains("folder"));
    CHECK_THROWS_WITH(read_csv(temp_path("missing.csv")), Catch::Contains("No such file"));
}

TEST_CASE("errors name the file, the line and the column", "[io][csv][errors]") {
    const auto path = temp_path("cells.csv");
    write_bytes(path, "t,u,y\r\n0,1,2\r\n1,2,\r\n");
    CHECK_THROWS_WITH(read_csv(path), Catch::StartsWith("read_csv: " + path + ":3: column 3 ('y'): the cell is empty"));
    write_bytes(path, "t,u,y\n0,1,2\n\n1,inf,2\n");
    CHECK_THROWS_WITH(read_csv(path), Catch::Contains(path + ":4: column 2 ('u'): cell 'inf' is not a finite number"));
    write_bytes(path, "t,u,t\n");
    CHECK_THROWS_WITH(read_csv(path), Catch::Contains(":1: columns 1 and 3 are both named 't'"));
    // a cell that is long or holds odd bytes is shortened and escaped
    write_bytes(path, "a\n" + std::string(100, 'z') + "\n");
    CHECK_THROWS_WITH(read_csv(path), Catch::Contains("'" + std::string(40, 'z') + "...'"));
    std::remove(path.c_str());
}

TEST_CASE("a missing column lists the columns there are", "[io][csv][errors]") {
    const auto path = temp_path("names.csv");
    write_bytes(path, "t_s,Voltage,sensor\n0,1,2\n");
    const table t = read_csv(path);
    CHECK_THROWS_AS(t.column("u"), std::out_of_range);
    CHECK_THROWS_WITH(t.column("u"), Catch::Contains("no column named 'u' in '" + path + "'") &&
                                         Catch::Contains("its 3 columns are 't_s', 'Voltage', 'sensor'"));
    CHECK_THROWS_WITH(t.column("voltage"), Catch::Contains("did you mean 'Voltage'?"));
    // the identification path says the same
    CHECK_THROWS_WITH(read_identification_data(path, {"voltage"}, {"sensor"}),
                      Catch::Contains("did you mean 'Voltage'?"));
    std::remove(path.c_str());
}

TEST_CASE("CSV to identification data: names, checks and the file in the message", "[io][csv][ident]") {
    const auto path = temp_path("id.csv");
    write_bytes(path, "\xEF\xBB\xBF\"t\";\"u\";\"y\"\r\n0;1;2\r\n1;3;4\r\n2;5;6\r\n");
    const identification_data d = read_identification_data(path, {"u"}, {"y"}, 0.25);
    CHECK(d.samples() == 3);
    CHECK(d.u(2, 0) == 5.0);
    CHECK(d.y(1, 0) == 4.0);
    CHECK(d.dt == 0.25);
    write_bytes(path, "u,y\n1,2\n");
    CHECK_THROWS_WITH(read_identification_data(path, {"u"}, {"y"}),
                      Catch::Contains("at least 2 are needed") && Catch::Contains("data from '" + path + "'"));
    std::remove(path.c_str());
    // from a table held in memory
    const auto t = parse_csv("u1,u2,y\n1,2,3\n4,5,6\n7,8,9\n");
    const identification_data m = make_identification_data(t, {"u1", "u2"}, {"y"});
    CHECK(m.inputs() == 2);
    CHECK(m.u(1, 1) == 5.0);
    CHECK_THROWS_AS(make_identification_data(t, {"u1"}, {"y"}, -1.0), std::invalid_argument);
}

TEST_CASE("the shipped data sets read as a plain split-and-strtod reader reads them", "[io][csv]") {
    // Backward compatibility: the files the examples and tests use give the
    // same numbers through the new reader as through the simplest one.
    for (const char* name : {"/daisy/robot_arm.csv", "/slicot/ib01_example.csv"}) {
        const std::string path = std::string(SLOOP_DATA_DIR) + name;
        if (!std::filesystem::exists(path)) {
            WARN("SKIPPED: " << path << " not found");
            continue;
        }
        const table t = read_csv(path);
        std::ifstream in(path);
        std::string line;
        std::getline(in, line);
        std::size_t row = 0;
        bool same = true;
        while (std::getline(in, line)) {
            std::istringstream cells(line);
            std::string cell;
            for (std::size_t j = 0; std::getline(cells, cell, ','); ++j)
                same = same && same_bits(t.columns.at(j).at(row), strtod_of(cell));
            ++row;
        }
        CHECK(row == t.rows());
        CHECK(same);
    }
}
}  // namespace io_csv_read_test
