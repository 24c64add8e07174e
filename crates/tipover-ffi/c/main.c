/* Feed the tipover monitor from C: a tractor standing level, then on a table
 * tilting its right side down at 2 deg/s, with one corrupted sample on the
 * way. Prints each change of level or fault and checks the expected
 * sequence of levels, safe, caution, danger, with the fault reported beside
 * a level that stays safe. Also checks that bad integers are refused with a
 * reason. Exit 0 when all is as expected, 1 otherwise.
 *
 * Usage: tipover-ffi-demo VEHICLE.toml
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tipover.h"

static char *read_file(const char *path) {
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *text = malloc((size_t)n + 1);
    if (text && fread(text, 1, (size_t)n, f) != (size_t)n) { free(text); text = NULL; }
    if (text) text[n] = '\0';
    fclose(f);
    return text;
}

int main(int argc, char **argv) {
    if (argc != 2) { fprintf(stderr, "usage: %s VEHICLE.toml\n", argv[0]); return 2; }
    char *toml = read_file(argv[1]);
    if (!toml) { fprintf(stderr, "cannot read %s\n", argv[1]); return 2; }
    const double g = 9.80665, rate_hz = 100.0, deg = M_PI / 180.0;
    TipoverMonitor *m = tipover_monitor_new(toml, rate_hz, 16.0 * g, 2000.0 * deg);
    free(toml);
    if (!m) { fprintf(stderr, "the vehicle or a setting is invalid: %s\n", tipover_last_error()); return 2; }

    int seen[16];
    int n_seen = 0;
    int last = -1, last_fault = -1, fault_level = -1;
    const double still_s = 2.0, tilt_rate = 2.0 * deg;
    for (int i = 0; i < 6000; i++) {
        double t = i / rate_hz;
        double roll = t > still_s ? tilt_rate * (t - still_s) : 0.0;
        TipoverSample s;
        memset(&s, 0, sizeof s);
        s.t_s = t;
        /* At rest the accelerometer reads g along "up" in body axes. */
        s.accel_m_s2[0] = 0.0;
        s.accel_m_s2[1] = g * sin(roll);
        s.accel_m_s2[2] = g * cos(roll);
        s.gyro_rad_s[0] = t > still_s ? tilt_rate : 0.0;
        s.has_speed = 1;
        s.speed_m_s = 0.0;
        if (i == 300) s.accel_m_s2[1] = NAN; /* a corrupted sample */
        TipoverOutput out;
        if (tipover_monitor_update(m, &s, &out) != TIPOVER_OK) {
            fprintf(stderr, "update failed: %s\n", tipover_last_error());
            return 2;
        }
        if (out.fault != TIPOVER_FAULT_NONE && fault_level < 0) fault_level = out.level;
        if (out.level != last || out.fault != last_fault) {
            printf("%7.2f s  %-8s fault %-26s %-26s roll %7.2f deg  SI %7.2f %%  time to danger %s%.2f s\n",
                   out.t_s, tipover_level_name(out.level),
                   out.fault ? out.fault_name : "-", out.reason,
                   isnan(out.roll_rad) ? 0.0 : out.roll_rad / deg,
                   isnan(out.si_pct) ? 0.0 : out.si_pct,
                   isnan(out.time_to_danger_s) ? "(none) " : "", 
                   isnan(out.time_to_danger_s) ? 0.0 : out.time_to_danger_s);
            if (out.level != last && n_seen < 16) seen[n_seen++] = out.level;
            last = out.level;
            last_fault = out.fault;
        }
        if (out.level == TIPOVER_LEVEL_DANGER) break;
    }

    /* Integers out of range are refused, with a reason. */
    TipoverSample bad;
    memset(&bad, 0, sizeof bad);
    bad.t_s = 100.0;
    bad.accel_m_s2[2] = g;
    bad.has_speed = 2;
    TipoverOutput out;
    int refused = tipover_monitor_update(m, &bad, &out) == TIPOVER_ERR_INVALID
        && tipover_level_name(7) == NULL && strlen(tipover_last_error()) > 0;
    printf("bad integers: %s (%s)\n", refused ? "refused" : "ACCEPTED", tipover_last_error());
    tipover_monitor_free(m);
    tipover_monitor_free(NULL);

    const int expected[] = {TIPOVER_LEVEL_SAFE, TIPOVER_LEVEL_CAUTION, TIPOVER_LEVEL_DANGER};
    int ok = n_seen == 3 && fault_level == TIPOVER_LEVEL_SAFE && refused;
    for (int k = 0; ok && k < 3; k++) ok = seen[k] == expected[k];
    printf(ok ? "C program: level sequence as expected\n" : "C program: UNEXPECTED level sequence\n");
    return ok ? 0 : 1;
}
