/* The paper's circle through waylay's C ABI: the interception heading, the sliding-mode
 * controller and the dynamic controller of waylay_tracker_step, driving the dynamic plant of
 * waylay_dynamic_step at 1 kHz for 10 s, in float, as the Rust closed loop runs it. Prints the
 * final state as exact bits, for crates/ffi/tests/c_abi.rs to compare with the Rust run. */
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "waylay.h"

static uint32_t bits(float v) {
    uint32_t b;
    memcpy(&b, &v, sizeof b);
    return b;
}

int main(void) {
    WaylayConfig config;
    memset(&config, 0, sizeof config);
    if (waylay_paper_robot(&config.model, &config.velocity_loop) != WAYLAY_STATUS_OK) return 1;
    config.heading = WAYLAY_HEADING_INTERCEPT;
    config.controller = WAYLAY_CONTROLLER_KIND_SLIDING_MODE;

    WaylayTracker tracker;
    if (waylay_tracker_init(&tracker, &config) != WAYLAY_STATUS_OK) return 2;
    WaylayCircle circle;
    WaylayState state;
    memset(&state, 0, sizeof state);
    waylay_paper_circle(&circle);
    waylay_paper_start(&state.pose);

    const float dt = 0.001f;
    uint32_t saturated = 0;
    for (int k = 0; k < 10000; k++) {
        WaylayTarget target;
        WaylayCommand command;
        if (waylay_circle_sample(&circle, dt * (float)k, &target) != WAYLAY_STATUS_OK) return 3;
        if (waylay_tracker_step(&tracker, &state.pose, &state.velocity, &target, dt, &command) != WAYLAY_STATUS_OK)
            return 4;
        saturated += (command.flags & WAYLAY_TORQUE_SATURATED) != 0;
        if (waylay_dynamic_step(&state, &config.model, &command.torques, dt) != WAYLAY_STATUS_OK) return 5;
    }
    printf("x %08x\ny %08x\ntheta %08x\nv %08x\nw %08x\n", bits(state.pose.x), bits(state.pose.y),
           bits(state.pose.theta), bits(state.velocity.v), bits(state.velocity.w));

    /* Bad arguments are refused with their code, never a crash. */
    const WaylayTorques command_torques = {0.0f, 0.0f};
    WaylayCommand out;
    WaylayTarget target;
    waylay_circle_sample(&circle, 0.0f, &target);
    printf("null %d\n", (int)waylay_tracker_step(NULL, &state.pose, &state.velocity, &target, dt, &out));
    printf("period %d\n", (int)waylay_tracker_step(&tracker, &state.pose, &state.velocity, &target, 0.0f, &out));
    WaylayPose nan_pose = state.pose;
    nan_pose.x = 0.0f / 0.0f;
    printf("nan %d\n", (int)waylay_tracker_step(&tracker, &nan_pose, &state.velocity, &target, dt, &out));
    printf("name %d\n", (int)waylay_controller_set(&tracker, "no_such_gain", 1.0f));
    printf("range %d\n", (int)waylay_controller_set(&tracker, "g1", -5.0f));
    printf("range_magnitude %d\n", (int)waylay_controller_set(&tracker, "g1", 1e7f));
    WaylayTracker fresh;
    memset(&fresh, 0, sizeof fresh);
    printf("uninitialised %d\n", (int)waylay_tracker_reset(&fresh));
    WaylayConfig bad = config;
    bad.controller = 99;
    printf("unsupported %d\n", (int)waylay_tracker_init(&fresh, &bad));
    bad = config;
    bad.model.wheel_radius = 0.0f;
    printf("robot %d\n", (int)waylay_tracker_init(&fresh, &bad));
    bad = config;
    bad.model.mass = 1e30f;
    printf("robot_magnitude %d\n", (int)waylay_tracker_init(&fresh, &bad));
    printf("null_config %d\n", (int)waylay_tracker_init(&fresh, NULL));
    printf("null_name %d\n", (int)waylay_controller_set(&tracker, NULL, 1.0f));
    printf("plant_period %d\n", (int)waylay_dynamic_step(&state, &config.model, &command_torques, -1.0f));
    printf("servo_null %d\n", (int)waylay_servo_step(&state, NULL, &config.model, 0.05f, NULL, 0.001f));
    WaylayOdometry odometry;
    memset(&odometry, 0, sizeof odometry);
    WaylayVelocity speed;
    printf("odometry_uninitialised %d\n", (int)waylay_odometry_update(&odometry, 1, 1, dt, &nan_pose, &speed));
    printf("odometry_counts %d\n", (int)waylay_odometry_init(&odometry, &state.pose, 0.15f, 0.03f, 0));
    return 0;
}
