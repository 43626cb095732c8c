#pragma once
// Robust costs: one cost of a loop over a set of plants (the nominal one and
// its variations), as their mean or their worst case. over_plants(plants,
// cost, aggregate) is a cost of a loop like any other, so tune takes it
// unchanged: tune(loop, over_plants(set, ise_cost), policy, lower, upper).
// On a loop on double (Nelder-Mead, population methods) the plants run W
// per recursion in lanes (plant_batch); on dual numbers (BFGS) one after
// the other, which gives the exact gradient of the mean or of the worst
// plant's cost.

#include <sloop/parallel/sweeps.hpp>

#include <limits>
#include <memory>
#include <vector>

namespace sloop {

enum class plant_aggregate { mean, worst };

template <class P, class Cost, int W = default_batch_lanes>
struct over_plants_cost {
    std::shared_ptr<const std::vector<P>> plants;
    Cost cost;
    plant_aggregate aggregate = plant_aggregate::mean;

    template <ClosedLoop L>
    [[nodiscard]] typename L::scalar_type operator()(const L& loop) const {
        using K = typename L::scalar_type;
        if constexpr (std::is_same_v<K, double>) {
            std::vector<double> j(plants->size());
            plant_batch<W>(loop, std::span<const P>(*plants), cost, std::span<double>(j));
            return combine(j);
        } else {
            K acc = K(0);
            bool first = true;
            for (const auto& p : *plants) {
                const K j = cost(loop.with_plant(p));
                if (!is_finite(j)) return K(std::numeric_limits<double>::infinity());
                if (aggregate == plant_aggregate::mean)
                    acc += j;
                else
                    acc = first ? j : select(j > acc, j, acc);
                first = false;
            }
            return aggregate == plant_aggregate::mean ? K(acc / K(static_cast<double>(plants->size()))) : acc;
        }
    }

private:
    [[nodiscard]] double combine(const std::vector<double>& j) const {
        double acc = 0.0;
        bool first = true;
        for (double x : j) {  // the same order and arithmetic as the dual path
            if (!std::isfinite(x)) return std::numeric_limits<double>::infinity();
            if (aggregate == plant_aggregate::mean)
                acc += x;
            else
                acc = first ? x : (x > acc ? x : acc);
            first = false;
        }
        return aggregate == plant_aggregate::mean ? acc / static_cast<double>(j.size()) : acc;
    }
};

// plants: at least one, all of the loop's plant type; cost: a cost of a loop
// written generically (e.g. [h](const auto& l) { return sloop::ise(l, h); }).
template <int W = default_batch_lanes, class P, class Cost>
[[nodiscard]] over_plants_cost<P, Cost, W> over_plants(std::vector<P> plants, Cost cost,
                                                       plant_aggregate aggregate = plant_aggregate::mean) {
    if (plants.empty()) throw std::invalid_argument("over_plants: plants is empty, expected at least one plant");
    for (const auto& p : plants) detail::validate_if_able(p);
    return {std::make_shared<const std::vector<P>>(std::move(plants)), std::move(cost), aggregate};
}

}  // namespace sloop
