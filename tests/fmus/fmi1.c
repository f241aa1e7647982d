/* A test FMU for FMI 1.0 Co-Simulation import, written in plain C as FMI 1.0 exporters'
 * generated code is: every function named with the model identifier (Fmi1Types_fmiDoStep),
 * callbacks passed by value, a variadic logger that receives the component, no
 * initialization mode (start values are set between fmiInstantiateSlave and
 * fmiInitializeSlave). Built by `cargo xtask fmus` with tests/fmus/Fmi1Types.xml into
 * target/test-fmu/Fmi1Types.fmu.
 *
 *   y = k u (direct feedthrough),  x = x0 + integral of u dt (x += u h each step, exact for
 *   an input held over the step),  n_out = n_in + 1,  b_out = !b_in,  label_out = label,
 *   counter = steps taken.
 * Outputs are updated when a step ends and by fmiInitializeSlave; y whenever it is read.
 * A NaN or infinite Real is refused with fmiError and a message naming the variable; a
 * step that does not start at the slave's time is refused too. */
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#ifndef GUID
#error "GUID must be defined"
#endif

typedef void *fmiComponent;
typedef unsigned int fmiValueReference;
typedef double fmiReal;
typedef int fmiInteger;
typedef char fmiBoolean;
typedef const char *fmiString;
typedef enum { fmiOK, fmiWarning, fmiDiscard, fmiError, fmiFatal, fmiPending } fmiStatus;
typedef enum { fmiDoStepStatus, fmiPendingStatus, fmiLastSuccessfulTime } fmiStatusKind;
typedef struct {
    void (*logger)(fmiComponent c, fmiString instanceName, fmiStatus status, fmiString category,
                   fmiString message, ...);
    void *(*allocateMemory)(size_t nobj, size_t size);
    void (*freeMemory)(void *obj);
    void (*stepFinished)(fmiComponent c, fmiStatus status);
} fmiCallbackFunctions;

#define EXPORT __attribute__((visibility("default")))
#define FMI(name) Fmi1Types_##name

enum { VR_U = 0, VR_K, VR_Y, VR_X, VR_X0, VR_N_IN, VR_N_OUT, VR_B_IN, VR_B_OUT, VR_LABEL, VR_LABEL_OUT, VR_COUNTER };

typedef struct {
    fmiCallbackFunctions cb;
    char *name;
    int initialized, logging;
    double time, u, k, x, x0;
    int n_in, n_out, counter;
    char b_in, b_out;
    char label[64];
} Slave;

static const char *real_name(fmiValueReference r) {
    switch (r) {
    case VR_U: return "u";
    case VR_K: return "k";
    case VR_X0: return "x0";
    default: return "?";
    }
}

static void outputs(Slave *s) {
    s->n_out = s->n_in + 1;
    s->b_out = !s->b_in;
}

EXPORT const char *FMI(fmiGetTypesPlatform)(void) { return "standard32"; }
EXPORT const char *FMI(fmiGetVersion)(void) { return "1.0"; }

EXPORT fmiComponent FMI(fmiInstantiateSlave)(fmiString instanceName, fmiString fmuGUID, fmiString fmuLocation,
                                             fmiString mimeType, fmiReal timeout, fmiBoolean visible,
                                             fmiBoolean interactive, fmiCallbackFunctions functions,
                                             fmiBoolean loggingOn) {
    Slave *s;
    (void)fmuLocation; (void)mimeType; (void)timeout; (void)visible; (void)interactive;
    if (functions.logger == NULL || functions.allocateMemory == NULL || functions.freeMemory == NULL) return NULL;
    if (fmuGUID == NULL || strcmp(fmuGUID, GUID) != 0) {
        functions.logger(NULL, instanceName, fmiError, "error", "fmiInstantiateSlave: GUID %s is not %s",
                         fmuGUID ? fmuGUID : "(null)", GUID);
        return NULL;
    }
    s = (Slave *)functions.allocateMemory(1, sizeof(Slave));
    if (s == NULL) return NULL;
    s->name = (char *)functions.allocateMemory(strlen(instanceName ? instanceName : "") + 1, 1);
    if (s->name == NULL) { functions.freeMemory(s); return NULL; }
    strcpy(s->name, instanceName ? instanceName : "");
    s->cb = functions;
    s->logging = loggingOn;
    s->k = 2.0;
    strcpy(s->label, "fmi1");
    outputs(s);
    return s;
}

EXPORT fmiStatus FMI(fmiInitializeSlave)(fmiComponent c, fmiReal tStart, fmiBoolean stopTimeDefined, fmiReal tStop) {
    Slave *s = (Slave *)c;
    if (stopTimeDefined && tStop < tStart) {
        s->cb.logger(c, s->name, fmiError, "error", "fmiInitializeSlave: tStop %g is before tStart %g", tStop, tStart);
        return fmiError;
    }
    s->time = tStart;
    s->x = s->x0;
    s->counter = 0;
    outputs(s);
    s->initialized = 1;
    if (s->logging) s->cb.logger(c, s->name, fmiOK, "info", "initialized at t = %g", tStart);
    return fmiOK;
}

EXPORT fmiStatus FMI(fmiTerminateSlave)(fmiComponent c) { (void)c; return fmiOK; }
EXPORT fmiStatus FMI(fmiResetSlave)(fmiComponent c) { ((Slave *)c)->initialized = 0; return fmiOK; }

EXPORT void FMI(fmiFreeSlaveInstance)(fmiComponent c) {
    Slave *s = (Slave *)c;
    if (s == NULL) return;
    s->cb.freeMemory(s->name);
    s->cb.freeMemory(s);
}

EXPORT fmiStatus FMI(fmiSetDebugLogging)(fmiComponent c, fmiBoolean loggingOn) {
    ((Slave *)c)->logging = loggingOn;
    return fmiOK;
}

EXPORT fmiStatus FMI(fmiSetReal)(fmiComponent c, const fmiValueReference vr[], size_t nvr, const fmiReal value[]) {
    Slave *s = (Slave *)c;
    size_t i;
    for (i = 0; i < nvr; i++) {
        if (!isfinite(value[i])) {
            s->cb.logger(c, s->name, fmiError, "error", "fmiSetReal: %s = %g is not a finite number", real_name(vr[i]),
                         value[i]);
            return fmiError;
        }
        switch (vr[i]) {
        case VR_U: s->u = value[i]; break;
        case VR_K: if (s->initialized) goto fixed; s->k = value[i]; break;
        case VR_X0: if (s->initialized) goto fixed; s->x0 = value[i]; break;
        default:
            s->cb.logger(c, s->name, fmiError, "error", "fmiSetReal: value reference %u is not settable", vr[i]);
            return fmiError;
        }
    }
    return fmiOK;
fixed:
    s->cb.logger(c, s->name, fmiError, "error", "fmiSetReal: parameter %s is fixed after fmiInitializeSlave",
                 real_name(vr[i]));
    return fmiError;
}

EXPORT fmiStatus FMI(fmiGetReal)(fmiComponent c, const fmiValueReference vr[], size_t nvr, fmiReal value[]) {
    Slave *s = (Slave *)c;
    size_t i;
    for (i = 0; i < nvr; i++) {
        switch (vr[i]) {
        case VR_U: value[i] = s->u; break;
        case VR_K: value[i] = s->k; break;
        case VR_Y: value[i] = s->k * s->u; break;
        case VR_X: value[i] = s->initialized ? s->x : s->x0; break;
        case VR_X0: value[i] = s->x0; break;
        default:
            s->cb.logger(c, s->name, fmiError, "error", "fmiGetReal: value reference %u is not a Real", vr[i]);
            return fmiError;
        }
    }
    return fmiOK;
}

EXPORT fmiStatus FMI(fmiSetInteger)(fmiComponent c, const fmiValueReference vr[], size_t nvr, const fmiInteger value[]) {
    Slave *s = (Slave *)c;
    size_t i;
    for (i = 0; i < nvr; i++) {
        if (vr[i] != VR_N_IN) {
            s->cb.logger(c, s->name, fmiError, "error", "fmiSetInteger: value reference %u is not settable", vr[i]);
            return fmiError;
        }
        s->n_in = value[i];
    }
    return fmiOK;
}

EXPORT fmiStatus FMI(fmiGetInteger)(fmiComponent c, const fmiValueReference vr[], size_t nvr, fmiInteger value[]) {
    Slave *s = (Slave *)c;
    size_t i;
    for (i = 0; i < nvr; i++) {
        switch (vr[i]) {
        case VR_N_IN: value[i] = s->n_in; break;
        case VR_N_OUT: value[i] = s->n_out; break;
        case VR_COUNTER: value[i] = s->counter; break;
        default: return fmiError;
        }
    }
    return fmiOK;
}

EXPORT fmiStatus FMI(fmiSetBoolean)(fmiComponent c, const fmiValueReference vr[], size_t nvr, const fmiBoolean value[]) {
    Slave *s = (Slave *)c;
    size_t i;
    for (i = 0; i < nvr; i++) {
        if (vr[i] != VR_B_IN) return fmiError;
        s->b_in = value[i] != 0;
    }
    return fmiOK;
}

EXPORT fmiStatus FMI(fmiGetBoolean)(fmiComponent c, const fmiValueReference vr[], size_t nvr, fmiBoolean value[]) {
    Slave *s = (Slave *)c;
    size_t i;
    for (i = 0; i < nvr; i++) {
        switch (vr[i]) {
        case VR_B_IN: value[i] = s->b_in; break;
        case VR_B_OUT: value[i] = s->b_out; break;
        default: return fmiError;
        }
    }
    return fmiOK;
}

EXPORT fmiStatus FMI(fmiSetString)(fmiComponent c, const fmiValueReference vr[], size_t nvr, const fmiString value[]) {
    Slave *s = (Slave *)c;
    size_t i;
    for (i = 0; i < nvr; i++) {
        if (vr[i] != VR_LABEL || value[i] == NULL || strlen(value[i]) >= sizeof s->label) {
            s->cb.logger(c, s->name, fmiError, "error", "fmiSetString: value reference %u: not settable or too long",
                         vr[i]);
            return fmiError;
        }
        strcpy(s->label, value[i]);
    }
    return fmiOK;
}

EXPORT fmiStatus FMI(fmiGetString)(fmiComponent c, const fmiValueReference vr[], size_t nvr, fmiString value[]) {
    Slave *s = (Slave *)c;
    size_t i;
    for (i = 0; i < nvr; i++) {
        if (vr[i] != VR_LABEL && vr[i] != VR_LABEL_OUT) return fmiError;
        value[i] = s->label;
    }
    return fmiOK;
}

EXPORT fmiStatus FMI(fmiSetRealInputDerivatives)(fmiComponent c, const fmiValueReference vr[], size_t nvr,
                                                 const fmiInteger order[], const fmiReal value[]) {
    (void)c; (void)vr; (void)nvr; (void)order; (void)value;
    return fmiError;
}

EXPORT fmiStatus FMI(fmiGetRealOutputDerivatives)(fmiComponent c, const fmiValueReference vr[], size_t nvr,
                                                  const fmiInteger order[], fmiReal value[]) {
    (void)c; (void)vr; (void)nvr; (void)order; (void)value;
    return fmiError;
}

EXPORT fmiStatus FMI(fmiDoStep)(fmiComponent c, fmiReal t, fmiReal h, fmiBoolean newStep) {
    Slave *s = (Slave *)c;
    (void)newStep;
    if (!s->initialized || !(h > 0.0)) {
        s->cb.logger(c, s->name, fmiError, "error", "fmiDoStep: not initialized or h = %g", h);
        return fmiError;
    }
    if (fabs(t - s->time) > 1e-9 * (1.0 + fabs(t))) {
        s->cb.logger(c, s->name, fmiError, "error",
                     "fmiDoStep: currentCommunicationPoint %.17g is not the slave's time %.17g", t, s->time);
        return fmiError;
    }
    s->x += s->u * h;
    s->counter += 1;
    s->time = t + h;
    outputs(s);
    return fmiOK;
}

EXPORT fmiStatus FMI(fmiCancelStep)(fmiComponent c) { (void)c; return fmiError; }
EXPORT fmiStatus FMI(fmiGetStatus)(fmiComponent c, const fmiStatusKind k, fmiStatus *v) {
    (void)c; (void)k; (void)v;
    return fmiDiscard;
}
EXPORT fmiStatus FMI(fmiGetRealStatus)(fmiComponent c, const fmiStatusKind k, fmiReal *v) {
    if (k != fmiLastSuccessfulTime) return fmiDiscard;
    *v = ((Slave *)c)->time;
    return fmiOK;
}
EXPORT fmiStatus FMI(fmiGetIntegerStatus)(fmiComponent c, const fmiStatusKind k, fmiInteger *v) {
    (void)c; (void)k; (void)v;
    return fmiDiscard;
}
EXPORT fmiStatus FMI(fmiGetBooleanStatus)(fmiComponent c, const fmiStatusKind k, fmiBoolean *v) {
    (void)c; (void)k; (void)v;
    return fmiDiscard;
}
EXPORT fmiStatus FMI(fmiGetStringStatus)(fmiComponent c, const fmiStatusKind k, fmiString *v) {
    (void)c; (void)k; (void)v;
    return fmiDiscard;
}
