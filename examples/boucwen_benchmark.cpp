// The Bouc-Wen hysteretic benchmark (Noel & Schoukens 2016): simulate the
// system with its published parameters on the test multisine, then fit the
// parameters from the training multisine alone, starting 30 % off, and
// compare the test RMSE with the published PNLSS and dynoNet results.
//
//   sloop_boucwen_benchmark [--data DIR] [--csv FILE]

#include <sloop/hysteresis/bouc_wen.hpp>
#include <sloop/hysteresis/grey_box_fit.hpp>
#include <sloop/io/csv.hpp>
#include <sloop/sim/response.hpp>

#include "common/data_files.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

using namespace sloop;

namespace {
constexpr double fs = 750.0;
constexpr int period = 8192;  // the multisines repeat every 8192 samples

double rmse(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
    return std::sqrt((a - b).squaredNorm() / static_cast<double>(a.size()));
}

// Steady state: three periods from rest, the last one kept (the slowest
// linear mode decays with cL / (2 mL) = 2.5 1/s, a period lasts 10.9 s).
constexpr response_options steady{.hold = input_hold::band_limited, .substeps = 4, .periods = 3};

template <class T>
bouc_wen_oscillator<T> model_from(const vector<T, 7>& scaled, const vector<double, 7>& unit) {
    bouc_wen_oscillator<T> m;
    m.mL = scaled(0) * unit(0);
    m.cL = scaled(1) * unit(1);
    m.kL = scaled(2) * unit(2);
    m.alpha = scaled(3) * unit(3);
    m.beta = scaled(4) * unit(4);
    m.gamma = scaled(5) * unit(5);
    m.delta = scaled(6) * unit(6);
    m.nu = T(1);
    return m;
}
}  // namespace

int main(int argc, char** argv) {
    const std::string dir = paper::data_dir(argc, argv);
    std::string csv_out;
    for (int i = 1; i + 1 < argc; ++i)
        if (std::string(argv[i]) == "--csv") csv_out = argv[i + 1];
    const table test = read_csv(paper::require_data_file(dir, "boucwen/test_multisine.csv", "sloop_boucwen_benchmark"));
    const table train = read_csv(paper::require_data_file(dir, "boucwen/train_multisine.csv", "sloop_boucwen_benchmark"));
    const Eigen::VectorXd u_test = test.vector_of("u");
    const Eigen::VectorXd y_test = test.vector_of("y");
    const Eigen::VectorXd u_all = train.vector_of("u");
    const Eigen::VectorXd y_all = train.vector_of("y");

    const bouc_wen_oscillator<double> bw{};
    const Eigen::VectorXd y_true = response(bw, u_test, 1.0 / fs, steady);
    const Eigen::VectorXd y_zoh =
        response(bw, u_test, 1.0 / fs, {.hold = input_hold::zero_order, .substeps = 4, .periods = 3});
    std::printf("true-parameter test RMSE: %.4g\n", rmse(y_true, y_test));
    std::printf("  (same with zero-order hold of the input: %.4g)\n", rmse(y_zoh, y_test));

    // Training target: the five periods of the training record averaged
    // after the first (transient) one, which also averages the noise down.
    const Eigen::VectorXd u_train = u_all.head(period);
    Eigen::VectorXd y_train = Eigen::VectorXd::Zero(period);
    const int periods = static_cast<int>(y_all.size() / period);
    for (int p = 1; p < periods; ++p) y_train += y_all.segment(p * period, period);
    y_train /= static_cast<double>(periods - 1);

    // Start 30 % off, alternating in sign; fit scale factors on the start
    // values so that every unknown is of order one. nu = 1 stays fixed: with
    // nu = 1 only beta*gamma and beta*delta are identifiable, which the
    // damping of Levenberg-Marquardt copes with.
    vector<double, 7> truth;
    truth << 2, 10, 5e4, 5e4, 1e3, 0.8, -1.1;
    vector<double, 7> start = truth;
    for (int i = 0; i < 7; ++i) start(i) *= (i % 2 == 0) ? 1.3 : 0.7;
    const auto residuals = [&](const auto& th) {
        using T = typename std::decay_t<decltype(th)>::Scalar;
        const Eigen::Matrix<T, Eigen::Dynamic, 1> yh = response(model_from<T>(th, start), u_train, 1.0 / fs, steady);
        return Eigen::Matrix<T, Eigen::Dynamic, 1>(yh - y_train.cast<T>());
    };
    const auto fit = fit_grey_box<7>(residuals, vector<double, 7>::Ones(), levenberg_marquardt{.max_iterations = 60});
    const auto fitted = model_from<double>(fit.x, start);
    const Eigen::VectorXd y_fit = response(fitted, u_test, 1.0 / fs, steady);
    std::printf("fitted parameters (mL cL kL alpha beta gamma delta), %ld iterations, %s:\n", fit.iterations,
                std::string(to_string(fit.reason)).c_str());
    std::printf("  start  %.4g %.4g %.4g %.4g %.4g %.4g %.4g\n", start(0), start(1), start(2), start(3), start(4),
                start(5), start(6));
    std::printf("  fitted %.4g %.4g %.4g %.4g %.4g %.4g %.4g\n", fitted.mL, fitted.cL, fitted.kL, fitted.alpha,
                fitted.beta, fitted.gamma, fitted.delta);
    std::printf("  true   %.4g %.4g %.4g %.4g %.4g %.4g %.4g\n", truth(0), truth(1), truth(2), truth(3), truth(4),
                truth(5), truth(6));
    std::printf("  identifiable products beta*gamma %.5g (true 800), beta*delta %.5g (true -1100)\n",
                fitted.beta * fitted.gamma, fitted.beta * fitted.delta);
    std::printf("start-value test RMSE: %.4g\n", rmse(response(model_from<double>(vector<double, 7>::Ones(), start),
                                                             u_test, 1.0 / fs, steady),
                                                    y_test));
    std::printf("fitted test RMSE: %.4g\n", rmse(y_fit, y_test));
    std::printf("published test RMSE: PNLSS 1.87e-5, dynoNet 4.52e-5, NFIR 1.63e-4\n");

    if (!csv_out.empty()) {
        std::ofstream f(csv_out);
        f << "t_s,u_N,y_measured_m,y_true_params_m,y_zoh_m,y_fitted_m\n";
        f.precision(10);
        for (Eigen::Index k = 0; k < u_test.size(); ++k)
            f << static_cast<double>(k) / fs << ',' << u_test(k) << ',' << y_test(k) << ',' << y_true(k) << ','
              << y_zoh(k) << ',' << y_fit(k) << '\n';
    }
    return 0;
}
