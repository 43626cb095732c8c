// Simulation-error refinement with BFGS and dual-number gradients: from a
// perturbed start it must reach the generating model (noise-free data: the
// minimum is zero), and never return a worse model than its start.

#include <catch2/catch.hpp>

#include "known_system.hpp"

#include <sloop/ident/n4sid.hpp>
#include <sloop/ident/refine.hpp>

namespace ident_refine_test {  // the names of this file stay its own in a unity build

using namespace sloop;
using namespace ident_test;

namespace {
discrete_state_space<double, 2, 1, 1> lightly_damped() {
    discrete_state_space<double, 2, 1, 1> m;
    m.A << 0.95, 0.2, -0.2, 0.95;
    m.B << 0.4, -0.3;
    m.C << 1.0, 0.5;
    return m;
}
}  // namespace

TEST_CASE("refine reaches the generating model from a perturbed start", "[ident][refine]") {
    const auto truth = lightly_damped();
    const Eigen::VectorXd u = white(800, 1, 71);
    vector<double, 2> x0(1.0, -0.5);
    const Eigen::VectorXd y = simulate_output(truth, x0, u);
    auto start = truth;
    start.A(0, 0) = 0.9;
    start.A(1, 0) = -0.25;
    start.B(0) = 0.5;
    const auto r = refine(start, vector<double, 2>::Zero(), u, y);
    CAPTURE(r.cost_before, r.cost_after, r.evaluations);
    CHECK(r.cost_after < 1e-12 * r.cost_before);
    CHECK(max_pole_error<2>(r.model.A, truth.A) < 1e-6);
    CHECK(markov_error(r.model, truth, 20) < 1e-6);
    CHECK((simulate_output(r.model, r.x0, Eigen::VectorXd::Zero(20)) - simulate_output(truth, x0, Eigen::VectorXd::Zero(20)))
              .cwiseAbs().maxCoeff() < 1e-5);
}

TEST_CASE("refine improves or keeps a subspace estimate on noisy data", "[ident][refine]") {
    const auto truth = lightly_damped();
    const Eigen::VectorXd u = white(2000, 1, 72);
    const Eigen::VectorXd y0 = simulate_output(truth, truth.initial_state(), u);
    const Eigen::VectorXd y = y0 + white(2000, 1, 73, 0.2);
    const auto id = n4sid<2>(u, y);
    const auto r = refine(id, u, y);
    CHECK(r.cost_after <= r.cost_before);
    CHECK(goodness_of_fit(r.model, r.x0, u, y) >= goodness_of_fit(id, u, y) - 1e-9);
    // with output-error noise the refined model is the ML estimate: its poles are within noise of the truth
    CHECK(max_pole_error<2>(r.model.A, truth.A) < 0.02);
}
}  // namespace ident_refine_test
