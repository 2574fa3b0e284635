// One control step of the balancing robot, without the board: the measurement from the raw
// sensor values, the safety supervisor, the exported controller (the embedded layer's class,
// unchanged), the soft start and the duty conversion. The board code (MotoBalance.h) reads the
// sensors, calls step() at the fixed rate and writes the duty. Board-independent, C++11, no heap.
#ifndef MOTOBALANCE_BALANCE_CORE_BALANCE_LOOP_H
#define MOTOBALANCE_BALANCE_CORE_BALANCE_LOOP_H

#include <stdint.h>

#include "balance_core/config.h"
#include "balance_core/duty.h"
#include "balance_core/imu_frame.h"
#include "balance_core/measurement.h"
#include "balance_core/supervisor.h"
#include "balance_core/telemetry.h"
#include "motobalance/embedded/experiment.hpp"

/// A test seam: the host's software-in-the-loop build defines it to corrupt the assembled
/// measurement y (3 floats) where the integers become floats; the board's build leaves it empty.
#ifndef MOTOBALANCE_MEASUREMENT_HOOK
#define MOTOBALANCE_MEASUREMENT_HOOK(y)
#endif

namespace motobalance {
namespace firmware {

/// What the board read at one tick.
struct LoopInput {
  uint32_t now_us;        ///< micros() at the tick
  ImuSample imu;          ///< the BNO055's gyro and Euler registers (valid when imu_ok)
  bool imu_ok;            ///< the burst read succeeded
  uint8_t calib_stat;     ///< the latest CALIB_STAT byte
  int32_t encoder_count;  ///< encoder1's raw count
  float battery_v;        ///< V, the latest battery reading (0: none yet; arming and the low-battery trip)
  bool encoder_ok;        ///< encoder_count was read (false: the board saw the read fail or time out)
};

/// What the board writes at one tick.
struct LoopOutput {
  int motor_duty;   ///< for M3.setDuty: whole percent, the motor's sign applied
  float u_applied;  ///< V, the voltage that duty applies (model sign; 0 when the motor is off)
  bool armed;       ///< the robot armed at this tick
};

/// The balancing loop around `Controller`, one of the embedded layer's classes (reset(x0),
/// step(y) → u saturated at ±V_max, applied(u), faulted()), normally gains.h's
/// motobalance_gains::Controller. Each step():
/// 1. y = [θ, θ̇, ω] from the IMU sample and the encoder count (MeasurementAssembler, which
///    ignores a failed or implausible count);
/// 2. the supervisor's checks, told whether the IMU sample repeats the previous one (a frozen IMU);
///    when it arms, controller.reset(z0) with z0 = start([θ, 0, 0]);
/// 3. while running: u = controller.step(y); a fault trips the supervisor; otherwise the duty is
///    duty_percent(u, V_rail, min(V_max, soft-start limit)) with V_rail the carrier's 12 V motor
///    rail (SensorConfig::motor_rail_v), and the controller is told the voltage
///    it applies (applied()), so an observer follows the rounded, limited input;
/// 4. a delay-aware controller's command goes out at the next tick (it was designed for that).
/// |u_applied| never exceeds V_max, nor the soft-start limit of the tick it was computed at.
///
/// An identification experiment (select_experiment(), docs/firmware.md "Identification
/// experiments") starts at the step the supervisor arms (its tick 0, the same arming conditions)
/// and takes its commands from embedded::ExperimentSchedule, one call per running tick:
/// - kWheel, kRelease: the schedule's voltage is the motor's, at the same tick (no controller, no
///   soft start, no one-tick shift), clamped to V_max by the same duty conversion; the supervisor
///   requires a still frame for kWheel (trip kFrameMoved); a release ends at the first tick whose
///   lean word |tilt| reaches the catch lean in LSB (catch_lsb(): 160 for 10°);
/// - kBalance: the controller balances and the schedule's PRBS is added to its command before the
///   clamp (soft start and delay as in normal balancing; the controller is told the sum);
/// - at the schedule's end (tick ticks()) or the catch lean the supervisor finishes (kFinished):
///   the motor off, latched until rearm(). Every trip of normal balancing applies throughout.
template <class Controller>
class BalanceLoop {
 public:
  typedef typename Controller::Params Params;

  BalanceLoop(const GainsInfo& gains, const Params& params, const SafetyConfig& safety,
              const SensorConfig& sensors)
      : gains_(gains),
        controller_(params),
        assembler_(sensors, gains.ts),
        supervisor_(safety, gains.ts_us, gains.v_max),
        sensors_(sensors),
        motor_sign_(sensors.motor_sign),
        motor_rail_v_(sensors.motor_rail_v),
        schedule_(embedded::ExperimentKind::kNone, embedded::ExperimentPlan(), gains.ts) {
    reset();
  }

  /// Back to the start: normal balancing, waiting for the IMU, motor off.
  void reset() {
    select_experiment(embedded::ExperimentKind::kNone, embedded::ExperimentPlan());
    supervisor_.allow_arming(true);
    assembler_.reset();
    controller_.reset(0);
    pending_duty_ = 0;
    pending_u_ = 0.0f;
    last_ = TelemetrySample();
    raw_ = RawTelemetrySample();
    raw_.battery_raw = -1;
    for (int i = 0; i < 3; ++i) y_[i] = 0.0f;
    prev_imu_ = ImuSample();
    have_imu_ = false;
  }
  /// Leaves a trip or a finished experiment: the robot arms again when held upright (the controller,
  /// or the selected experiment from its tick 0, restarts then).
  void rearm() {
    supervisor_.rearm();
    pending_duty_ = 0;
    pending_u_ = 0.0f;
    started_ = false;
    tick_ = 0;
  }
  /// Chooses what the next arming runs: kNone normal balancing, or an experiment with `plan`. The
  /// motor goes off at once (rearm()); the supervisor requires a still frame for kWheel only.
  void select_experiment(embedded::ExperimentKind kind, const embedded::ExperimentPlan& plan) {
    kind_ = kind;
    plan_ = plan;
    catch_lsb_ = catch_lsb(plan);
    supervisor_.require_still(kind == embedded::ExperimentKind::kWheel);
    rearm();
  }
  /// Whether the robot may arm (Supervisor::allow_arming): the board withholds it while an
  /// experiment's header is still being sent.
  void allow_arming(bool on) { supervisor_.allow_arming(on); }
  /// The selected experiment (kNone: normal balancing) and its plan.
  embedded::ExperimentKind experiment() const { return kind_; }
  const embedded::ExperimentPlan& experiment_plan() const { return plan_; }
  /// The selected experiment has armed since it was selected or re-armed (its tick 0 has run).
  bool experiment_started() const { return kind_ != embedded::ExperimentKind::kNone && started_; }
  /// The experiment's running ticks so far (the next one's k).
  uint32_t experiment_tick() const { return tick_; }

  /// One control step at in.now_us.
  LoopOutput step(const LoopInput& in) {
    bool repeated = false;
    bool encoder_ok = in.encoder_ok;
    if (in.imu_ok) {
      repeated = have_imu_ && same_sample(in.imu, prev_imu_);
      prev_imu_ = in.imu;
      have_imu_ = true;
      encoder_ok = assembler_.assemble(in.imu, in.encoder_count, in.encoder_ok, y_);
      MOTOBALANCE_MEASUREMENT_HOOK(y_);
    }
    const bool finite = all_finite(y_);
    SupervisorInput s;
    s.now_us = in.now_us;
    s.theta = y_[0];
    s.theta_dot = y_[1];
    s.finite = finite;
    s.imu_ok = in.imu_ok;
    s.imu_repeated = repeated;
    s.calib_stat = in.calib_stat;
    s.battery_v = in.battery_v;
    s.encoder_ok = encoder_ok;
    LoopOutput out;
    out.armed = supervisor_.update(s);
    if (out.armed) {
      const float x0[3] = {y_[0], 0.0f, 0.0f};
      float z0[3];
      gains_.start(x0, z0);
      controller_.reset(z0);
      pending_duty_ = 0;
      pending_u_ = 0.0f;
      schedule_ = embedded::ExperimentSchedule(kind_, plan_, gains_.ts);
      started_ = true;
      tick_ = 0;
    }
    int duty = 0;
    float u_applied = 0.0f;
    const bool open_loop =
        kind_ == embedded::ExperimentKind::kWheel || kind_ == embedded::ExperimentKind::kRelease;
    if (supervisor_.state() == RunState::kRunning) {
      if (open_loop) {
        run_open_loop(duty, u_applied);
      } else {
        run_controller(in.now_us, duty, u_applied);
      }
      if (kind_ != embedded::ExperimentKind::kNone) ++tick_;
    }
    if (supervisor_.state() != RunState::kRunning) {
      duty = 0;
      u_applied = 0.0f;
      pending_duty_ = 0;
      pending_u_ = 0.0f;
    }
    // An open-loop schedule's voltage goes out at its own tick: it has no controller to be late for.
    if (gains_.delay_aware && !open_loop) {
      const int d = duty;
      const float u = u_applied;
      duty = pending_duty_;
      u_applied = pending_u_;
      pending_duty_ = d;
      pending_u_ = u;
    }
    out.motor_duty = motor_sign_ * duty;
    out.u_applied = u_applied;
    record(in, duty, u_applied);
    record_raw(in, out.motor_duty);
    return out;
  }

  /// The telemetry of the last step.
  const TelemetrySample& telemetry() const { return last_; }
  /// The identification telemetry of the last step: the raw words, the count and the duty as they
  /// were read and written (battery_raw and drops are the board's: MotoBalance.h fills them).
  const RawTelemetrySample& raw_telemetry() const { return raw_; }
  /// The sensor conventions the loop was made with (the identification capture's first line).
  const SensorConfig& sensors() const { return sensors_; }
  /// The last measurement y = [θ, θ̇, ω].
  const float* measurement() const { return y_; }
  const Supervisor& supervisor() const { return supervisor_; }
  const Controller& controller() const { return controller_; }
  const GainsInfo& gains() const { return gains_; }

 private:
  // One running tick of kWheel or kRelease: the schedule's voltage, or the end of the experiment.
  void run_open_loop(int& duty, float& u_applied) {
    const int32_t word = have_imu_ ? int32_t(prev_imu_.euler[sensors_.lean_euler_index]) : 0;
    if (kind_ == embedded::ExperimentKind::kRelease && (word >= catch_lsb_ || word <= -catch_lsb_)) {
      supervisor_.finish();
      return;
    }
    if (schedule_.finished(tick_)) {
      supervisor_.finish();
      return;
    }
    duty = duty_percent(schedule_.command(tick_), motor_rail_v_, gains_.v_max);
    u_applied = duty_volts(duty, motor_rail_v_);
  }
  // One running tick of the controller: normal balancing, or kBalance with its excitation added.
  void run_controller(uint32_t now_us, int& duty, float& u_applied) {
    const bool excited = kind_ == embedded::ExperimentKind::kBalance;
    if (excited && schedule_.finished(tick_)) {
      supervisor_.finish();
      return;
    }
    float u = controller_.step(y_);
    if (controller_.faulted() || !(u - u == 0.0f)) {
      supervisor_.trip(TripReason::kController);
      return;
    }
    if (excited) u += schedule_.command(tick_);
    float limit = supervisor_.voltage_limit(now_us);
    if (limit > gains_.v_max) limit = gains_.v_max;
    // The duty is a fraction of the carrier's 12 V motor rail, whatever the cell's voltage.
    duty = duty_percent(u, motor_rail_v_, limit);
    u_applied = duty_volts(duty, motor_rail_v_);
    controller_.applied(u_applied);
  }

  /// The release's catch lean as a lean word: catch_mdeg = round(release_catch_rad in millidegrees)
  /// (the scales line's integer), then round(catch_mdeg · 16 / 1000) LSB, half up, in integers (160
  /// for 10°), so that a host reproduces the very tick a release ends at from the log's catch_mdeg.
  static int32_t catch_lsb(const embedded::ExperimentPlan& plan) {
    int32_t mdeg = round_to_int(plan.release_catch_rad * 57295.7795f);
    if (mdeg <= 0) return 1;
    if (mdeg > 1000000) mdeg = 1000000;  // beyond any lean word: no overflow below
    return (mdeg * int32_t(bno055::kLsbPerDegree) + 500) / 1000;
  }

  static bool same_sample(const ImuSample& a, const ImuSample& b) {
    for (int i = 0; i < 3; ++i)
      if (a.gyro[i] != b.gyro[i] || a.euler[i] != b.euler[i]) return false;
    return true;
  }
  static bool all_finite(const float* y) {
    for (int i = 0; i < 3; ++i)
      if (!(y[i] - y[i] == 0.0f)) return false;
    return true;
  }
  void record(const LoopInput& in, int duty, float u_applied) {
    const float rad_to_mdeg = 57295.7795f;
    last_.t_ms = in.now_us / 1000UL;
    last_.theta_mdeg = round_to_int(y_[0] * rad_to_mdeg);
    last_.rate_mdps = round_to_int(y_[1] * rad_to_mdeg);
    last_.omega_mrad_s = round_to_int(y_[2] * 1000.0f);
    last_.u_mv = round_to_int(u_applied * 1000.0f);
    last_.duty = duty;
    last_.battery_mv = round_to_int(in.battery_v * 1000.0f);
    last_.state = int32_t(supervisor_.state());
    last_.reason = int32_t(supervisor_.reason());
  }

  // The raw words of the latest burst read (prev_imu_: this tick's when the read succeeded).
  void record_raw(const LoopInput& in, int motor_duty) {
    raw_.t_us = in.now_us;
    raw_.tilt = have_imu_ ? prev_imu_.euler[sensors_.lean_euler_index] : int16_t(0);
    raw_.rate = have_imu_ ? prev_imu_.gyro[sensors_.rate_gyro_index] : int16_t(0);
    raw_.count = in.encoder_count;
    raw_.duty = motor_duty;
    raw_.state = int32_t(supervisor_.state());
    raw_.reason = int32_t(supervisor_.reason());
  }

  GainsInfo gains_;
  Controller controller_;
  MeasurementAssembler assembler_;
  Supervisor supervisor_;
  SensorConfig sensors_;
  int motor_sign_;
  float motor_rail_v_;
  int pending_duty_;
  float pending_u_;
  float y_[3];
  ImuSample prev_imu_;
  bool have_imu_;
  TelemetrySample last_;
  RawTelemetrySample raw_;
  embedded::ExperimentKind kind_;
  embedded::ExperimentPlan plan_;
  embedded::ExperimentSchedule schedule_;  // the running experiment's, from its tick 0
  bool started_;                           // the selected experiment armed since it was selected
  uint32_t tick_;                          // its running ticks so far
  int32_t catch_lsb_;                      // the release's catch lean, in lean-word LSB
};

}  // namespace firmware
}  // namespace motobalance

#endif  // MOTOBALANCE_BALANCE_CORE_BALANCE_LOOP_H
