// The simulated robot's power chain (RobotPlant with PlantOptions::power_chain): the driver's
// current clamp, the rail's sag against its closed form and the power balance it must satisfy,
// the torque's monotonicity the limits' proof needs, and the shutdown driver at RK4 step resolution.
#include "motobalance/robot/robot_plant.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "motobalance/core/error.hpp"
#include "motobalance/plant/robot.hpp"
#include "robot_test_support.hpp"

namespace motobalance::robot {
namespace {

using robot_test::boost_only;
using robot_test::driver_only;
using robot_test::kit;

TEST(PowerChain, WithoutAChainTheMotorGetsTheCommand) {
  const RobotPlant ideal(kit());
  for (double V : {-12.0, -3.0, 0.0, 5.0, 12.0})
    for (double w : {-400.0, 0.0, 250.0}) EXPECT_EQ(ideal.motor_voltage(V, w), V);
  EXPECT_EQ(ideal.available_power(), 0.0);
  EXPECT_FALSE(ideal.shuts_down());
}

TEST(PowerChain, TheDriverClampsTheCurrent) {
  const plant::RobotParameters& p = kit().parameters();
  for (double limit : {1.0, 0.5}) {
    const RobotPlant plant(kit(), driver_only(limit));
    // At stall the 12 V command would drive 12 / 6.48 = 1.85 A: clamped to the limit.
    EXPECT_NEAR(plant.motor_current(12.0, 0.0), limit, 1e-14);
    EXPECT_NEAR(plant.motor_current(-12.0, 0.0), -limit, 1e-14);
    EXPECT_NEAR(plant.motor_torque(12.0, 0.0), p.K_t * limit, 1e-15);
    // Braking a fast wheel: −12 V against K_e ω = 5.7 V would drive −2.7 A.
    EXPECT_NEAR(plant.motor_current(-12.0, 300.0), -limit, 1e-14);
  }
  // Below the limit the motor gets the command: (12 − 0.019 · 400) / 6.48 = 0.68 A.
  const RobotPlant plant(kit(), driver_only(1.0));
  EXPECT_EQ(plant.motor_voltage(12.0, 400.0), 12.0);
  EXPECT_NEAR(plant.motor_current(12.0, 400.0), (12.0 - p.K_e * 400.0) / p.R_m, 1e-15);
  // The derivative sees the clamp: at rest, θ̈ = (g B_1 sin θ − K_t I_lim) / J.
  const double J = kit().A1() - p.I_w_C;
  const RobotState d = plant.derivative({0.05, 0.0, 0.0, 0.0}, 12.0);
  EXPECT_NEAR(d.theta_dot, (p.g * kit().B1() * std::sin(0.05) - p.K_t * 1.0) / J, 1e-12);
}

TEST(PowerChain, TheRailSagsToTheBoostConvertersPower) {
  const plant::RobotParameters& p = kit().parameters();
  const RobotPlant plant(kit(), boost_only());
  EXPECT_NEAR(plant.available_power(), 2.8, 1e-14);
  // At stall: V_m² / R_m = 2.8 W, V_m = sqrt(6.48 · 2.8) = 4.2596 V.
  EXPECT_NEAR(plant.motor_voltage(12.0, 0.0), std::sqrt(6.48 * 2.8), 1e-13);
  EXPECT_NEAR(plant.motor_voltage(-12.0, 0.0), -std::sqrt(6.48 * 2.8), 1e-13);
  // Turning: the power the bridge draws is exactly P_avail (the balance the closed form solves).
  for (double w : {50.0, 150.0, 300.0}) {
    const double Vm = plant.motor_voltage(12.0, w);
    EXPECT_LT(Vm, 12.0);
    EXPECT_GT(Vm, p.K_e * w);
    EXPECT_NEAR(Vm * (Vm - p.K_e * w) / p.R_m, 2.8, 1e-12) << w;
  }
  // Within the power: the rail holds (2 V at stall is 0.62 W).
  EXPECT_EQ(plant.motor_voltage(2.0, 0.0), 2.0);
  // Regenerating (K_e ω = 5.7 V above the 1 V applied): no load on the rail, no sag.
  EXPECT_EQ(plant.motor_voltage(1.0, 300.0), 1.0);
  // Plugging (−12 V against K_e ω = +13.3 V) draws power from the rail too: it sags.
  const double Vb = plant.motor_voltage(-12.0, 700.0);
  EXPECT_GT(Vb, -12.0);
  EXPECT_LT(Vb, 0.0);
  EXPECT_NEAR(Vb * (Vb - p.K_e * 700.0) / p.R_m, 2.8, 1e-12);
}

TEST(PowerChain, TheCellsOwnPowerPeakBoundsTheBoost) {
  // A 1 Ω cell gives its most power at V_oc / (2 R_c) = 1.8 A, below the boost's 4 A.
  PlantOptions o;
  o.power_chain = true;
  o.power.cell_resistance = 1.0;
  EXPECT_NEAR(RobotPlant(kit(), o).available_power(), 0.85 * (3.6 - 1.8) * 1.8, 1e-14);
  // The default chain: 0.85 (3.6 − 0.05 · 4) 4 = 11.56 W.
  o.power.cell_resistance = 0.05;
  EXPECT_NEAR(RobotPlant(kit(), o).available_power(), 11.56, 1e-12);
  // The cell's rating below the boost's limit.
  o.power.cell_max_current = 2.0;
  EXPECT_NEAR(RobotPlant(kit(), o).available_power(), 0.85 * (3.6 - 0.1) * 2.0, 1e-14);
  o.power.boost_efficiency = 1.5;
  EXPECT_THROW(RobotPlant(kit(), o), InvalidArgument);
}

// The comparison argument of docs/robot-simulation.md needs T nondecreasing in V and nonincreasing
// in ω, and continuous, under every clamp.
TEST(PowerChain, TorqueIsMonotoneAndContinuous) {
  PlantOptions both = boost_only();
  both.power.driver_current_limit = 0.6;
  for (const PlantOptions& o : {driver_only(1.0), boost_only(), both}) {
    const RobotPlant plant(kit(), o);
    for (double w = -600.0; w <= 600.0; w += 7.5) {
      for (double V = -12.0; V <= 12.0; V += 0.25) {
        const double T = plant.motor_torque(V, w);
        EXPECT_GE(plant.motor_torque(V + 0.25, w), T - 1e-15) << V << " " << w;
        EXPECT_LE(plant.motor_torque(V, w + 7.5), T + 1e-15) << V << " " << w;
        EXPECT_NEAR(plant.motor_torque(V + 1e-7, w), T, 1e-9) << V << " " << w;
        EXPECT_NEAR(plant.motor_torque(V, w + 1e-7), T, 1e-9) << V << " " << w;
      }
    }
  }
}

TEST(PowerChain, ShutdownDriverTripsAndRetriesAtStepResolution) {
  const RobotPlant plant(kit(), driver_only(1.0, plant::DriverOvercurrent::kShutdown));
  EXPECT_TRUE(plant.shuts_down());
  PlantOptions open;
  open.motor_connected = false;
  const RobotPlant unpowered(kit(), open);
  // 12 V at rest asks 1.85 A: the bridge trips at the first step and, retrying every 1 ms into the
  // same stall, never conducts: the motion is the open-circuit motor's.
  RobotState x{0.02, 0.0, 0.0, 0.0}, free = x;
  DriverState driver;
  const double h = 1e-4;
  int trips = 0;
  double retry_at = -1.0;
  for (int k = 0; k < 300; ++k) {
    plant.rk4_step(x, 12.0, h, driver, k * h);
    unpowered.rk4_step(free, 12.0, h);
    if (driver.retry_at != retry_at) {  // each trip sets a new retry time, 1 ms after its step
      ++trips;
      EXPECT_NEAR(driver.retry_at, k * h + 1e-3, 1e-15) << k;
      retry_at = driver.retry_at;
    }
    ASSERT_TRUE(driver.off) << k;
    EXPECT_EQ(x.theta, free.theta) << k;
    EXPECT_EQ(x.omega, free.omega) << k;
  }
  // Tripped at 0, then at every retry (every 1 ms, to the step): 30 ms, 27 to 30 trips.
  EXPECT_GE(trips, 27);
  EXPECT_LE(trips, 30);
  // 6 V asks 0.93 A: the bridge never trips and the chain is the ideal actuator (the boost holds).
  const RobotPlant ideal(kit());
  RobotState a{0.02, 0.0, 0.0, 0.0}, b = a;
  DriverState d2;
  for (int k = 0; k < 300; ++k) {
    plant.rk4_step(a, 6.0, h, d2, k * h);
    ideal.rk4_step(b, 6.0, h);
    ASSERT_FALSE(d2.off) << k;
  }
  EXPECT_EQ(a.theta, b.theta);
  EXPECT_EQ(a.omega, b.omega);
  // A limiting driver in its place clamps instead.
  const RobotPlant limiting = plant.with_limiting_driver();
  EXPECT_FALSE(limiting.shuts_down());
  EXPECT_NEAR(limiting.motor_current(12.0, 0.0), 1.0, 1e-14);
  EXPECT_NEAR(plant.motor_current(12.0, 0.0), 12.0 / 6.48, 1e-14);  // the shutdown plant does not clamp
}

}  // namespace
}  // namespace motobalance::robot
