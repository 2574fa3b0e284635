# The firmware checks on the robot's processor (issue 11, part 3): the embedded layer and exported
# gains headers cross-compiled for the Cortex-M0+ with Debian's gcc-arm-none-eabi, a replay image
# run under qemu-system-arm (micro:bit, Cortex-M0, semihosting) whose outputs must be bit for bit
# those of the host build, and instructions per control step counted with a TCG plugin.
# docs/firmware-target.md explains the tests and the numbers. Without the toolchain (or QEMU) the
# tests that need it report themselves skipped; scripts/deps.sh test installs both.

set(target_dir ${CMAKE_CURRENT_SOURCE_DIR})
set(gen ${CMAKE_CURRENT_BINARY_DIR}/generated)

# The exported controllers every image carries: entry id, design, gains. One of each embedded
# class the exporter writes (StateFeedback, Pid, ObserverCompensator as LQG and as an observer
# compensator, StateSpaceLaw for an emulated continuous compensator). More entries: add a line.
# Options after the gains go to export as they are: the Tustin emulation of
# compensator.place.case4.x5 is unstable at 100 Hz (spectral radius 1.19), which export refuses
# for a robot; the replay feeds a recorded sensor sequence and compares outputs bit for bit, so
# that entry is there for its class (StateSpaceLaw) and is written with --allow-unstable.
set(motobalance_target_entries
    "lqr_case2 lqr.case2 continuous"
    "pid_pidtune pid.pidtune continuous"
    "lqg_case1 lqg.case1 redesign"
    "compensator_lqr_case1_x5 compensator.lqr.case1.x5 redesign"
    "compensator_place_case4_x5 compensator.place.case4.x5 continuous --allow-unstable"
    "hinf_spread40 hinf.spread40 continuous")
set(entry_ids "")
foreach(line IN LISTS motobalance_target_entries)
  separate_arguments(f UNIX_COMMAND "${line}")
  list(GET f 0 id)
  list(GET f 1 design)
  list(GET f 2 gains)
  set(export_options "")
  list(LENGTH f fields)
  if(fields GREATER 3)
    list(SUBLIST f 3 -1 export_options)
  endif()
  list(APPEND entry_ids ${id})
  set(header ${gen}/gains/${id}/gains.h)
  add_custom_command(OUTPUT ${header}
                     COMMAND ${CMAKE_COMMAND} -E make_directory ${gen}/gains/${id}
                     COMMAND motobalance_cli export --design ${design} --gains ${gains} ${export_options}
                             --out ${header}
                     DEPENDS motobalance_cli COMMENT "motobalance export --design ${design} --gains ${gains}"
                     VERBATIM)
  set(gains_header_${id} ${header})
endforeach()

# The entry lists (entries.inc) of the programs: the replay has every entry and the baseline.
function(motobalance_entry_list name)
  set(content "")
  foreach(id IN LISTS ARGN)
    string(APPEND content "MOTOBALANCE_CONTROLLER(${id})\n")
  endforeach()
  file(GENERATE OUTPUT ${gen}/lists/${name}/entries.inc CONTENT "${content}")
endfunction()
motobalance_entry_list(replay baseline ${entry_ids})

# The recorded sensor sequence, from the simulated kit robot under the first entry's design.
list(GET entry_ids 0 sequence_entry)
add_executable(motobalance_sensor_sequence sensor_sequence.cpp ${gains_header_${sequence_entry}})
target_include_directories(motobalance_sensor_sequence PRIVATE ${gen}/gains/${sequence_entry})
target_link_libraries(motobalance_sensor_sequence PRIVATE motobalance::motobalance motobalance_options)
set(sequence_header ${gen}/sequence/sensor_sequence.h)
add_custom_command(OUTPUT ${sequence_header}
                   COMMAND ${CMAKE_COMMAND} -E make_directory ${gen}/sequence
                   COMMAND motobalance_sensor_sequence ${sequence_header}
                   DEPENDS motobalance_sensor_sequence COMMENT "sensor sequence from the simulated robot" VERBATIM)

# The host build of the replay: the same sources, with no contraction into fused multiply-adds (as
# on the target, where -ffp-contract=off matters for nothing but keeps both sides one rule).
set(replay_includes ${target_dir}/replay ${target_dir}/firmware ${gen}/sequence ${gen}/lists/replay)
set(host_entry_objects "")
foreach(id IN LISTS entry_ids)
  add_library(motobalance_target_entry_${id} OBJECT replay/controller_entry.cpp ${gains_header_${id}})
  target_include_directories(motobalance_target_entry_${id} PRIVATE ${gen}/gains/${id} ${target_dir}/replay)
  target_compile_definitions(motobalance_target_entry_${id} PRIVATE MOTOBALANCE_ENTRY=${id})
  target_compile_options(motobalance_target_entry_${id} PRIVATE -ffp-contract=off)
  target_link_libraries(motobalance_target_entry_${id} PRIVATE motobalance::embedded motobalance_options)
  list(APPEND host_entry_objects $<TARGET_OBJECTS:motobalance_target_entry_${id}>)
endforeach()
add_executable(motobalance_replay_host replay/replay_main.cpp replay/markers.cpp replay/baseline_entry.cpp
                                       replay/host_target.cpp ${sequence_header} ${host_entry_objects})
target_include_directories(motobalance_replay_host PRIVATE ${replay_includes})
target_compile_options(motobalance_replay_host PRIVATE -ffp-contract=off)
target_link_libraries(motobalance_replay_host PRIVATE motobalance_options)

# The instruction counter, a QEMU plugin built with the host compiler.
# QEMU loads it with dlopen: no sanitizer runtime there, so it gets the warnings alone.
add_library(motobalance_insn_count MODULE insn_count/insn_count.cpp)
target_compile_options(motobalance_insn_count PRIVATE -Wall -Wextra -Wpedantic -Werror)

find_program(MOTOBALANCE_ARM_CXX arm-none-eabi-g++)
find_program(MOTOBALANCE_ARM_NM arm-none-eabi-nm)
find_program(MOTOBALANCE_ARM_SIZE arm-none-eabi-size)
find_program(MOTOBALANCE_QEMU_ARM qemu-system-arm)
set(install_hint "scripts/deps.sh test installs gcc-arm-none-eabi, libnewlib-dev, libstdc++-arm-none-eabi-dev and qemu-system-arm")

function(motobalance_skipped_test name why)
  add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} -E echo "SKIPPED: ${why}; ${install_hint}")
  set_tests_properties(${name} PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED:")
endfunction()

if(NOT MOTOBALANCE_ARM_CXX OR NOT MOTOBALANCE_ARM_NM OR NOT MOTOBALANCE_ARM_SIZE)
  motobalance_skipped_test(TargetCrossCompile "arm-none-eabi-g++ (gcc-arm-none-eabi) not found")
  motobalance_skipped_test(TargetQemuReplay "arm-none-eabi-g++ (gcc-arm-none-eabi) not found")
  motobalance_skipped_test(TargetInstructionCounts "arm-none-eabi-g++ (gcc-arm-none-eabi) not found")
  return()
endif()

# ---- the Cortex-M0+ builds ---------------------------------------------------------------------
# The Arduino SAMD core's code generation (-mcpu=cortex-m0plus -mthumb, no exceptions, no RTTI)
# and the freestanding rules of a -nostdlib image; soft float comes from libgcc.
set(arm_flags -mcpu=cortex-m0plus -mthumb -std=c++11 -ffreestanding -fno-exceptions -fno-rtti
              -fno-threadsafe-statics -fno-use-cxa-atexit -ffunction-sections -fdata-sections -ffp-contract=off
              -Wall -Wextra -Werror -Wdouble-promotion)
set(arm_launcher ${CMAKE_CXX_COMPILER_LAUNCHER})
set(arm_dir ${CMAKE_CURRENT_BINARY_DIR}/arm)
file(MAKE_DIRECTORY ${arm_dir}/Os ${arm_dir}/O2)

# motobalance_arm_object(VAR SOURCE OPT NAME [INCLUDES dirs...] [DEFINES defs...] [DEPENDS files...]):
# compiles SOURCE for the target at OPT (-Os, -O2) into arm/<opt>/<name>.o, stored in VAR.
function(motobalance_arm_object var source opt name)
  cmake_parse_arguments(A "" "" "INCLUDES;DEFINES;DEPENDS" ${ARGN})
  string(REPLACE "-" "" o ${opt})
  set(out ${arm_dir}/${o}/${name}.o)
  list(TRANSFORM A_INCLUDES PREPEND -I)
  list(TRANSFORM A_DEFINES PREPEND -D)
  add_custom_command(OUTPUT ${out}
                     COMMAND ${arm_launcher} ${MOTOBALANCE_ARM_CXX} ${arm_flags} ${opt} ${A_INCLUDES} ${A_DEFINES}
                             -MD -MF ${out}.d -c ${source} -o ${out}
                     DEPENDS ${source} ${A_DEPENDS} DEPFILE ${out}.d
                     COMMENT "cortex-m0plus ${opt}: ${name}.o" VERBATIM)
  set(${var} ${out} PARENT_SCOPE)
endfunction()

# motobalance_arm_image(ELF SCRIPT OBJECTS...): links a -nostdlib image with libgcc.
function(motobalance_arm_image elf script)
  add_custom_command(OUTPUT ${elf}
                     COMMAND ${MOTOBALANCE_ARM_CXX} -mcpu=cortex-m0plus -mthumb -nostdlib -Wl,--gc-sections
                             -Wl,--fatal-warnings -Wl,--no-warn-rwx-segments -L${target_dir}/firmware
                             -T ${script} -Wl,-Map=${elf}.map ${ARGN} -lgcc -o ${elf}
                     DEPENDS ${ARGN} ${target_dir}/firmware/${script} ${target_dir}/firmware/sections.ld
                     COMMENT "cortex-m0plus: linking ${elf}" VERBATIM)
endfunction()

set(arm_images "")
set(firmware_sources startup semihosting freestanding)
foreach(opt -Os -O2)
  string(REPLACE "-" "" o ${opt})
  set(objects "")
  foreach(f IN LISTS firmware_sources)
    motobalance_arm_object(obj ${target_dir}/firmware/${f}.cpp ${opt} ${f})
    list(APPEND objects ${obj})
  endforeach()
  set(runtime_${o} ${objects})
  foreach(f markers baseline_entry)
    motobalance_arm_object(obj ${target_dir}/replay/${f}.cpp ${opt} ${f} INCLUDES ${target_dir}/replay)
    list(APPEND objects ${obj})
  endforeach()
  foreach(id IN LISTS entry_ids)
    motobalance_arm_object(obj ${target_dir}/replay/controller_entry.cpp ${opt} entry_${id}
                           INCLUDES ${gen}/gains/${id} ${target_dir}/replay ${PROJECT_SOURCE_DIR}/embedded/include
                           DEFINES MOTOBALANCE_ENTRY=${id} DEPENDS ${gains_header_${id}})
    list(APPEND objects ${obj})
    set(entry_object_${o}_${id} ${obj})
  endforeach()
  motobalance_arm_object(obj ${target_dir}/replay/replay_main.cpp ${opt} replay_main INCLUDES ${replay_includes}
                         DEPENDS ${sequence_header})
  list(APPEND objects ${obj})
  motobalance_arm_image(${arm_dir}/replay${opt}.elf microbit.ld ${objects})
  list(APPEND arm_images ${arm_dir}/replay${opt}.elf)
  # Every class of the embedded layer, every member, float and double (tests/embedded).
  motobalance_arm_object(obj ${PROJECT_SOURCE_DIR}/tests/embedded/cxx11_all.cpp ${opt} embedded_all
                         INCLUDES ${PROJECT_SOURCE_DIR}/embedded/include)
  list(APPEND arm_images ${obj})
  # The firmware's board-independent loop with the Balance example's gains.
  set(fw ${PROJECT_SOURCE_DIR}/firmware/MotoBalance)
  motobalance_arm_object(obj ${target_dir}/firmware_core.cpp ${opt} firmware_core
                         INCLUDES ${fw}/src ${fw}/examples/Balance ${PROJECT_SOURCE_DIR}/embedded/include)
  list(APPEND arm_images ${obj})
  # The board's register-level watchdog and flash row (the host tests run the shim's model).
  motobalance_arm_object(obj ${fw}/src/Samd21.cpp ${opt} samd21 INCLUDES ${fw}/src DEFINES ARDUINO_ARCH_SAMD)
  list(APPEND arm_images ${obj})
endforeach()

# The size probes on the Nano 33 IoT's map, at the Arduino core's -Os: none, each entry, all.
motobalance_arm_object(probe_none ${target_dir}/replay/size_probe.cpp -Os probe_none
                       INCLUDES ${target_dir}/replay ${gen}/lists/probe_none)
motobalance_entry_list(probe_none)
motobalance_arm_image(${arm_dir}/probe-none.elf nano33iot.ld ${runtime_Os} ${probe_none})
list(APPEND arm_images ${arm_dir}/probe-none.elf)
set(probes none)
foreach(id IN LISTS entry_ids ITEMS all)
  if(id STREQUAL "all")
    set(ids ${entry_ids})
  else()
    set(ids ${id})
  endif()
  motobalance_entry_list(probe_${id} ${ids})
  motobalance_arm_object(probe_obj ${target_dir}/replay/size_probe.cpp -Os probe_${id}
                         INCLUDES ${target_dir}/replay ${gen}/lists/probe_${id})
  set(objects ${runtime_Os} ${probe_obj})
  foreach(i IN LISTS ids)
    list(APPEND objects ${entry_object_Os_${i}})
  endforeach()
  motobalance_arm_image(${arm_dir}/probe-${id}.elf nano33iot.ld ${objects})
  list(APPEND arm_images ${arm_dir}/probe-${id}.elf)
  list(APPEND probes ${id})
endforeach()
add_custom_target(motobalance_target_images ALL DEPENDS ${arm_images})

# ---- the tests -----------------------------------------------------------------------------------
string(REPLACE ";" "," probe_list "${probes}")
string(REPLACE ";" "," entry_list "${entry_ids}")
add_test(NAME TargetCrossCompile
         COMMAND ${CMAKE_COMMAND} -DNM=${MOTOBALANCE_ARM_NM} -DSIZE=${MOTOBALANCE_ARM_SIZE} -DARM_DIR=${arm_dir}
                 -DPROBES=${probe_list} -DENTRIES=${entry_list} -P ${target_dir}/check_images.cmake)
if(NOT MOTOBALANCE_QEMU_ARM)
  motobalance_skipped_test(TargetQemuReplay "qemu-system-arm not found")
  motobalance_skipped_test(TargetInstructionCounts "qemu-system-arm not found")
  return()
endif()
add_test(NAME TargetQemuReplay
         COMMAND ${CMAKE_COMMAND} -DQEMU=${MOTOBALANCE_QEMU_ARM} -DHOST=$<TARGET_FILE:motobalance_replay_host>
                 -DARM_DIR=${arm_dir} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/replay_test
                 -DRUN=${target_dir}/qemu_run.cmake -P ${target_dir}/compare_replay.cmake)
add_test(NAME TargetInstructionCounts
         COMMAND ${CMAKE_COMMAND} -DQEMU=${MOTOBALANCE_QEMU_ARM} -DNM=${MOTOBALANCE_ARM_NM}
                 -DPLUGIN=$<TARGET_FILE:motobalance_insn_count> -DARM_DIR=${arm_dir}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/count_test -DRUN=${target_dir}/qemu_run.cmake
                 -P ${target_dir}/count_instructions.cmake)
