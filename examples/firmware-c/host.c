/* The firmware's loop on the host: the same ticks, one after the other, no timer. */
#include <stdio.h>

#include "burger.h"
#include "scenario.h"

int main(void) {
    static Burger b;
    if (burger_init(&b)) return 1;
    for (unsigned k = 0; k < SCENARIO_TICKS; k++) {
        burger_control_tick(&b);
        burger_advance(&b);
    }
    burger_summary(&b, printf);
    return 0;
}
