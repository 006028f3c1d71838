/* Plain Dormand-Prince 5(4) reference for the gearscope solver benchmark.
 *
 * Same tableau, error norm, Hairer PI controller (safety 0.9, factor in
 * [0.2, 10], beta 0.04, facmax 1 after a rejection) and initial step guess as
 * src/solver.rs, but NO event location: it steps straight across the kinks of
 * the dead zone at x = +-beta_b. Case: the `impacting_1000_periods` benchmark
 * (zeta 0.05, c 1.2247, k1 0.2, phi 0, fn 0.1, fe 0.5, omega 1.2, beta_b 1,
 * x0 = 1 + fn/c, v0 = 0, rtol 1e-8, atol 1e-10, 1000 mesh periods).
 *
 * Build and run (from the crate root):
 *   gcc -O3 -o /tmp/dopri5 benches/reference/dopri5.c -lm && /tmp/dopri5
 * Prints the best-of-repeats wall time and the step counts.
 */
#include <math.h>
#include <stdio.h>
#include <time.h>

#define N 2
static const double zeta = 0.05, c = 1.2247, k1 = 0.2, phi = 0.0, fn = 0.1,
                    fe = 0.5, om = 1.2, bb = 1.0;
static long nfev;

static void rhs(double t, const double *y, double *d) {
    double x = y[0], f;
    if (x > bb) f = x - bb;
    else if (x < -bb) f = x + bb;
    else f = 0.0;
    double k = c * (1.0 + k1 * cos(om * t + phi));
    d[0] = y[1];
    d[1] = fn + fe * om * om * cos(om * t) - 2.0 * zeta * c * y[1] - k * f;
    nfev++;
}

static double hinit(double t, const double *y, const double *f0, double rtol, double atol) {
    double dnf = 0, dny = 0, y1[N], f1[N], der2 = 0, h, h1;
    for (int i = 0; i < N; i++) {
        double sk = atol + rtol * fabs(y[i]);
        dnf += (f0[i] / sk) * (f0[i] / sk);
        dny += (y[i] / sk) * (y[i] / sk);
    }
    h = (dnf <= 1e-10 || dny <= 1e-10) ? 1e-6 : sqrt(dny / dnf) * 0.01;
    for (int i = 0; i < N; i++) y1[i] = y[i] + h * f0[i];
    rhs(t + h, y1, f1);
    for (int i = 0; i < N; i++) {
        double sk = atol + rtol * fabs(y[i]);
        der2 += ((f1[i] - f0[i]) / sk) * ((f1[i] - f0[i]) / sk);
    }
    der2 = sqrt(der2) / h;
    double der12 = fmax(fabs(der2), sqrt(dnf));
    h1 = der12 <= 1e-15 ? fmax(1e-6, h * 1e-3) : pow(0.01 / der12, 0.2);
    return fmin(100 * h, h1);
}

static void integrate(double t, double *y, double t_end, double rtol, double atol,
                      long *nacc, long *nrej) {
    const double a21 = 0.2, a31 = 3.0 / 40, a32 = 9.0 / 40, a41 = 44.0 / 45,
                 a42 = -56.0 / 15, a43 = 32.0 / 9, a51 = 19372.0 / 6561,
                 a52 = -25360.0 / 2187, a53 = 64448.0 / 6561, a54 = -212.0 / 729,
                 a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247,
                 a64 = 49.0 / 176, a65 = -5103.0 / 18656, a71 = 35.0 / 384,
                 a73 = 500.0 / 1113, a74 = 125.0 / 192, a75 = -2187.0 / 6784,
                 a76 = 11.0 / 84, e1 = 71.0 / 57600, e3 = -71.0 / 16695,
                 e4 = 71.0 / 1920, e5 = -17253.0 / 339200, e6 = 22.0 / 525,
                 e7 = -1.0 / 40;
    const double safe = 0.9, facc1 = 5.0, facc2 = 0.1, beta = 0.04,
                 expo1 = 0.2 - beta * 0.75;
    double k1v[N], k2[N], k3[N], k4[N], k5[N], k6[N], k7[N], ys[N], y1[N];
    double facold = 1e-4, h;
    int reject = 0, last = 0;
    rhs(t, y, k1v);
    h = hinit(t, y, k1v, rtol, atol);
    *nacc = *nrej = 0;
    for (;;) {
        double t1;
        if (t + 1.01 * h >= t_end) { h = t_end - t; t1 = t_end; last = 1; }
        else t1 = t + h;
        for (int i = 0; i < N; i++) ys[i] = y[i] + h * a21 * k1v[i];
        rhs(t + 0.2 * h, ys, k2);
        for (int i = 0; i < N; i++) ys[i] = y[i] + h * (a31 * k1v[i] + a32 * k2[i]);
        rhs(t + 0.3 * h, ys, k3);
        for (int i = 0; i < N; i++) ys[i] = y[i] + h * (a41 * k1v[i] + a42 * k2[i] + a43 * k3[i]);
        rhs(t + 0.8 * h, ys, k4);
        for (int i = 0; i < N; i++)
            ys[i] = y[i] + h * (a51 * k1v[i] + a52 * k2[i] + a53 * k3[i] + a54 * k4[i]);
        rhs(t + 8.0 / 9.0 * h, ys, k5);
        for (int i = 0; i < N; i++)
            ys[i] = y[i] + h * (a61 * k1v[i] + a62 * k2[i] + a63 * k3[i] + a64 * k4[i] + a65 * k5[i]);
        rhs(t1, ys, k6);
        for (int i = 0; i < N; i++)
            y1[i] = y[i] + h * (a71 * k1v[i] + a73 * k3[i] + a74 * k4[i] + a75 * k5[i] + a76 * k6[i]);
        rhs(t1, y1, k7);
        double err = 0;
        for (int i = 0; i < N; i++) {
            double e = h * (e1 * k1v[i] + e3 * k3[i] + e4 * k4[i] + e5 * k5[i] + e6 * k6[i] + e7 * k7[i]);
            double sk = atol + rtol * fmax(fabs(y[i]), fabs(y1[i]));
            err += (e / sk) * (e / sk);
        }
        err = sqrt(err / N);
        double fac11 = pow(err, expo1);
        if (err <= 1.0) {
            double fac = fac11 / pow(facold, beta);
            fac = fmax(facc2, fmin(facc1, fac / safe));
            double hnew = h / fac;
            facold = fmax(err, 1e-4);
            (*nacc)++;
            for (int i = 0; i < N; i++) { y[i] = y1[i]; k1v[i] = k7[i]; }
            t = t1;
            if (last) return;
            if (reject) hnew = fmin(hnew, h);
            reject = 0;
            h = hnew;
        } else {
            h = h / fmin(facc1, fac11 / safe);
            reject = 1;
            last = 0;
            if (*nacc >= 1) (*nrej)++;
        }
    }
}

int main(void) {
    const double period = 2.0 * M_PI / om;
    double best = 1e30, y[N] = {0, 0};
    long nacc = 0, nrej = 0, fev = 0;
    for (int rep = 0; rep < 15; rep++) {
        struct timespec a, b;
        y[0] = 1.0 + fn / c; y[1] = 0.0;
        nfev = 0;
        clock_gettime(CLOCK_MONOTONIC, &a);
        integrate(0.0, y, 1000.0 * period, 1e-8, 1e-10, &nacc, &nrej);
        clock_gettime(CLOCK_MONOTONIC, &b);
        double dt = (b.tv_sec - a.tv_sec) + 1e-9 * (b.tv_nsec - a.tv_nsec);
        if (dt < best) best = dt;
        fev = nfev;
    }
    printf("C dopri5 (no events): best %.3f ms, accepted %ld, rejected %ld, rhs %ld, y_end %.15g %.15g\n",
           best * 1e3, nacc, nrej, fev, y[0], y[1]);
    return 0;
}
