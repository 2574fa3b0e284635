// The robot's parameter family for the guaranteed margin: the linearization and its interval
// enclosure over the spread parameters.
#include "motobalance/robot/robust_margin.hpp"

#include "motobalance/plant/motorcycle.hpp"
#include "motobalance/plant/parameter_box.hpp"

namespace motobalance::robot {

sim::PlantFamily spread_family(const plant::RobotParameters& nominal) {
  nominal.validate();
  sim::PlantFamily f;
  f.parameters = plant::kSpreadParameters;
  f.C = plant::Motorcycle(nominal).linearize().C;
  f.at = [nominal](const Vector& q) {
    plant::LinearMatrices m = plant::Motorcycle(plant::scaled_parameters(nominal, q)).linearize();
    return sim::PlantFamily::Matrices{std::move(m.A), std::move(m.B)};
  };
  f.enclose = [nominal](const Vector& lo, const Vector& hi) {
    plant::LinearEnclosure e = plant::linear_enclosure(nominal, lo, hi);
    const Vector mid = 0.5 * (lo + hi);
    plant::LinearEnclosure c = plant::linear_enclosure(nominal, mid, mid);
    // The half-widths as seen from `mid`, rounded up.
    const Vector half = (hi - mid).cwiseMax(mid - lo) * (1.0 + 1e-15);
    return sim::PlantFamily::Enclosure{std::move(e.A), std::move(e.B), std::move(e.dA), std::move(e.dB),
                                       half,           std::move(c.A), std::move(c.B)};
  };
  return f;
}

sim::RobustMargin spread_margin(const plant::RobotParameters& nominal, const design::DigitalController& c,
                                const sim::CommandDelay& delay, const sim::RobustMarginOptions& options) {
  return sim::robust_margin(spread_family(nominal), c, delay, options);
}

}  // namespace motobalance::robot
