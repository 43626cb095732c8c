#pragma once
// The stages of the main job (paper_reproduction.cpp), each compiled in its
// own translation unit so that they build in parallel and none holds every
// capability of the library at once: what a stage needs from another is
// passed by value here, and each writes its CSV files and report section.

#include "../common/paper_system.hpp"
#include "../common/progress.hpp"
#include "../common/report_writer.hpp"

#include <sloop/control/pid.hpp>
#include <sloop/io/csv.hpp>

#include <Eigen/Core>

#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace paper {

// What every stage reads and writes.
struct stage_context {
    const run_options& opt;
    std::filesystem::path out;  // the staged report folder
    report_writer& rep;
    stage_log& log;
    double dt_b;  // scenario B's sample time, 1 / --rate
};

// The tuned controllers: scenario A (continuous, ideal derivative) and B
// (sampled, filtered derivative, clamping), what later stages analyse.
struct tuned_gains {
    sloop::pid<double> continuous;
    sloop::pid<double> sampled;
    double tf_b = 0.0;
};

void experiment_and_identification(stage_context& c);   // stages 1 and 2
void stability(stage_context& c);                      // stage 3
tuned_gains tuning(stage_context& c);                  // stage 4, with Fig. 11
void tracking(stage_context& c, const tuned_gains& g);  // stage 5
void compensation(stage_context& c);                   // stage 6
void frequency(stage_context& c, const tuned_gains& g); // stage 7: margins, Bode and Nyquist
inline constexpr int stage_count = 7;

// A CSV file of the report; a failed write (a full disk) is an error of
// --out, exit code 2, like an unwritable folder found at the start.
inline void save_csv(const std::filesystem::path& folder, const std::string& name,
                     const std::vector<std::string>& names, const std::vector<std::vector<double>>& columns) {
    try {
        sloop::write_csv((folder / name).string(), names, columns);
    } catch (const std::runtime_error& e) {
        throw usage_error(e.what());
    }
}

inline std::vector<double> col(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

// Scenario B's controller: the gains with a derivative filter and clamping.
inline sloop::pid<double> sampled_pid(double kp, double ki, double kd, double tf) {
    return sloop::pid<double>{.kp = kp, .ki = ki, .kd = kd, .filter_time = tf, .windup = sloop::anti_windup::clamping};
}

template <class Trace>
double rms(const Trace& tr) {
    double s = 0;
    for (const auto& e : tr.error) s += e(0) * e(0);
    return std::sqrt(s / static_cast<double>(tr.size()));
}

template <class Trace>
double rail_fraction(const Trace& tr) {
    std::size_t n = 0;
    for (const auto& v : tr.drive) n += (v(0) <= v_min || v(0) >= v_max);
    return 100.0 * static_cast<double>(n) / static_cast<double>(tr.size());
}

}  // namespace paper
