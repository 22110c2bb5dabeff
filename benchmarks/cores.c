/* Do the machine's cores share floating-point units? Times `chains` independent
 * multiply-add chains (throughput-bound for 16, latency-bound for 1); run one copy,
 * then two at once, and compare (README, "Speed").
 * Usage: cores CHAINS ITERATIONS */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

int main(int argc, char **argv) {
    if (argc != 3) {
        fprintf(stderr, "usage: %s CHAINS(1-16) ITERATIONS\n", argv[0]);
        return 2;
    }
    int chains = atoi(argv[1]);
    long iterations = atol(argv[2]);
    if (chains < 1 || chains > 16) {
        fprintf(stderr, "CHAINS must be 1-16, got %d\n", chains);
        return 2;
    }
    double x[16];
    for (int k = 0; k < 16; k++) x[k] = 1.0 + k * 1e-9;
    struct timespec a, b;
    clock_gettime(CLOCK_MONOTONIC, &a);
    for (long i = 0; i < iterations; i++)
        for (int k = 0; k < chains; k++) x[k] = x[k] * 0.999999999 + 1e-9;
    clock_gettime(CLOCK_MONOTONIC, &b);
    double sum = 0; /* printed, so that the loop is not optimised away */
    for (int k = 0; k < 16; k++) sum += x[k];
    printf("%d chains: %.3f s (%g)\n", chains,
           (b.tv_sec - a.tv_sec) + 1e-9 * (b.tv_nsec - a.tv_nsec), sum);
    return 0;
}
