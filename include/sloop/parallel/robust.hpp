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
        std::vector<K> j(plants->size());
        if constexpr (std::is_same_v<K, double>) {
            plant_batch<W>(loop, std::span<const P>(*plants), cost, std::span<double>(j));
        } else {
            for (std::size_t i = 0; i < j.size(); ++i) j[i] = cost(loop.with_plant((*plants)[i]));
        }
        return combine(j);
    }

private:
    // One aggregation for both paths, so that the value on dual numbers is
    // the value on double: +inf if any plant's loop diverged.
    template <class K>
    [[nodiscard]] K combine(const std::vector<K>& j) const {
        K acc = K(0);
        for (std::size_t i = 0; i < j.size(); ++i) {
            if (!is_finite(j[i])) return K(std::numeric_limits<double>::infinity());
            if (aggregate == plant_aggregate::mean)
                acc += j[i];
            else
                acc = i == 0 ? j[i] : select(j[i] > acc, j[i], acc);
        }
        return aggregate == plant_aggregate::mean ? K(acc / K(static_cast<double>(j.size()))) : acc;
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
