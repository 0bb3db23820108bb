// The paper's circle through waylay's C ABI from C++: the same run as paper_circle.c, with the
// tracker as a member of a class that owns it (no heap), printing the same bits.
#include <array>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "waylay.h"

namespace {

void check(WaylayStatus s, const char* what) {
    if (s != WAYLAY_STATUS_OK) throw std::runtime_error(what);
}

std::uint32_t bits(float v) {
    std::uint32_t b;
    std::memcpy(&b, &v, sizeof b);
    return b;
}

class PaperRobot {
  public:
    PaperRobot() {
        check(waylay_paper_robot(&config_.model, &config_.velocity_loop), "robot");
        config_.heading = WAYLAY_HEADING_INTERCEPT;
        config_.controller = WAYLAY_CONTROLLER_KIND_SLIDING_MODE;
        check(waylay_tracker_init(&tracker_, &config_), "init");
        check(waylay_paper_circle(&circle_), "circle");
        check(waylay_paper_start(&state_.pose), "start");
    }

    void step(float t, float dt) {
        WaylayTarget target{};
        WaylayCommand command{};
        check(waylay_circle_sample(&circle_, t, &target), "sample");
        check(waylay_tracker_step(&tracker_, &state_.pose, &state_.velocity, &target, dt, &command), "step");
        check(waylay_dynamic_step(&state_, &config_.model, &command.torques, dt), "plant");
    }

    const WaylayState& state() const { return state_; }

  private:
    WaylayConfig config_{};
    WaylayTracker tracker_{};
    WaylayCircle circle_{};
    WaylayState state_{};
};

}  // namespace

int main() {
    PaperRobot robot;
    const float dt = 0.001f;
    for (int k = 0; k < 10000; k++) robot.step(dt * static_cast<float>(k), dt);
    const auto& s = robot.state();
    std::printf("x %08x\ny %08x\ntheta %08x\nv %08x\nw %08x\n", bits(s.pose.x), bits(s.pose.y), bits(s.pose.theta),
                bits(s.velocity.v), bits(s.velocity.w));
    return 0;
}
