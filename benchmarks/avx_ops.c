/* The throughput of AVX's long operations on this machine: eight independent chains of
 * four-wide `vdivpd` (d), `vsqrtpd` (s) or `vmulpd` + `vaddpd` (m), timed per operation;
 * run one copy, then two at once, to see whether the cores share the units
 * (docs/performance.md, "Issue 19's targets" and "Disk piles on two threads").
 * Build: gcc -O2 -mavx -o /tmp/avx_ops benchmarks/avx_ops.c
 * Usage: avx_ops d|s|m ITERATIONS */
#include <immintrin.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

int main(int argc, char **argv) {
    if (argc != 3 || (argv[1][0] != 'd' && argv[1][0] != 's' && argv[1][0] != 'm')) {
        fprintf(stderr, "usage: %s d|s|m ITERATIONS\n", argv[0]);
        return 2;
    }
    char op = argv[1][0];
    long n = atol(argv[2]);
    __m256d a[8], b = _mm256_set1_pd(1.0000001), c = _mm256_set1_pd(0.9999999);
    for (int k = 0; k < 8; k++) a[k] = _mm256_set1_pd(2.0 + k);
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    for (long i = 0; i < n; i++) {
        for (int k = 0; k < 8; k++) {
            if (op == 'd')
                a[k] = _mm256_div_pd(a[k], b);
            else if (op == 's')
                a[k] = _mm256_sqrt_pd(a[k]);
            else
                a[k] = _mm256_add_pd(_mm256_mul_pd(a[k], c), b);
        }
        /* Square roots converge to 1; start them over now and then. */
        if (op == 's' && (i & 1023) == 0)
            for (int k = 0; k < 8; k++) a[k] = _mm256_set1_pd(2.0 + k);
    }
    clock_gettime(CLOCK_MONOTONIC, &t1);
    double s = (t1.tv_sec - t0.tv_sec) + 1e-9 * (t1.tv_nsec - t0.tv_nsec);
    double sum = 0, out[4]; /* printed, so that the loop is not optimised away */
    for (int k = 0; k < 8; k++) {
        _mm256_storeu_pd(out, a[k]);
        sum += out[0];
    }
    printf("%c: %.3f s, %.2f ns an operation (%g)\n", op, s, 1e9 * s / (8.0 * n), sum);
    return 0;
}
