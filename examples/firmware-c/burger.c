#include "burger.h"

#include <math.h>
#include <string.h>

#include "scenario.h"

/* An encoder's counter for a wheel angle (rad): whole counts, as the hardware reads them. */
static int32_t counts(float angle) {
    const float per_rad = (float)SCENARIO_ENCODER_COUNTS / 6.2831853f;
    return (int32_t)floorf(angle * per_rad);
}

int burger_init(Burger *b) {
    memset(b, 0, sizeof *b);
    WaylayConfig config;
    memset(&config, 0, sizeof config);
    config.model = (WaylayRobot)SCENARIO_ROBOT;
    config.limits = (WaylayLimits)SCENARIO_LIMITS;
    config.heading = SCENARIO_HEADING;
    config.controller = SCENARIO_CONTROLLER;
    b->robot = config.model;
    b->limits = config.limits;
    b->circle = (WaylayCircle)SCENARIO_CIRCLE;
    b->plant.pose = (WaylayPose)SCENARIO_START;
    int bad = waylay_tracker_init(&b->tracker, &config) != WAYLAY_STATUS_OK;
    static const struct { const char *name; float value; } gains[] = SCENARIO_GAINS;
    for (unsigned i = 0; i < sizeof gains / sizeof gains[0]; i++) {
        bad |= waylay_controller_set(&b->tracker, gains[i].name, gains[i].value) != WAYLAY_STATUS_OK;
    }
    bad |= waylay_odometry_init(&b->odometry, &b->plant.pose, b->robot.half_track, b->robot.wheel_radius,
                                SCENARIO_ENCODER_COUNTS) != WAYLAY_STATUS_OK;
    b->pose = b->plant.pose;
    return bad;
}

void burger_control_tick(Burger *b) {
    const float period = SCENARIO_DT * (float)SCENARIO_CONTROL_EVERY;
    if (b->ticks > 0) {
        b->errors += waylay_odometry_update(&b->odometry, counts(b->angle_right), counts(b->angle_left), period,
                                            &b->pose, &b->velocity) != WAYLAY_STATUS_OK;
    }
    WaylayTarget target;
    WaylayCommand command;
    /* The stand-off behind along a known path: the path's state that long ago. */
    const float t = period * (float)b->ticks - SCENARIO_STANDOFF_DELAY;
    b->errors += waylay_circle_sample(&b->circle, t, &target) != WAYLAY_STATUS_OK;
    if (waylay_tracker_step(&b->tracker, &b->pose, &b->velocity, &target, period, &command) == WAYLAY_STATUS_OK) {
        b->cmd_vel = command.cmd_vel;
        b->limited += (command.flags & WAYLAY_LIMITED) != 0;
    } else {
        b->cmd_vel = (WaylayVelocity){0.0f, 0.0f};
        b->errors += 1;
    }
    b->ticks += 1;
}

void burger_advance(Burger *b) {
    const float h = SCENARIO_DT;
    for (int k = 0; k < SCENARIO_CONTROL_EVERY; k++) {
        b->errors += waylay_servo_step(&b->plant, &b->cmd_vel, &b->robot, SCENARIO_SERVO_TIME_CONSTANT, &b->limits,
                                       h) != WAYLAY_STATUS_OK;
        /* Each wheel turns at (v +- w L) / R. */
        const WaylayVelocity u = b->plant.velocity;
        b->angle_right += h * (u.v + u.w * b->robot.half_track) / b->robot.wheel_radius;
        b->angle_left += h * (u.v - u.w * b->robot.half_track) / b->robot.wheel_radius;
    }
}

static uint32_t bits(float v) {
    uint32_t out;
    memcpy(&out, &v, sizeof out);
    return out;
}

void burger_summary(const Burger *b, int (*print)(const char *, ...)) {
    print("ticks %lu\n", (unsigned long)b->ticks);
    print("limited %lu\n", (unsigned long)b->limited);
    print("errors %lu\n", (unsigned long)b->errors);
    print("x %08lx\n", (unsigned long)bits(b->plant.pose.x));
    print("y %08lx\n", (unsigned long)bits(b->plant.pose.y));
    print("theta %08lx\n", (unsigned long)bits(b->plant.pose.theta));
    print("v %08lx\n", (unsigned long)bits(b->plant.velocity.v));
    print("w %08lx\n", (unsigned long)bits(b->plant.velocity.w));
    print("odometry_x %08lx\n", (unsigned long)bits(b->pose.x));
    print("odometry_y %08lx\n", (unsigned long)bits(b->pose.y));
}
