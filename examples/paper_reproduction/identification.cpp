// Main job, stages 1 and 2: the simulated experiment of the paper's Fig. 6
// and the identification of a second-order model beside Table 1.
#include "stages.hpp"

#include "../common/experiment.hpp"

#include <sloop/ident/convert.hpp>
#include <sloop/ident/fit.hpp>
#include <sloop/ident/moesp.hpp>
#include <sloop/ident/refine.hpp>

#include <string>
#include <vector>

using namespace sloop;

namespace paper {

void experiment_and_identification(stage_context& c) {
    const auto& opt = c.opt;
    const auto& out = c.out;
    auto& rep = c.rep;
    auto& log = c.log;
    log.begin("experiment: 90 V, 100 Hz triangle into the Table 1 actuator with hysteresis, 2 nm sensor noise");
    const double dt_id = opt.quick ? 2e-6 : 1e-6;
    const auto rec = paper::triangle_experiment(dt_id, opt.quick ? 2 : 3);
    const auto n_id = rec.voltage.size();
    std::vector<double> t_id;
    for (Eigen::Index k = 0; k < n_id; ++k) t_id.push_back(static_cast<double>(k) * dt_id);
    log.done(std::to_string(n_id) + " samples at " + std::to_string(static_cast<int>(1e-3 / dt_id)) + " kHz");

    log.begin("identification: MOESP order 2, refined by simulation error (BFGS), converted to continuous time");
    const subspace_options sub{.block_rows = opt.quick ? 20 : 30, .dt = dt_id};
    const auto mo = moesp<2>(rec.voltage, rec.measured, sub);
    const auto rf = refine(mo, rec.voltage, rec.measured);
    const auto identified = d2c(rf.model);
    const auto id_sum = paper::describe(identified);
    const auto table1 = paper::describe(paper::plant());
    const double fit = goodness_of_fit(rf.model, rf.x0, rec.voltage, rec.measured);
    const Eigen::VectorXd y_model = simulate_output(rf.model, rf.x0, rec.voltage);
    save_csv(out, "experiment.csv", {"t_s", "voltage_V", "measured_m", "noise_free_m", "model_m"},
             {t_id, col(rec.voltage), col(rec.measured), col(rec.noise_free), col(y_model)});
    log.done("fit " + paper::fmt("%.2f", fit) + " %, poles " + paper::fmt("%.1f", id_sum.p1.real()) + " and " +
             paper::fmt("%.0f", id_sum.p2.real()) + " rad/s (Table 1: -344.3, -56674)");
    rep.identification(table1, id_sum, fit, rf.evaluations, dt_id, n_id);
}

}  // namespace paper
