// A program outside the project using the installed library through find_package(motobalance).
#include <iostream>
#include <motobalance/analysis/poles_zeros.hpp>
#include <motobalance/lti/conversions.hpp>
#include <motobalance/plant/motorcycle.hpp>

int main() {
  const motobalance::plant::Motorcycle bike(motobalance::plant::kit_rev2());
  const auto sys = motobalance::plant::plant_model(bike.linearize());
  const auto p = motobalance::analysis::pole(sys);
  std::cout << "unstable pole " << p(0).real() << "\n";
  return p(0).real() > 9.0 && p(0).real() < 10.5 ? 0 : 1;
}
