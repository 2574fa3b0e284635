// Every header of the embedded layer with every member function instantiated, in float and
// double: compiled by the EmbeddedCxx11 test with -std=c++11 -fno-exceptions -fno-rtti and
// warnings as errors, the way the robot's firmware compiles it (Arduino SAMD: GCC 7, gnu++11).
#include "motobalance/embedded/common.hpp"
#include "motobalance/embedded/complementary_filter.hpp"
#include "motobalance/embedded/experiment.hpp"
#include "motobalance/embedded/observer.hpp"
#include "motobalance/embedded/observer_compensator.hpp"
#include "motobalance/embedded/pid.hpp"
#include "motobalance/embedded/state_feedback.hpp"
#include "motobalance/embedded/state_space_law.hpp"

namespace motobalance {
namespace embedded {

template class StateFeedback<float, 3>;
template class StateFeedback<double, 3>;
template class DelayAwareStateFeedback<float, 3>;
template class DelayAwareStateFeedback<double, 3>;
template class Pid<float>;
template class Pid<double>;
template class ObserverCompensator<float, 3, 1>;
template class ObserverCompensator<double, 3, 1>;
template class ObserverCompensator<float, 3, 3>;
template class Observer<float, 3, 1>;
template class Observer<double, 3, 1>;
template class StateSpaceLaw<float, 3, 1>;
template class StateSpaceLaw<double, 3, 1>;
template class StateSpaceLaw<float, 4, 3>;
template class ComplementaryFilter<float>;
template class ComplementaryFilter<double>;
template ComplementaryFilter<float>::Params complementary_filter_params<float>(float, float);
template ComplementaryFilter<double>::Params complementary_filter_params<double>(double, double);

}  // namespace embedded
}  // namespace motobalance

// A loop as the firmware writes it: Params as constant aggregates, objects with static storage.
namespace {

const motobalance::embedded::ObserverCompensator<float, 3, 1>::Params kLqg = {
    {{1.0f, 0.01f, 0.0f}, {0.1f, 1.0f, 0.0f}, {0.0f, 0.0f, 0.9f}},
    {{0.5f}, {2.0f}, {0.1f}},
    {0.0f, -0.1f, 1.0f},
    {-40.0f, -4.0f, -0.05f},
    {0.0f},
    12.0f};
motobalance::embedded::ObserverCompensator<float, 3, 1> lqg(kLqg);

}  // namespace

extern "C" float motobalance_embedded_control_step(float theta) {
  const float y[1] = {theta};
  return lqg.step(y);
}

// An experiment's schedule as the firmware runs it (balance_core's experiment mode).
extern "C" float motobalance_embedded_experiment_command(unsigned k) {
  static motobalance::embedded::ExperimentSchedule schedule(motobalance::embedded::ExperimentKind::kWheel,
                                                            motobalance::embedded::ExperimentPlan(), 0.01f);
  return schedule.command(k);
}
