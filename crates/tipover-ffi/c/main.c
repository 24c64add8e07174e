/* Feed the tipover monitor from C: a tractor standing level, then on a table
 * tilting its right side down at 2 deg/s, with one corrupted sample on the
 * way. Prints each change of level and checks the expected sequence:
 * safe, a sensor fault and its recovery, safe, caution, danger. Exit 0 when
 * the sequence is as expected, 1 otherwise.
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
    if (!m) { fprintf(stderr, "the vehicle or a setting is invalid\n"); return 2; }

    TipoverLevel seen[16];
    int n_seen = 0;
    TipoverLevel last = (TipoverLevel)-1;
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
        s.has_speed = true;
        s.speed_m_s = 0.0;
        if (i == 300) s.accel_m_s2[1] = NAN; /* a corrupted sample */
        TipoverOutput out;
        if (tipover_monitor_update(m, &s, &out) != 0) { fprintf(stderr, "update failed\n"); return 2; }
        if (out.level != last) {
            printf("%7.2f s  %-12s %-26s roll %7.2f deg  SI %7.2f %%  time to danger %s%.2f s\n",
                   out.t_s, tipover_level_name(out.level), out.reason,
                   isnan(out.roll_rad) ? 0.0 : out.roll_rad / deg,
                   isnan(out.si_pct) ? 0.0 : out.si_pct,
                   isnan(out.time_to_danger_s) ? "(none) " : "", 
                   isnan(out.time_to_danger_s) ? 0.0 : out.time_to_danger_s);
            if (n_seen < 16) seen[n_seen++] = out.level;
            last = out.level;
        }
        if (out.level == TipoverDanger) break;
    }
    tipover_monitor_free(m);
    tipover_monitor_free(NULL);

    const TipoverLevel expected[] = {TipoverSafe, TipoverSensorFault, TipoverSafe, TipoverCaution, TipoverDanger};
    int ok = n_seen == 5;
    for (int k = 0; ok && k < 5; k++) ok = seen[k] == expected[k];
    printf(ok ? "C program: level sequence as expected\n" : "C program: UNEXPECTED level sequence\n");
    return ok ? 0 : 1;
}
