/* The FMI 3.0 C ABI of an FMU proven without Rust on the calling side: this program
 * declares the few FMI 3.0 types it needs itself (after the standard's fmi3PlatformTypes.h
 * and fmi3FunctionTypes.h), dlopens the FMU's binary, resolves every function of the FMI
 * 3.0 API and runs the Co-Simulation call sequence through plain C function pointers.
 *
 * usage: cosim3 BINARY.so INSTANTIATION_TOKEN RESOURCE_PATH INPUT_VR OUTPUT_VR */
#include <dlfcn.h>
#include <math.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"

typedef void *fmi3Instance;
typedef void *fmi3FMUState;
typedef uint32_t fmi3ValueReference;
typedef enum { fmi3OK, fmi3Warning, fmi3Discard, fmi3Error, fmi3Fatal } fmi3Status;
typedef void (*fmi3LogMessageCallback)(void *env, fmi3Status status, const char *category, const char *message);

typedef const char *(*GetVersionFn)(void);
typedef fmi3Instance (*InstantiateCsFn)(const char *, const char *, const char *, bool, bool, bool, bool, const fmi3ValueReference *,
                                        size_t, void *, fmi3LogMessageCallback, void *);
typedef fmi3Instance (*InstantiateMeFn)(const char *, const char *, const char *, bool, bool, void *, fmi3LogMessageCallback);
typedef void (*FreeFn)(fmi3Instance);
typedef fmi3Status (*EnterInitFn)(fmi3Instance, bool, double, double, bool, double);
typedef fmi3Status (*InstFn)(fmi3Instance);
typedef fmi3Status (*GetF64Fn)(fmi3Instance, const fmi3ValueReference *, size_t, double *, size_t);
typedef fmi3Status (*SetF64Fn)(fmi3Instance, const fmi3ValueReference *, size_t, const double *, size_t);
typedef fmi3Status (*DoStepFn)(fmi3Instance, double, double, bool, bool *, bool *, bool *, double *);
typedef fmi3Status (*GetStateFn)(fmi3Instance, fmi3FMUState *);
typedef fmi3Status (*SetStateFn)(fmi3Instance, fmi3FMUState);
typedef fmi3Status (*StateSizeFn)(fmi3Instance, fmi3FMUState, size_t *);
typedef fmi3Status (*SerializeFn)(fmi3Instance, fmi3FMUState, uint8_t *, size_t);
typedef fmi3Status (*DeserializeFn)(fmi3Instance, const uint8_t *, size_t, fmi3FMUState *);

/* Every function of the FMI 3.0 API (a Co-Simulation FMU exports them all). */
static const char *names[] = {
    "fmi3GetVersion", "fmi3SetDebugLogging", "fmi3InstantiateModelExchange", "fmi3InstantiateCoSimulation",
    "fmi3InstantiateScheduledExecution", "fmi3FreeInstance", "fmi3EnterInitializationMode", "fmi3ExitInitializationMode",
    "fmi3EnterEventMode", "fmi3Terminate", "fmi3Reset", "fmi3GetFloat32", "fmi3GetFloat64", "fmi3GetInt8", "fmi3GetUInt8",
    "fmi3GetInt16", "fmi3GetUInt16", "fmi3GetInt32", "fmi3GetUInt32", "fmi3GetInt64", "fmi3GetUInt64", "fmi3GetBoolean",
    "fmi3GetString", "fmi3GetBinary", "fmi3GetClock", "fmi3SetFloat32", "fmi3SetFloat64", "fmi3SetInt8", "fmi3SetUInt8",
    "fmi3SetInt16", "fmi3SetUInt16", "fmi3SetInt32", "fmi3SetUInt32", "fmi3SetInt64", "fmi3SetUInt64", "fmi3SetBoolean",
    "fmi3SetString", "fmi3SetBinary", "fmi3SetClock", "fmi3GetNumberOfVariableDependencies", "fmi3GetVariableDependencies",
    "fmi3GetFMUState", "fmi3SetFMUState", "fmi3FreeFMUState", "fmi3SerializedFMUStateSize", "fmi3SerializeFMUState",
    "fmi3DeserializeFMUState", "fmi3GetDirectionalDerivative", "fmi3GetAdjointDerivative", "fmi3EnterConfigurationMode",
    "fmi3ExitConfigurationMode", "fmi3GetIntervalDecimal", "fmi3GetIntervalFraction", "fmi3GetShiftDecimal",
    "fmi3GetShiftFraction", "fmi3SetIntervalDecimal", "fmi3SetIntervalFraction", "fmi3SetShiftDecimal",
    "fmi3SetShiftFraction", "fmi3EvaluateDiscreteStates", "fmi3UpdateDiscreteStates", "fmi3EnterContinuousTimeMode",
    "fmi3CompletedIntegratorStep", "fmi3SetTime", "fmi3SetContinuousStates", "fmi3GetContinuousStateDerivatives",
    "fmi3GetEventIndicators", "fmi3GetContinuousStates", "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfEventIndicators", "fmi3GetNumberOfContinuousStates", "fmi3EnterStepMode", "fmi3GetOutputDerivatives",
    "fmi3DoStep", "fmi3ActivateModelPartition"};
#define NFUNCS (sizeof names / sizeof names[0])

static int log_lines = 0;
static char last_log[2048];

static void logger(void *env, fmi3Status st, const char *cat, const char *msg) {
    (void)env;
    snprintf(last_log, sizeof last_log, "%s", msg ? msg : "");
    log_lines++;
    printf("c-abi-3: log [%s] (%d): %s\n", cat ? cat : "", (int)st, last_log);
}

static void *sym(void *lib, const char *name) {
    void *f = dlsym(lib, name);
    if (!f) printf("c-abi-3: missing symbol %s\n", name);
    check(f != NULL, name);
    return f;
}

/* `steps` steps of u = 0.05 sin(0.714 t) from t, each checked; the output after the last. */
static int run(void *lib, fmi3Instance c, fmi3ValueReference in, fmi3ValueReference out, double *t, int steps, double *y) {
    SetF64Fn setF64 = (SetF64Fn)dlsym(lib, "fmi3SetFloat64");
    GetF64Fn getF64 = (GetF64Fn)dlsym(lib, "fmi3GetFloat64");
    DoStepFn doStep = (DoStepFn)dlsym(lib, "fmi3DoStep");
    int ok = 1;
    for (int i = 0; i < steps; i++) {
        double u = 0.05 * sin(0.714 * *t), last = NAN;
        bool event = true, stop = true, early = true;
        ok &= setF64(c, &in, 1, &u, 1) == fmi3OK;
        ok &= doStep(c, *t, 0.1, true, &event, &stop, &early, &last) == fmi3OK;
        ok &= !event && !stop && !early && fabs(last - (*t + 0.1)) < 1e-9;
        ok &= getF64(c, &out, 1, y, 1) == fmi3OK && isfinite(*y);
        *t = last;
    }
    return ok;
}

int main(int argc, char **argv) {
    if (argc != 6) {
        fprintf(stderr, "usage: cosim3 BINARY.so INSTANTIATION_TOKEN RESOURCE_PATH INPUT_VR OUTPUT_VR\n");
        return 2;
    }
    check_prefix = "c-abi-3";
    void *lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!lib) {
        fprintf(stderr, "c-abi-3: dlopen failed: %s\n", dlerror());
        return 1;
    }
    for (size_t i = 0; i < NFUNCS; i++) sym(lib, names[i]);
    if (failed) return 1;
    GetVersionFn getVersion = (GetVersionFn)dlsym(lib, "fmi3GetVersion");
    InstantiateCsFn instantiate = (InstantiateCsFn)dlsym(lib, "fmi3InstantiateCoSimulation");
    InstantiateMeFn instantiateMe = (InstantiateMeFn)dlsym(lib, "fmi3InstantiateModelExchange");
    FreeFn freeInstance = (FreeFn)dlsym(lib, "fmi3FreeInstance");
    EnterInitFn enterInit = (EnterInitFn)dlsym(lib, "fmi3EnterInitializationMode");
    InstFn exitInit = (InstFn)dlsym(lib, "fmi3ExitInitializationMode");
    InstFn enterStepMode = (InstFn)dlsym(lib, "fmi3EnterStepMode");
    InstFn terminate = (InstFn)dlsym(lib, "fmi3Terminate");
    InstFn reset = (InstFn)dlsym(lib, "fmi3Reset");
    SetF64Fn setF64 = (SetF64Fn)dlsym(lib, "fmi3SetFloat64");
    GetF64Fn getF64 = (GetF64Fn)dlsym(lib, "fmi3GetFloat64");
    DoStepFn doStep = (DoStepFn)dlsym(lib, "fmi3DoStep");
    GetStateFn getState = (GetStateFn)dlsym(lib, "fmi3GetFMUState");
    SetStateFn setState = (SetStateFn)dlsym(lib, "fmi3SetFMUState");
    GetStateFn freeState = (GetStateFn)dlsym(lib, "fmi3FreeFMUState");
    StateSizeFn stateSize = (StateSizeFn)dlsym(lib, "fmi3SerializedFMUStateSize");
    SerializeFn serialize = (SerializeFn)dlsym(lib, "fmi3SerializeFMUState");
    DeserializeFn deserialize = (DeserializeFn)dlsym(lib, "fmi3DeserializeFMUState");

    check(strcmp(getVersion(), "3.0") == 0, "fmi3GetVersion is 3.0");
    fmi3ValueReference in = (fmi3ValueReference)strtoul(argv[4], NULL, 10);
    fmi3ValueReference out = (fmi3ValueReference)strtoul(argv[5], NULL, 10);
    const char *token = argv[2], *res = argv[3];

    log_lines = 0;
    check(instantiate("bad", "{not-the-token}", res, false, false, false, false, NULL, 0, NULL, logger, NULL) == NULL,
          "a wrong instantiation token gives NULL");
    check(log_lines > 0 && strstr(last_log, "instantiationToken") != NULL, "and a log line names the token");
    check(instantiate("ev", token, res, false, false, true, false, NULL, 0, NULL, logger, NULL) == NULL,
          "event mode, which the FMU does not have, is refused");
    check(instantiateMe("me", token, res, false, false, NULL, logger) == NULL, "Model Exchange is refused");

    fmi3Instance c = instantiate("cosim3", token, res, false, false, false, false, NULL, 0, NULL, logger, NULL);
    check(c != NULL, "fmi3InstantiateCoSimulation");
    if (!c) return 1;
    check(enterInit(c, false, 0.0, 0.0, true, 100.0) == fmi3OK, "fmi3EnterInitializationMode");
    double zero = 0.0;
    check(setF64(c, &in, 1, &zero, 1) == fmi3OK, "fmi3SetFloat64 in initialization mode");
    fmi3Instance c2 = instantiate("cosim3b", token, res, false, false, false, false, NULL, 0, NULL, logger, NULL);
    check(enterInit(c2, false, 0.0, 0.0, true, 100.0) == fmi3OK && setF64(c2, &in, 1, &zero, 1) == fmi3OK, "a second instance");
    check(exitInit(c) == fmi3OK, "fmi3ExitInitializationMode");
    check(exitInit(c2) == fmi3OK, "fmi3ExitInitializationMode of the second");
    fmi3ValueReference time_vr = 1000000000u;
    double now = -1.0;
    check(getF64(c, &time_vr, 1, &now, 1) == fmi3OK && now == 0.0, "the independent variable is the time");

    double t = 0.0, y = 0.0;
    check(run(lib, c, in, out, &t, 200, &y), "200 steps of set, doStep (flags and lastSuccessfulTime), get");
    check(getF64(c, &time_vr, 1, &now, 1) == fmi3OK && fabs(now - 20.0) < 1e-9, "the time after 200 steps");

    fmi3FMUState s = NULL;
    double a = 0.0, b = 0.0, d = 0.0;
    check(getState(c, &s) == fmi3OK && s != NULL, "fmi3GetFMUState");
    double t_saved = t;
    run(lib, c, in, out, &t, 20, &a);
    check(setState(c, s) == fmi3OK, "fmi3SetFMUState");
    t = t_saved;
    run(lib, c, in, out, &t, 20, &b);
    check(a == b, "a restored state continues bit-identically");
    size_t size = 0;
    check(stateSize(c, s, &size) == fmi3OK && size > 16, "fmi3SerializedFMUStateSize");
    uint8_t *bytes = malloc(size);
    check(serialize(c, s, bytes, size) == fmi3OK, "fmi3SerializeFMUState");
    fmi3FMUState s2 = NULL;
    check(deserialize(c2, bytes, size, &s2) == fmi3OK && s2 != NULL, "fmi3DeserializeFMUState in another instance");
    check(setState(c2, s2) == fmi3OK, "the other instance takes the state");
    t = t_saved;
    run(lib, c2, in, out, &t, 20, &d);
    check(a == d, "and continues bit-identically");
    check(freeState(c, &s) == fmi3OK && s == NULL, "fmi3FreeFMUState");
    check(freeState(c2, &s2) == fmi3OK && s2 == NULL, "fmi3FreeFMUState of the other");
    bytes[size / 2] ^= 0x10;
    fmi3FMUState s3 = NULL;
    log_lines = 0;
    check(deserialize(c2, bytes, size, &s3) == fmi3Error && s3 == NULL, "damaged bytes are refused");
    check(log_lines > 0 && strstr(last_log, "fmi3DeserializeFMUState") != NULL, "in FMI 3.0's name");
    free(bytes);

    double bad = NAN;
    log_lines = 0;
    check(setF64(c, &in, 1, &bad, 1) == fmi3Error, "a NaN input is refused with fmi3Error");
    check(log_lines > 0 && strstr(last_log, "not finite") != NULL && strstr(last_log, "fmi3SetFloat64") != NULL,
          "and a log line says why, in FMI 3.0's name");
    bool e, st, er;
    double last;
    check(doStep(c, t, 0.1, true, &e, &st, &er, &last) == fmi3Error, "after fmi3Error a step is refused");
    check(reset(c) == fmi3OK, "fmi3Reset after the error");
    check(enterInit(c, false, 0.0, 0.0, false, 0.0) == fmi3OK && exitInit(c) == fmi3OK, "initialized again after the reset");
    check(doStep(c, 0.0, 0.1, true, &e, &st, &er, &last) == fmi3OK && last == 0.1, "steps again");
    check(terminate(c) == fmi3OK, "fmi3Terminate");
    check(reset(c) == fmi3OK, "fmi3Reset after fmi3Terminate");
    check(setF64(c, &in, 1, &zero, 2) == fmi3Error, "a value count other than the references' is refused");
    check(reset(c) == fmi3OK, "fmi3Reset");
    check(enterStepMode(c) == fmi3Error, "fmi3EnterStepMode (event mode only) is refused");
    /* The damaged bytes' error led the other instance to Terminated (FMI 3.0 section 2.3),
       where fmi3Terminate, a call of the Initialized super state, is not allowed. */
    check(terminate(c2) == fmi3Error, "fmi3Terminate after an error is refused");
    freeInstance(c);
    freeInstance(c2);
    dlclose(lib);
    printf("c-abi-3: %d passed, %d failed\n", passed, failed);
    return failed ? 1 : 0;
}
