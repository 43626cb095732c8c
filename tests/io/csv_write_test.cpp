// write_csv either writes the whole table or throws, and never leaves a
// truncated file or a temporary one behind: full disk, unwritable folder,
// a file-size limit hit half-way. And what it writes reads back bit for bit.
#include <sloop/io/csv.hpp>
#include <sloop/io/trace_csv.hpp>

#include <catch2/catch.hpp>

#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <bit>
#include <csignal>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

namespace io_csv_write_test {  // the names of this file stay its own in a unity build

using namespace sloop;
namespace fs = std::filesystem;

namespace {
fs::path fresh_folder(const std::string& name) {
    const auto p = fs::temp_directory_path() / ("sloop_csv_write_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(p);
    fs::create_directories(p);
    return p;
}
std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}
// Everything in the folder but the files named: leftovers of a failed write.
std::vector<std::string> others(const fs::path& folder, const std::vector<std::string>& expected) {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(folder)) {
        const auto n = e.path().filename().string();
        if (std::find(expected.begin(), expected.end(), n) == expected.end()) out.push_back(n);
    }
    return out;
}
const std::vector<std::string> names{"t", "y"};
const std::vector<std::vector<double>> cols{{0.0, 0.5, 1.0}, {1.5e-6, -2.0, 1e-310}};
}  // namespace

TEST_CASE("write_csv to a full disk is an error", "[io][csv][errors]") {
    if (!fs::exists("/dev/full")) {
        WARN("SKIPPED: no /dev/full");
        return;
    }
    const auto before = fs::status("/dev/full").type();
    CHECK_THROWS_WITH(write_csv("/dev/full", names, cols),
                      Catch::StartsWith("write_csv: ") && Catch::Contains("'/dev/full'") &&
                          Catch::Contains("No space left on device"));
    // a large table fails in the middle of the writes, not only at the flush
    std::vector<std::vector<double>> big{std::vector<double>(100000, 1.0 / 3.0)};
    CHECK_THROWS_WITH(write_csv("/dev/full", {"v"}, big), Catch::Contains("No space left on device"));
    // a device is written in place: it is still the device afterwards
    CHECK(fs::status("/dev/full").type() == before);
    CHECK(fs::status("/dev/full").type() == fs::file_type::character);
}

TEST_CASE("write_csv to a folder it cannot write is an error and leaves nothing", "[io][csv][errors]") {
    // /proc refuses new files even to root
    CHECK_THROWS_WITH(write_csv("/proc/sloop_no_such.csv", names, cols),
                      Catch::Contains("cannot write '/proc/sloop_no_such.csv'") && Catch::Contains("folder '/proc'"));
    const auto folder = fresh_folder("readonly");
    CHECK_THROWS_WITH(write_csv((folder / "missing" / "x.csv").string(), names, cols),
                      Catch::Contains("No such file or directory"));
    CHECK_THROWS_WITH(write_csv(folder.string(), names, cols), Catch::Contains("is a folder"));
    fs::permissions(folder, fs::perms::owner_read | fs::perms::owner_exec);
    if (::geteuid() != 0) {
        CHECK_THROWS_WITH(write_csv((folder / "x.csv").string(), names, cols), Catch::Contains("Permission denied"));
        CHECK(others(folder, {}).empty());
    } else {
        WARN("running as root: folder permissions do not bind, /proc stood in for a read-only folder");
    }
    fs::permissions(folder, fs::perms::owner_all);
    // a read-only file stays as it is (the rename would otherwise replace it)
    const auto ro = folder / "ro.csv";
    std::ofstream(ro) << "old\n";
    fs::permissions(ro, fs::perms::owner_read);
    CHECK_THROWS_WITH(write_csv(ro.string(), names, cols), Catch::Contains("read-only"));
    CHECK(slurp(ro) == "old\n");
    fs::remove_all(folder);
}

TEST_CASE("a write that fails half-way keeps the old file whole and removes its temporary file", "[io][csv][errors]") {
    const auto folder = fresh_folder("partial");
    const auto path = folder / "table.csv";
    write_csv(path.string(), names, cols);
    const std::string old = slurp(path);
    // A file-size limit of 4 KiB binds root too; the write past it fails
    // with EFBIG once SIGXFSZ is ignored.
    rlimit saved{};
    REQUIRE(::getrlimit(RLIMIT_FSIZE, &saved) == 0);
    const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
    rlimit small = saved;
    small.rlim_cur = 4096;
    REQUIRE(::setrlimit(RLIMIT_FSIZE, &small) == 0);
    std::vector<std::vector<double>> big{std::vector<double>(20000, 1.0 / 3.0)};
    std::string what;
    try {
        write_csv(path.string(), {"v"}, big);
    } catch (const std::runtime_error& e) {
        what = e.what();
    }
    ::setrlimit(RLIMIT_FSIZE, &saved);
    std::signal(SIGXFSZ, old_handler);
    CHECK_THAT(what, Catch::Contains("write_csv: writing '" + path.string() + "'") && Catch::Contains("too large"));
    CHECK(slurp(path) == old);
    CHECK(others(folder, {"table.csv"}).empty());
    // and the same write without the limit replaces it whole
    write_csv(path.string(), {"v"}, big);
    CHECK(read_csv(path.string()).rows() == 20000);
    CHECK(others(folder, {"table.csv"}).empty());
    fs::remove_all(folder);
}

TEST_CASE("write_csv replaces a file in place: its permissions and a link to it stay", "[io][csv]") {
    const auto folder = fresh_folder("replace");
    const auto real = folder / "real.csv", link = folder / "link.csv";
    std::ofstream(real) << "old\n";
    fs::permissions(real, fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
    fs::create_symlink(real, link);
    write_csv(link.string(), names, cols);
    CHECK(fs::is_symlink(link));
    CHECK(read_csv(real.string()).columns == cols);
    CHECK((fs::status(real).permissions() & fs::perms::all) ==
          (fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read));
    CHECK(others(folder, {"real.csv", "link.csv"}).empty());
    fs::remove_all(folder);
}

TEST_CASE("write_csv checks its arguments", "[io][csv][errors]") {
    const auto path = (fs::temp_directory_path() / "sloop_csv_write_args.csv").string();
    CHECK_THROWS_AS(write_csv(path, {"a"}, {{1.0}, {2.0}}), std::invalid_argument);
    CHECK_THROWS_WITH(write_csv(path, {"a", "b"}, {{1.0}, {2.0, 3.0}}),
                      Catch::Contains("same length") && Catch::Contains("'b' has 2 rows"));
    CHECK_THROWS_WITH(write_csv(path, {}, {}), Catch::Contains("at least one column"));
    CHECK_THROWS_WITH(write_csv(path, {std::string("a\0b", 3)}, {{1.0}}), Catch::Contains("control character"));
    CHECK_FALSE(fs::exists(path));
}

TEST_CASE("random tables with awkward names read back bit for bit", "[io][csv][property]") {
    // Seeded: names with separators, quotes, line breaks, blanks at the ends,
    // empty names; values from random bits (subnormals, -0, huge). Each
    // table goes through format_csv/parse_csv, a tenth also through a file.
    std::mt19937_64 rng(42);
    const std::string alphabet = "abcXYZ019 ,;\t|\"\r\n_-.\xC2\xB5";
    const auto folder = fresh_folder("property");
    for (int k = 0; k < 300; ++k) {
        const int ncol = 1 + static_cast<int>(rng() % 4), nrow = static_cast<int>(rng() % 6);
        std::vector<std::string> nm;
        std::vector<std::vector<double>> cs(static_cast<std::size_t>(ncol));
        for (int j = 0; j < ncol; ++j) {
            std::string n = "c" + std::to_string(j);
            const int extra = static_cast<int>(rng() % 6);
            for (int i = 0; i < extra; ++i) n.insert(rng() % (n.size() + 1), 1, alphabet[rng() % alphabet.size()]);
            if (k % 17 == 0 && j == 0) n.clear();
            while (std::find(nm.begin(), nm.end(), n) != nm.end()) n += '#';  // read_csv refuses duplicates
            nm.push_back(n);
            for (int i = 0; i < nrow; ++i) {
                double v = std::bit_cast<double>(rng());
                if (!std::isfinite(v)) v = -0.0;
                if (i % 3 == 1) v = std::bit_cast<double>(rng() & 0x800FFFFFFFFFFFFFULL);
                cs[static_cast<std::size_t>(j)].push_back(v);
            }
        }
        const std::string text = format_csv(nm, cs);
        INFO(detail::printable(text));
        const table t = parse_csv(text);
        REQUIRE(t.names == nm);
        REQUIRE(t.columns.size() == cs.size());
        bool same = true;
        for (std::size_t j = 0; j < cs.size(); ++j) {
            REQUIRE(t.columns[j].size() == cs[j].size());
            for (std::size_t i = 0; i < cs[j].size(); ++i)
                same = same && std::bit_cast<std::uint64_t>(t.columns[j][i]) == std::bit_cast<std::uint64_t>(cs[j][i]);
        }
        CHECK(same);
        if (k % 10 == 0) {
            const auto path = (folder / "t.csv").string();
            write_csv(path, nm, cs);
            CHECK(slurp(path) == text);
            CHECK(read_csv(path).columns == t.columns);
        }
    }
    CHECK(others(folder, {"t.csv"}).empty());
    fs::remove_all(folder);
}

TEST_CASE("a trace-shaped value is written one column per signal component", "[io][csv]") {
    // io knows nothing of loops: any value with sloop::trace's members will do
    struct two_output_trace {
        std::vector<double> time{0.0, 0.1};
        std::vector<vector<double, 2>> reference{vector<double, 2>(1, 2), vector<double, 2>(3, 4)},
            output{vector<double, 2>(5, 6), vector<double, 2>(7, 8)}, error = reference;
        std::vector<vector<double, 1>> command{vector<double, 1>(9), vector<double, 1>(10)}, drive = command;
    } tr;
    const auto folder = fresh_folder("trace");
    const auto path = (folder / "trace.csv").string();
    write_csv(path, tr);
    const auto t = read_csv(path);
    CHECK(t.names == std::vector<std::string>{"t", "r1", "r2", "y1", "y2", "u", "v", "e1", "e2"});
    CHECK(t.column("y2") == std::vector<double>{6, 8});
    CHECK(t.column("u") == std::vector<double>{9, 10});
    fs::remove_all(folder);
}
}  // namespace io_csv_write_test
