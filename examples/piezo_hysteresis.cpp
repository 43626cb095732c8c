// Hysteresis of a real piezo stack (PI P-885.91, data of yan9a/
// DiscreteBacklashOperator): Prandtl-Ishlinskii, Maxwell-slip and Bouc-Wen
// models fitted on the first half of a 1 Hz sine record, validated on the
// second half, beside an affine model y = a v + b. Fit is the NRMSE of
// data/README.md; each model runs over the whole record so that its
// memory on the validation half comes from the measured history.
//
//   sloop_piezo_hysteresis [--data DIR] [--csv FILE]

#include <sloop/hysteresis/bouc_wen.hpp>
#include <sloop/hysteresis/fit_operators.hpp>
#include <sloop/hysteresis/grey_box_fit.hpp>
#include <sloop/io/csv.hpp>

#include "common/data_files.hpp"

#include <Eigen/QR>

#include <cstdio>
#include <fstream>
#include <string>

using namespace sloop;

namespace {
double nrmse_fit(const Eigen::VectorXd& y, const Eigen::VectorXd& yh) {
    return 100.0 * (1.0 - (y - yh).norm() / (y.array() - y.mean()).matrix().norm());
}

template <class T>
bouc_wen_hysteresis<T> bouc_wen_from(const vector<T, 5>& p, double v0) {
    return {.d = p(0), .alpha = p(1), .beta = p(2), .gamma = p(3), .initial_input = T(v0)};
}
}  // namespace

int main(int argc, char** argv) {
    const std::string dir = paper::data_dir(argc, argv);
    std::string csv_out;
    for (int i = 1; i + 1 < argc; ++i)
        if (std::string(argv[i]) == "--csv") csv_out = argv[i + 1];
    const table data = read_csv(paper::require_data_file(dir, "piezo/p885_sine_1hz.csv", "sloop_piezo_hysteresis"));
    const Eigen::VectorXd v = data.vector_of("voltage_V");
    const Eigen::VectorXd sensor = data.vector_of("sensor");
    const Eigen::Index n = v.size();
    const Eigen::Index half = n / 2;
    // The sensor grows with the drive voltage; remove the training mean.
    const double mean = sensor.head(half).mean();
    const Eigen::VectorXd y = sensor.array() - mean;
    const Eigen::VectorXd v_fit = v.head(half);
    const Eigen::VectorXd y_fit = y.head(half);

    // Affine model by least squares.
    Eigen::MatrixXd a(half, 2);
    a.col(0) = v_fit;
    a.col(1).setOnes();
    const Eigen::Vector2d ab = a.colPivHouseholderQr().solve(y_fit);
    const Eigen::VectorXd y_lin = ab(0) * v.array() + ab(1);

    const auto pi = fit_prandtl_ishlinskii<10>(v_fit, y_fit);
    const Eigen::VectorXd y_pi = pi.response(v);
    // Maxwell slip in the structure of Goldfarb & Celanovic: the elasto-slide
    // elements give the voltage as a function of the displacement (their
    // loops turn the other way round from play loops), so the model is fitted
    // from y to v and run through its exact inverse from v to y.
    const auto ms = fit_maxwell_slip<10>(y_fit, v_fit);
    const Eigen::VectorXd y_ms = ms.to_prandtl_ishlinskii().inverse().response(v);
    const Eigen::VectorXd y_ms_direct = fit_maxwell_slip<10>(v_fit, y_fit).response(v);

    // Bouc-Wen element, grey box: y = d v - h + c, five parameters as
    // factors on start values, exact Jacobian by dual numbers through the
    // per-sample recursion.
    vector<double, 5> start;
    start << ab(0), 0.2, 1.0, 0.2, ab(1);
    const auto model = [&](const auto& p) {
        using T = typename std::decay_t<decltype(p)>::Scalar;
        vector<T, 5> q;
        for (int i = 0; i < 5; ++i) q(i) = p(i) * start(i);
        return q;
    };
    const auto residuals = [&](const auto& p) {
        using T = typename std::decay_t<decltype(p)>::Scalar;
        const vector<T, 5> q = model(p);
        const auto bw = bouc_wen_from<T>(q, v_fit(0));
        const Eigen::Matrix<T, Eigen::Dynamic, 1> yh = response_of(bw, Eigen::Matrix<T, Eigen::Dynamic, 1>(v_fit.cast<T>()));
        return Eigen::Matrix<T, Eigen::Dynamic, 1>(yh.array() + q(4) - y_fit.cast<T>().array());
    };
    const auto fit = fit_grey_box<5>(residuals, vector<double, 5>::Ones());
    const vector<double, 5> q = model(fit.x);
    const auto bw = bouc_wen_from<double>(q, v(0));
    const Eigen::VectorXd y_bw = response_of(bw, v).array() + q(4);

    const auto report = [&](const char* name, const Eigen::VectorXd& yh) {
        std::printf("%-34s %10.2f %10.2f\n", name, nrmse_fit(y_fit, yh.head(half)), nrmse_fit(y.tail(n - half), yh.tail(n - half)));
    };
    std::printf("P-885.91, 1 Hz sine 0..3.6 V, %ld samples: fit on the first %ld, validate on the rest\n",
                static_cast<long>(n), static_cast<long>(half));
    std::printf("%-34s %10s %10s\n", "model", "fit %", "valid. %");
    report("affine  y = a v + b", y_lin);
    report("Prandtl-Ishlinskii, 10 plays", y_pi);
    report("Maxwell slip, 10 el., v = M[y]", y_ms);
    report("Maxwell slip, 10 el., y = M[v]", y_ms_direct);
    report("Bouc-Wen element (grey box, LM)", y_bw);
    std::printf("Bouc-Wen: d %.4g alpha %.4g beta %.4g gamma %.4g offset %.4g (%ld iterations, %s)\n", q(0), q(1),
                q(2), q(3), q(4), fit.iterations, std::string(to_string(fit.reason)).c_str());
    std::printf("PI weights:");
    for (int i = 0; i < 10; ++i) std::printf(" %.3g", pi.weights(i));
    std::printf("\nPI thresholds (V):");
    for (int i = 0; i < 10; ++i) std::printf(" %.3g", pi.thresholds(i));
    std::printf("\nMaxwell slip (y -> v): linear stiffness %.4g V/unit, element stiffness sum %.4g\n",
                ms.linear_stiffness, ms.stiffness.sum());

    if (!csv_out.empty()) {
        std::ofstream f(csv_out);
        f << "t_s,voltage_V,measured,affine,prandtl_ishlinskii,maxwell_slip,bouc_wen,validation\n";
        f.precision(10);
        const Eigen::VectorXd t = data.vector_of("t_s");
        for (Eigen::Index k = 0; k < n; ++k)
            f << t(k) << ',' << v(k) << ',' << y(k) << ',' << y_lin(k) << ',' << y_pi(k) << ',' << y_ms(k) << ','
              << y_bw(k) << ',' << (k >= half ? 1 : 0) << '\n';
    }
    return 0;
}
