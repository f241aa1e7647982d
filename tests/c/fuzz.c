/* A call-sequence fuzzer for an FMU's C ABI: random FMI 2.0 call sequences with valid and
 * invalid arguments (wrong states, wrong value references, NaN, infinities, huge steps,
 * corrupted serialized states), each batch of sequences in a child process so that a
 * crash or a hang is caught and counted instead of ending the run.
 *
 * usage: fuzz BINARY.so GUID RESOURCE_URI NVARS SEQUENCES SEED
 * Prints one line "fuzz: ..." with the counts; exits 1 when any crash, hang, non-finite
 * value after fmi2OK, or byte on stdout/stderr from the FMU was seen. */
#define _DEFAULT_SOURCE
#include <dlfcn.h>
#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

typedef void *fmi2Component;
typedef void *fmi2FMUstate;
typedef unsigned int fmi2ValueReference;
typedef int fmi2Status;
typedef void (*Logger)(void *, const char *, int, const char *, const char *, ...);
typedef struct {
    Logger logger;
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(void *, int);
    void *componentEnvironment;
} Callbacks;

static fmi2Component (*instantiate)(const char *, int, const char *, const char *, const Callbacks *, int, int);
static void (*free_instance)(fmi2Component);
static fmi2Status (*setup)(fmi2Component, int, double, double, int, double);
static fmi2Status (*enter_init)(fmi2Component), (*exit_init)(fmi2Component), (*terminate)(fmi2Component), (*reset)(fmi2Component);
static fmi2Status (*get_real)(fmi2Component, const fmi2ValueReference *, size_t, double *);
static fmi2Status (*set_real)(fmi2Component, const fmi2ValueReference *, size_t, const double *);
static fmi2Status (*get_integer)(fmi2Component, const fmi2ValueReference *, size_t, int *);
static fmi2Status (*set_integer)(fmi2Component, const fmi2ValueReference *, size_t, const int *);
static fmi2Status (*set_boolean)(fmi2Component, const fmi2ValueReference *, size_t, const int *);
static fmi2Status (*do_step)(fmi2Component, double, double, int);
static fmi2Status (*get_state)(fmi2Component, fmi2FMUstate *), (*set_state)(fmi2Component, fmi2FMUstate), (*free_state)(fmi2Component, fmi2FMUstate *);
static fmi2Status (*state_size)(fmi2Component, fmi2FMUstate, size_t *);
static fmi2Status (*serialize)(fmi2Component, fmi2FMUstate, char *, size_t);
static fmi2Status (*deserialize)(fmi2Component, const char *, size_t, fmi2FMUstate *);

/* Counters shared between the children and the parent. */
struct Counts {
    long sequences, calls, nonfinite, oks;
};
static struct Counts *shared;
static uint64_t rng;
static unsigned nvars;

static uint64_t next(void) {
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return rng;
}
static unsigned pick(unsigned n) { return (unsigned)(next() % n); }

static void quiet_logger(void *env, const char *inst, int st, const char *cat, const char *fmt, ...) {
    (void)env, (void)inst, (void)st, (void)cat, (void)fmt;
}

static double any_real(void) {
    static const double special[] = {0.0, 1.0, -1.0, 0.5, 1e6, -1e6, 1e300, -1e300, 5e-324};
    switch (pick(24)) {
    case 0: return NAN;
    case 1: return pick(2) ? INFINITY : -INFINITY;
    case 2: case 3: case 4: return special[pick(9)];
    default: return ((double)(next() % 2000000) - 1000000.0) / 1000.0;
    }
}

static double any_step(void) {
    static const double steps[] = {0.1, 0.1, 0.1, 0.05, 0.5, 1.0, 10.0, 0.0, -0.1, 1e9};
    return pick(40) == 0 ? NAN : steps[pick(10)];
}

/* One random call sequence on one instance. */
static void sequence(const char *guid, const char *uri) {
    Callbacks cb = {quiet_logger, calloc, free, NULL, NULL};
    fmi2Component c = instantiate(pick(20) ? "fuzz" : "", pick(30) ? 1 : 0, pick(30) ? guid : "{wrong}", uri, &cb, 0, (int)pick(2));
    if (!c) return;
    double t = 0.0;
    fmi2FMUstate st = NULL;
    /* Mostly start a valid run, so that the random calls reach the stepping states. */
    if (pick(5)) {
        setup(c, 0, 0.0, 0.0, 0, 0.0);
        enter_init(c);
        exit_init(c);
    }
    unsigned n = 5 + pick(60);
    fmi2Status last = 0;
    for (unsigned i = 0; i < n; i++) {
        if (last >= 3 && pick(2)) {
            /* After an error, start again half of the time (reset is allowed then). */
            alarm(10);
            reset(c);
            setup(c, 0, 0.0, 0.0, 0, 0.0);
            enter_init(c);
            exit_init(c);
            alarm(0);
            t = 0.0;
        }
        fmi2ValueReference vr[4];
        double x[4];
        int iv[4];
        size_t k = 1 + pick(4);
        for (size_t j = 0; j < k; j++) vr[j] = pick(nvars + 3);
        fmi2Status s = -1;
        alarm(10); /* a call over 10 s is a hang: SIGALRM ends the child */
        switch (pick(16)) {
        case 0: s = setup(c, 0, 0.0, 0.0, (int)pick(2), 1e4); break;
        case 1: s = enter_init(c); break;
        case 2: s = exit_init(c); break;
        case 3: case 4:
            for (size_t j = 0; j < k; j++) x[j] = any_real();
            s = set_real(c, vr, k, x);
            break;
        case 5: case 6: {
            s = get_real(c, vr, k, x);
            if (s == 0) {
                shared->oks++;
                for (size_t j = 0; j < k; j++)
                    if (!isfinite(x[j])) shared->nonfinite++;
            }
            break;
        }
        case 7:
            for (size_t j = 0; j < k; j++) iv[j] = (int)(next() % 7) - 2;
            s = pick(2) ? set_integer(c, vr, k, iv) : set_boolean(c, vr, k, iv);
            break;
        case 8: s = get_integer(c, vr, k, iv); break;
        case 9: case 10: {
            double h = any_step();
            double at = pick(15) ? t : t + 1.0;
            s = do_step(c, at, h, 1);
            if (s == 0 || s == 2) t += h;
            break;
        }
        case 11: s = get_state(c, &st); break;
        case 12: s = st ? set_state(c, st) : set_state(c, NULL); break;
        case 13: {
            size_t size = 0;
            if (st && state_size(c, st, &size) == 0 && size > 0 && size < (1 << 24)) {
                char *buf = malloc(size);
                if (serialize(c, st, buf, size) == 0) {
                    unsigned flips = pick(3);
                    for (unsigned f = 0; f < flips; f++) buf[pick((unsigned)size)] ^= (char)(1 << pick(8));
                    fmi2FMUstate other = NULL;
                    s = deserialize(c, buf, pick(10) ? size : size / 2, &other);
                    if (other) free_state(c, &other);
                }
                free(buf);
            }
            break;
        }
        case 14: s = pick(2) ? terminate(c) : reset(c); break;
        default: s = st ? free_state(c, &st) : 0; break;
        }
        alarm(0);
        last = s;
        shared->calls++;
    }
    if (st) free_state(c, &st);
    free_instance(c);
    shared->sequences++;
}

#define RESOLVE(var, name)                                                   \
    do {                                                                     \
        *(void **)(&var) = dlsym(lib, name);                                 \
        if (!var) { fprintf(stderr, "fuzz: %s missing\n", name); return 2; } \
    } while (0)

int main(int argc, char **argv) {
    if (argc != 7) {
        fprintf(stderr, "usage: fuzz BINARY.so GUID RESOURCE_URI NVARS SEQUENCES SEED\n");
        return 2;
    }
    void *lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!lib) { fprintf(stderr, "fuzz: %s\n", dlerror()); return 2; }
    RESOLVE(instantiate, "fmi2Instantiate"); RESOLVE(free_instance, "fmi2FreeInstance");
    RESOLVE(setup, "fmi2SetupExperiment"); RESOLVE(enter_init, "fmi2EnterInitializationMode");
    RESOLVE(exit_init, "fmi2ExitInitializationMode"); RESOLVE(terminate, "fmi2Terminate");
    RESOLVE(reset, "fmi2Reset"); RESOLVE(get_real, "fmi2GetReal"); RESOLVE(set_real, "fmi2SetReal");
    RESOLVE(get_integer, "fmi2GetInteger"); RESOLVE(set_integer, "fmi2SetInteger");
    RESOLVE(set_boolean, "fmi2SetBoolean"); RESOLVE(do_step, "fmi2DoStep");
    RESOLVE(get_state, "fmi2GetFMUstate"); RESOLVE(set_state, "fmi2SetFMUstate");
    RESOLVE(free_state, "fmi2FreeFMUstate"); RESOLVE(state_size, "fmi2SerializedFMUstateSize");
    RESOLVE(serialize, "fmi2SerializeFMUstate"); RESOLVE(deserialize, "fmi2DeSerializeFMUstate");
    nvars = (unsigned)atoi(argv[4]);
    long total = atol(argv[5]);
    uint64_t seed = strtoull(argv[6], NULL, 10);
    shared = mmap(NULL, sizeof *shared, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
    memset(shared, 0, sizeof *shared);
    /* The FMU's stdout and stderr go to a file whose size is counted at the end. */
    FILE *sink = tmpfile();
    long crashes = 0, hangs = 0, batch = 200;
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    for (long start = 0; start < total; start += batch) {
        long count = total - start < batch ? total - start : batch;
        fflush(stdout);
        pid_t pid = fork();
        if (pid == 0) {
            dup2(fileno(sink), 1);
            dup2(fileno(sink), 2);
            for (long q = 0; q < count; q++) {
                rng = seed * 0x9E3779B97F4A7C15ULL + (uint64_t)(start + q) * 0xBF58476D1CE4E5B9ULL + 1;
                sequence(argv[2], argv[3]);
            }
            _exit(0);
        }
        int status = 0;
        waitpid(pid, &status, 0);
        if (WIFSIGNALED(status)) {
            if (WTERMSIG(status) == SIGALRM) hangs++;
            else crashes++;
            printf("fuzz: batch from sequence %ld ended by signal %d (seed %llu)\n", start, WTERMSIG(status), (unsigned long long)seed);
        }
    }
    clock_gettime(CLOCK_MONOTONIC, &t1);
    double secs = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
    long bytes = ftell(sink) >= 0 ? (fseek(sink, 0, SEEK_END), ftell(sink)) : -1;
    printf("fuzz: %ld sequences (%ld calls) in %.1f s, %.0f sequences/s: crashes %ld, hangs %ld, non-finite after fmi2OK %ld (of %ld reads), bytes on stdout/stderr %ld\n",
           shared->sequences, shared->calls, secs, (double)shared->sequences / (secs > 0 ? secs : 1), crashes, hangs, shared->nonfinite, shared->oks, bytes);
    return (crashes || hangs || shared->nonfinite || bytes) ? 1 : 0;
}
