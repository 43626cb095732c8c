// libFuzzer target: the identification data path on arbitrary bytes. CSV
// text -> table -> make_identification_data (first column as input, last as
// output, and a two-input variant) -> for a small record an ARX(2,2,1) fit,
// its simulated output and its goodness of fit. Each step either succeeds with
// finite numbers or throws its documented exception, named by its function.
#include "fuzz_check.hpp"

#include <sloop/ident/arx.hpp>
#include <sloop/ident/data.hpp>
#include <sloop/ident/fit.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <stdexcept>

using sloop_fuzz::require;
using sloop_fuzz::require_named;

namespace {

// n4sid or refinement would dominate the time budget; ARX on a short record
// is one QR and exercises the same data checks.
constexpr Eigen::Index max_arx_samples = 2000;

void identify(const sloop::identification_data& d) {
    require(d.samples() >= 2 && d.u.allFinite() && d.y.allFinite() && d.dt > 0,
            "make_identification_data let bad data through");
    if (d.inputs() != 1 || d.outputs() != 1 || d.samples() > max_arx_samples) return;
    sloop::arx_model<2, 2, 1> m;
    try {
        m = sloop::arx<2, 2, 1>(d.u, d.y, d.dt);
    } catch (const std::invalid_argument& e) {
        require_named(e.what(), "arx: ");
        return;
    } catch (const std::domain_error& e) {
        require_named(e.what(), "arx: ");
        return;
    }
    require(m.a.allFinite() && m.b.allFinite(), "arx returned non-finite coefficients without an error");
    require(std::isfinite(m.noise_variance) && m.noise_variance >= 0, "arx returned a bad noise variance");
    const auto ss = m.state_space();
    const Eigen::VectorXd y = sloop::simulate_output(ss, sloop::vector<double, 2>::Zero().eval(), d.u);
    require(y.size() == d.samples(), "simulate_output changed the record length");
    try {
        const auto f = sloop::goodness_of_fit_per_output(d.y, y);
        // +-inf is the documented answer of a model whose simulation diverges
        require(!std::isnan(f(0)), "goodness_of_fit is NaN");
    } catch (const std::domain_error& e) {
        require_named(e.what(), "goodness_of_fit: ");  // a constant output
    }
}

void from_table(const sloop::table& t, const std::vector<std::string>& in, const std::vector<std::string>& out) {
    try {
        identify(sloop::make_identification_data(t, in, out, 1e-3));
    } catch (const std::invalid_argument& e) {
        require_named(e.what(), "make_identification_data: ");
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    sloop::table t;
    try {
        t = sloop::parse_csv(std::string_view(reinterpret_cast<const char*>(data), size), "<fuzz>");
    } catch (const std::runtime_error& e) {
        require_named(e.what(), "parse_csv: ");
        return 0;
    }
    // a name that is not there: out_of_range, naming the table
    std::string absent = t.names.front() + "?";
    while (std::find(t.names.begin(), t.names.end(), absent) != t.names.end()) absent += '?';
    try {
        (void)sloop::make_identification_data(t, {absent}, {t.names.back()});
        sloop_fuzz::fail("a missing column was accepted");
    } catch (const std::out_of_range& e) {
        require_named(e.what(), "table: no column named");
    }
    if (t.names.size() >= 2) from_table(t, {t.names.front()}, {t.names.back()});
    if (t.names.size() >= 3) from_table(t, {t.names[0], t.names[1]}, {t.names.back()});
    if (t.names.size() == 1) from_table(t, {t.names[0]}, {t.names[0]});
    return 0;
}
