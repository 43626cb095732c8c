// The names the identification layer had before issue 16 still work for one
// release (README, changelog) and give what the new names give. The only
// place in the repository that uses them: their deprecation warnings are
// silenced here, and only here.

#include <catch2/catch.hpp>

#include "known_system.hpp"

#include <sloop/ident/bd_x0.hpp>  // the forwarding header
#include <sloop/ident/data.hpp>
#include <sloop/ident/fit.hpp>
#include <sloop/ident/n4sid.hpp>

#include <cstdio>
#include <filesystem>
#include <type_traits>

namespace ident_deprecated_names_test {  // the names of this file stay its own in a unity build

using namespace sloop;
using namespace ident_test;

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wdeprecated-declarations"

static_assert(std::is_same_v<id_data, identification_data>);
static_assert(std::is_same_v<bd_x0_estimate<4, 1, 1>, fit_input_matrices_result<4, 1, 1>>);

TEST_CASE("the identification names before issue 16 forward to the new ones", "[ident][deprecated]") {
    const auto truth = siso4();
    const Eigen::VectorXd u = white(600, 1, 11);
    const Eigen::VectorXd y = Eigen::VectorXd(simulate_output(truth, truth.initial_state(), u)) + white(600, 1, 12, 0.05);

    const id_data d = make_id_data(u, y, 0.5);
    CHECK(d.dt == 0.5);
    CHECK(d.y == make_identification_data(u, y, 0.5).y);

    const auto id = n4sid<4>(d);
    CHECK(fit_percent(id, u, y) == goodness_of_fit(id, u, y));
    CHECK(fit_percent(id.model, id.x0, u, y) == goodness_of_fit(id.model, id.x0, u, y));
    const Eigen::MatrixXd yhat = simulate_output(id.model, id.x0, u);
    CHECK(fit_percent_per_output(y, yhat) == goodness_of_fit_per_output(y, yhat));

    const auto old_fit = estimate_bd_x0<4, 1, 1>(id.model.A, id.model.C, u, y, true);
    const auto new_fit = fit_input_matrices<4, 1, 1>(id.model.A, id.model.C, u, y, true);
    CHECK(old_fit.B == new_fit.B);
    CHECK(old_fit.D == new_fit.D);
    CHECK(old_fit.x0 == new_fit.x0);

    const std::string path = (std::filesystem::temp_directory_path() / "sloop_deprecated_id_data.csv").string();
    write_id_data(path, d, {"u"}, {"y"});
    const id_data back = read_id_data(path, {"u"}, {"y"}, 0.5);
    const identification_data same = read_identification_data(path, {"u"}, {"y"}, 0.5);
    CHECK(back.u == same.u);
    CHECK(back.y == same.y);
    CHECK(make_id_data(parse_csv("u,y\n1,2\n3,4\n"), {"u"}, {"y"}).samples() == 2);
    std::remove(path.c_str());
}

#pragma GCC diagnostic pop

}  // namespace ident_deprecated_names_test
