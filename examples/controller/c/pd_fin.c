/* PdFinC, the controller template in C: the PD fin-torque law of the Rust template
 * (examples/controller/rust) as a plain-C FMI 2.0 Co-Simulation FMU, for users whose
 * controller code is C. Copy this file and PdFinC.xml, change the law in `torque` and the
 * variables in both, and build it as `cargo xtask fmus` does:
 *
 *   cc -std=c99 -shared -fPIC -fvisibility=hidden -DGUID='"{...}"' -o PdFinC.so pd_fin.c
 *
 * then zip modelDescription.xml (PdFinC.xml) and binaries/linux64/PdFinC.so into PdFinC.fmu.
 *
 *   fin.torque = kp (z_tc - z_sb) + kd (z'_tc - z'_sb),  saturated at +-maxTorque
 *
 * A NaN or infinite input is refused with fmi2Error and a message naming the variable. */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef GUID
#error "GUID must be defined (the modelDescription's guid)"
#endif

/* The FMI 2.0 types this FMU uses (fmi2TypesPlatform.h, fmi2FunctionTypes.h). */
typedef void *fmi2Component;
typedef void *fmi2ComponentEnvironment;
typedef void *fmi2FMUstate;
typedef unsigned int fmi2ValueReference;
typedef double fmi2Real;
typedef int fmi2Integer;
typedef int fmi2Boolean;
typedef char fmi2Byte;
typedef const char *fmi2String;
typedef enum { fmi2OK, fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal, fmi2Pending } fmi2Status;
typedef enum { fmi2ModelExchange, fmi2CoSimulation } fmi2Type;
typedef enum { fmi2DoStepStatus, fmi2PendingStatus, fmi2LastSuccessfulTime, fmi2Terminated } fmi2StatusKind;
typedef struct {
    void (*logger)(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...);
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(fmi2ComponentEnvironment, fmi2Status);
    fmi2ComponentEnvironment componentEnvironment;
} fmi2CallbackFunctions;

#define EXPORT __attribute__((visibility("default")))

/* The variables, by value reference (PdFinC.xml lists them in this order). */
enum { TC_HEAVE, TC_HEAVE_RATE, SB_HEAVE, SB_HEAVE_RATE, KP, KD, MAX_TORQUE, TORQUE, N_REAL };
static const char *NAMES[N_REAL] = {"tcraft.heave", "tcraft.heaveRate", "seabase.heave", "seabase.heaveRate",
                                    "kp", "kd", "maxTorque", "fin.torque"};

typedef struct {
    fmi2CallbackFunctions cb;
    char name[128];
    double r[N_REAL];
} Controller;

static void fail(Controller *m, const char *fmt, const char *what, double x) {
    char buf[256];
    snprintf(buf, sizeof buf, fmt, what, x);
    m->cb.logger(m->cb.componentEnvironment, m->name, fmi2Error, "logStatusError", "%s", buf);
}

/* The control law. */
static double torque(const double *r) {
    double t = r[KP] * (r[TC_HEAVE] - r[SB_HEAVE]) + r[KD] * (r[TC_HEAVE_RATE] - r[SB_HEAVE_RATE]);
    if (t > r[MAX_TORQUE]) return r[MAX_TORQUE];
    if (t < -r[MAX_TORQUE]) return -r[MAX_TORQUE];
    return t;
}

EXPORT const char *fmi2GetTypesPlatform(void) { return "default"; }
EXPORT const char *fmi2GetVersion(void) { return "2.0"; }
EXPORT fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cats[]) {
    (void)c; (void)on; (void)n; (void)cats;
    return fmi2OK;
}

EXPORT fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String resources,
                                     const fmi2CallbackFunctions *cb, fmi2Boolean visible, fmi2Boolean logging) {
    Controller *m;
    (void)resources; (void)visible; (void)logging;
    if (!cb || !cb->logger) return NULL;
    if (type != fmi2CoSimulation || !guid || strcmp(guid, GUID) != 0) {
        cb->logger(cb->componentEnvironment, name, fmi2Error, "logStatusError", "not this FMU's GUID or type");
        return NULL;
    }
    m = (Controller *)calloc(1, sizeof(Controller));
    if (!m) return NULL;
    m->cb = *cb;
    snprintf(m->name, sizeof m->name, "%s", name ? name : "");
    m->r[KP] = 2.0e7;
    m->r[KD] = 0.0;
    m->r[MAX_TORQUE] = 6.0e7;
    return m;
}

EXPORT void fmi2FreeInstance(fmi2Component c) { free(c); }
EXPORT fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean td, fmi2Real tol, fmi2Real t0, fmi2Boolean sd,
                                      fmi2Real stop) {
    (void)c; (void)td; (void)tol; (void)t0; (void)sd; (void)stop;
    return fmi2OK;
}
EXPORT fmi2Status fmi2EnterInitializationMode(fmi2Component c) { (void)c; return fmi2OK; }
EXPORT fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    Controller *m = (Controller *)c;
    if (!(m->r[MAX_TORQUE] > 0.0)) {
        fail(m, "%s = %g: it must be above 0", "maxTorque", m->r[MAX_TORQUE]);
        return fmi2Error;
    }
    return fmi2OK;
}
EXPORT fmi2Status fmi2Terminate(fmi2Component c) { (void)c; return fmi2OK; }
EXPORT fmi2Status fmi2Reset(fmi2Component c) { (void)c; return fmi2Error; }

EXPORT fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real v[]) {
    Controller *m = (Controller *)c;
    size_t i;
    for (i = 0; i < n; i++) {
        if (vr[i] >= N_REAL) return fmi2Error;
        v[i] = vr[i] == TORQUE ? torque(m->r) : m->r[vr[i]];
    }
    return fmi2OK;
}

EXPORT fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real v[]) {
    Controller *m = (Controller *)c;
    size_t i;
    for (i = 0; i < n; i++) {
        if (vr[i] >= N_REAL) return fmi2Error;
        if (vr[i] == TORQUE) {
            fail(m, "fmi2SetReal: %s is an output (set to %g)", NAMES[TORQUE], v[i]);
            return fmi2Error;
        }
        if (!isfinite(v[i])) {
            fail(m, "fmi2SetReal: %s = %g is not a finite number", NAMES[vr[i]], v[i]);
            return fmi2Error;
        }
        m->r[vr[i]] = v[i];
    }
    return fmi2OK;
}

/* No Integer, Boolean or String variables, no FMU state, no input derivatives. */
#define NONE(fn, T)                                                                                  \
    EXPORT fmi2Status fn(fmi2Component c, const fmi2ValueReference vr[], size_t n, T v[]) {          \
        (void)c; (void)vr; (void)v;                                                                  \
        return n ? fmi2Error : fmi2OK;                                                               \
    }
NONE(fmi2GetInteger, fmi2Integer)
NONE(fmi2SetInteger, const fmi2Integer)
NONE(fmi2GetBoolean, fmi2Boolean)
NONE(fmi2SetBoolean, const fmi2Boolean)
NONE(fmi2GetString, fmi2String)
NONE(fmi2SetString, const fmi2String)

#define UNSUPPORTED(fn) \
    EXPORT fmi2Status fn(fmi2Component c) { (void)c; return fmi2Error; }
UNSUPPORTED(fmi2GetFMUstate)
UNSUPPORTED(fmi2SetFMUstate)
UNSUPPORTED(fmi2FreeFMUstate)
UNSUPPORTED(fmi2SerializedFMUstateSize)
UNSUPPORTED(fmi2SerializeFMUstate)
UNSUPPORTED(fmi2DeSerializeFMUstate)
UNSUPPORTED(fmi2GetDirectionalDerivative)
UNSUPPORTED(fmi2SetRealInputDerivatives)
UNSUPPORTED(fmi2GetRealOutputDerivatives)
UNSUPPORTED(fmi2CancelStep)
UNSUPPORTED(fmi2GetStatus)
UNSUPPORTED(fmi2GetIntegerStatus)
UNSUPPORTED(fmi2GetBooleanStatus)
UNSUPPORTED(fmi2GetStringStatus)

EXPORT fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean no_prior) {
    (void)c; (void)t; (void)h; (void)no_prior;
    return fmi2OK; /* The law has no state: the torque follows from the inputs. */
}

EXPORT fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *v) {
    (void)c; (void)s; (void)v;
    return fmi2Discard;
}
