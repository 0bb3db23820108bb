/* A velocity-commanded robot's control loop on waylay's C ABI, shared by the Cortex-M7 firmware
 * (firmware.c, from its timer interrupt) and the host (host.c): wheel encoders into odometry,
 * one control step into cmd_vel, and the servo plant (the simulator's, through the ABI)
 * stepped on the device as the stand-in for the wheels. The scenario's values come from
 * scenario.h, which crates/ffi/tests/firmware.rs writes from a scenario file. */
#ifndef BURGER_H
#define BURGER_H

#include <stdint.h>

#include "waylay.h"

typedef struct Burger {
    WaylayTracker tracker;
    WaylayOdometry odometry;
    WaylayRobot robot;
    WaylayLimits limits;
    WaylayCircle circle;
    /* The plant's true state, and each wheel's angle (rad) for its encoder. */
    WaylayState plant;
    float angle_right, angle_left;
    /* What the controller saw and sent at the last tick. */
    WaylayPose pose;
    WaylayVelocity velocity;
    WaylayVelocity cmd_vel;
    uint32_t ticks, limited, errors;
} Burger;

/* Sets the robot up at the scenario's start; nonzero when the ABI refused something. */
int burger_init(Burger *b);
/* One control tick: read the encoders, update the odometry, step the controller. */
void burger_control_tick(Burger *b);
/* The servo plant over one control period with the held command, in the scenario's steps. */
void burger_advance(Burger *b);
/* Each summary figure with its exact bits, through `print` (printf or a semihosting one). */
void burger_summary(const Burger *b, int (*print)(const char *, ...));

#endif
