// The firmware's board-independent part in one include: pure C++11, no Arduino header, no heap,
// no exceptions or RTTI (compiled on the host by the tests and, later, for the Cortex-M0+).
#ifndef MOTOBALANCE_BALANCE_CORE_H
#define MOTOBALANCE_BALANCE_CORE_H

#include "balance_core/balance_loop.h"
#include "balance_core/calibration.h"
#include "balance_core/config.h"
#include "balance_core/duty.h"
#include "balance_core/imu_frame.h"
#include "balance_core/measurement.h"
#include "balance_core/supervisor.h"
#include "balance_core/telemetry.h"
#include "balance_core/watchdog.h"

#endif  // MOTOBALANCE_BALANCE_CORE_H
