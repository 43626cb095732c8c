// CSV round trips and the errors a malformed file produces.
#include <sloop/sloop.hpp>

#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>

namespace io_csv_test {  // the names of this file stay its own in a unity build

using namespace sloop;

namespace {
std::string temp_path(const std::string& name) {
    return (std::filesystem::temp_directory_path() / ("sloop_csv_" + name)).string();
}
void write_text(const std::string& path, const std::string& text) { std::ofstream(path) << text; }
}  // namespace

TEST_CASE("columns survive a write and a read to the last bit", "[io]") {
    const auto path = temp_path("roundtrip.csv");
    const std::vector<double> a{0.1, 1e-300, -2.5e17}, b{1.0 / 3.0, 6.173e6, -0.0};
    write_csv(path, {"a", "b"}, {a, b});
    const auto t = read_csv(path);
    REQUIRE(t.names == std::vector<std::string>{"a", "b"});
    REQUIRE(t.rows() == 3);
    CHECK(t.column("a") == a);
    CHECK(t.column("b") == b);
    CHECK(t.vector_of("b")(1) == 6.173e6);
    CHECK_THROWS_WITH(t.column("c"), Catch::Contains("no column named 'c'"));
    std::remove(path.c_str());
}

TEST_CASE("read_csv names the line and cell that are wrong", "[io][errors]") {
    const auto path = temp_path("bad.csv");
    write_text(path, "u,y\n1,2\n3,nan\n");
    CHECK_THROWS_WITH(read_csv(path), Catch::Contains(":3:") && Catch::Contains("not a finite number"));
    write_text(path, "u,y\n1,2\n3\n");
    CHECK_THROWS_WITH(read_csv(path), Catch::Contains("expected 2 cells, found 1"));
    write_text(path, "u,y\n1,2x\n");
    CHECK_THROWS_WITH(read_csv(path), Catch::Contains("'2x'"));
    write_text(path, "");
    CHECK_THROWS_WITH(read_csv(path), Catch::Contains("empty"));
    std::remove(path.c_str());
    CHECK_THROWS_WITH(read_csv(temp_path("missing.csv")), Catch::Contains("cannot open"));
}

TEST_CASE("a trace is written with one column per signal", "[io]") {
    state_space<double, 1, 1, 1> p;
    p.A << -1.0;
    p.B << 1.0;
    p.C << 1.0;
    pid<double> c;
    c.kp = 1.0;
    const auto tr = simulate(closed_loop(step<double>{}, c, p), horizon<double>{.dt = 0.1, .duration = 1.0});
    const auto path = temp_path("trace.csv");
    write_csv(path, tr);
    const auto t = read_csv(path);
    CHECK(t.names == std::vector<std::string>{"t", "r", "y", "u", "v", "e"});
    REQUIRE(t.rows() == tr.size());
    CHECK(t.column("y")[5] == tr.output[5](0));
    std::remove(path.c_str());
}
}  // namespace io_csv_test
